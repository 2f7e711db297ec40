#!/usr/bin/python3
"""Send a MoveIt-style control_msgs/FollowJointTrajectory goal to one arm and wait for the result.

    rosrun compliant_control_ros send_goal.py _arm:=right _offset:=0.2 _duration:=3.0 _goal_tolerance:=0.05

Moves every joint of the arm by `offset` [rad] and back, with per-joint goal tolerances, as MoveIt's
controller manager would (same action type and MD5 sums as control_msgs).
"""
import actionlib
import rospy
from compliant_control_ros.msg import ControllerState
from control_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryGoal, JointTolerance
from trajectory_msgs.msg import JointTrajectoryPoint


def main():
    rospy.init_node("send_goal", anonymous=True)
    arm = rospy.get_param("~arm", "right")
    offset = float(rospy.get_param("~offset", 0.2))
    duration = float(rospy.get_param("~duration", 3.0))
    tolerance = float(rospy.get_param("~goal_tolerance", 0.05))
    ns = "/%s/compliant_controller" % arm
    state = rospy.wait_for_message(ns + "/state", ControllerState, timeout=10.0)
    client = actionlib.SimpleActionClient(ns + "/follow_joint_trajectory", FollowJointTrajectoryAction)
    if not client.wait_for_server(rospy.Duration(10.0)):
        rospy.logfatal("no action server at %s/follow_joint_trajectory", ns)
        return 1
    goal = FollowJointTrajectoryGoal()
    goal.trajectory.joint_names = list(state.joint_names)
    q0 = list(state.actual.positions)
    for k, (t, d) in enumerate([(0.5 * duration, offset), (duration, 0.0)]):
        p = JointTrajectoryPoint()
        p.positions = [q + d for q in q0]
        p.velocities = [0.0] * len(q0)
        p.time_from_start = rospy.Duration(t)
        goal.trajectory.points.append(p)
    goal.goal_tolerance = [JointTolerance(name=n, position=tolerance) for n in state.joint_names]
    goal.goal_time_tolerance = rospy.Duration(1.0)
    client.send_goal(goal)
    client.wait_for_result(rospy.Duration(duration + 10.0))
    result = client.get_result()
    rospy.loginfo("send_goal: %s, error_code %s %s", client.get_goal_status_text(),
                  result.error_code if result else "?", result.error_string if result else "")
    return 0 if result is not None and result.error_code == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
