#include "compliant_control_ros/cartesian_input.hpp"

#include <ros/console.h>

namespace compliant::ros_bridge {

CartesianInput::CartesianInput(std::string arm_name, const RobotModel& model, const CartesianFrontEndOptions& options,
                               double loop_period, double timeout, ArmRuntime& runtime)
    : arm_name_(std::move(arm_name)),
      base_frame_(model.baseLink()),
      runtime_(&runtime),
      timeout_(timeout),
      source_(model, options, loop_period) {}

void CartesianInput::drive(const Eigen::Isometry3d& base_T_tool) {
  source_.setTarget(base_T_tool);
  last_pose_ = ros::WallTime::now();
  if (active_) return;
  runtime_->setReferenceSource(&source_);
  active_ = true;
  ROS_INFO("[%s] target_pose: Cartesian control started in the loop (poses in %s)", arm_name_.c_str(),
           base_frame_.c_str());
}

void CartesianInput::stop(const char* why) { end(false, why); }

void CartesianInput::checkTimeout() {
  if (active_ && (ros::WallTime::now() - last_pose_).toSec() > timeout_) end(true, "no target_pose");
}

void CartesianInput::end(bool timed_out, const char* why) {
  if (!active_) return;
  active_ = false;
  // Hand back to the follower: a smooth stop from the source's last output, then hold. Commands sent after
  // this wait in their channels until the follower holds (ArmRuntime's reference-source semantics).
  runtime_->setReferenceSource(nullptr);
  if (timed_out) {
    ROS_INFO("[%s] target_pose: %s for %.2f s; stopping smoothly and holding", arm_name_.c_str(), why, timeout_);
  } else {
    ROS_INFO("[%s] target_pose: Cartesian control ended by %s", arm_name_.c_str(), why);
  }
}

}  // namespace compliant::ros_bridge
