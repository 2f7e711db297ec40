#!/usr/bin/python3
"""Stream joint setpoints to one arm of compliant_control_node: a sine on every joint around where it is.

    rosrun compliant_control_ros stream_setpoints.py _arm:=left _rate:=500 _amplitude:=0.1 _frequency:=0.5 _duration:=10

Publishes trajectory_msgs/JointTrajectoryPoint (positions and velocities, in the arm's joint order) on
/<arm>/compliant_controller/setpoint. When the stream stops, the controller's watchdog stops the arm
smoothly and holds it.
"""
import math

import rospy
from compliant_control_ros.msg import ControllerState
from trajectory_msgs.msg import JointTrajectoryPoint


def main():
    rospy.init_node("stream_setpoints", anonymous=True)
    arm = rospy.get_param("~arm", "left")
    rate_hz = float(rospy.get_param("~rate", 500.0))
    amplitude = float(rospy.get_param("~amplitude", 0.1))  # [rad]
    frequency = float(rospy.get_param("~frequency", 0.5))  # [Hz]
    duration = float(rospy.get_param("~duration", 10.0))  # [s]
    ns = "/%s/compliant_controller" % arm
    state = rospy.wait_for_message(ns + "/state", ControllerState, timeout=10.0)
    q0 = list(state.actual.positions)
    pub = rospy.Publisher(ns + "/setpoint", JointTrajectoryPoint, queue_size=10, tcp_nodelay=True)
    rospy.sleep(0.5)  # let the subscription connect
    rate = rospy.Rate(rate_hz)
    t0 = rospy.get_time()
    w = 2.0 * math.pi * frequency
    while not rospy.is_shutdown():
        t = rospy.get_time() - t0
        if t > duration:
            break
        # A smooth start: the amplitude ramps in over the first second.
        s = min(1.0, t)
        p = JointTrajectoryPoint()
        p.positions = [q + s * amplitude * math.sin(w * t) for q in q0]
        p.velocities = [s * amplitude * w * math.cos(w * t) for _ in q0]
        pub.publish(p)
        rate.sleep()
    rospy.loginfo("stream_setpoints: done after %.1f s", duration)


if __name__ == "__main__":
    main()
