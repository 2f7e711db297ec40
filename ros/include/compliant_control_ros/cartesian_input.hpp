// CartesianInput: the arm-thread side of target_pose. The first pose attaches the arm's in-loop
// CartesianPoseSource to ArmRuntime (Cartesian control, computed in the loop); each pose after it moves the
// source's target. Cartesian control ends — the hand-back: a smooth stop from the source's last output, then
// the follower holds — when another input takes the arm (a trajectory, a goal, a setpoint), when no pose came
// for `timeout`, or when a collision reaction detached the source in the loop.
//
// One per arm, used on the arm's thread only (ArmInterface, FollowTrajectoryAction). It owns the source,
// which must outlive the loop's use of it: keep this object until the loop stopped.
#pragma once

#include <ros/time.h>

#include <Eigen/Geometry>
#include <string>

#include "compliant/model/robot_model.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/trajectory/cartesian_frontend.hpp"
#include "compliant_control_ros/cartesian_source.hpp"

namespace compliant::ros_bridge {

class CartesianInput {
 public:
  // `model` (the arm's chain) and `runtime` must outlive this. `loop_period` [s]: the source's first dt;
  // `timeout` [s]: without a pose for longer, Cartesian control ends.
  CartesianInput(std::string arm_name, const RobotModel& model, const CartesianFrontEndOptions& options,
                 double loop_period, double timeout, ArmRuntime& runtime);
  CartesianInput(const CartesianInput&) = delete;
  CartesianInput& operator=(const CartesianInput&) = delete;

  bool active() const { return active_; }
  // A checked tool pose in the arm's base frame: the source's new target; attaches the source (Cartesian
  // control starts in the loop's next cycle) when it was not active.
  void drive(const Eigen::Isometry3d& base_T_tool);
  // Ends Cartesian control (no-op when not active); `why` names what ended it, for the log.
  void stop(const char* why);
  // Ends it when the last pose is older than the timeout (the monitor timer).
  void checkTimeout();

 private:
  void end(bool timed_out, const char* why);

  std::string arm_name_;  // for log lines
  std::string base_frame_;
  ArmRuntime* runtime_;
  double timeout_;
  CartesianPoseSource source_;  // lives as long as the loop may call it
  bool active_ = false;
  ros::WallTime last_pose_;
};

}  // namespace compliant::ros_bridge
