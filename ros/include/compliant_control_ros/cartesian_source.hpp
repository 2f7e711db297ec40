// CartesianPoseSource: target_pose inside the control loop. A runtime ReferenceSource that runs trajectory/'s
// CartesianFrontEnd (damped least-squares IK with a null-space posture) once per cycle towards the latest
// tool pose it was given, and hands its joint setpoint (q*, q̇*) to the controller.
//
// Threads: setTarget() is the producer side of a LatestValue mailbox (one non-real-time thread: the arm's
// ROS thread); begin() / reference() run in the loop and are real-time safe (fixed-size pose, no allocation,
// no lock). The source is attached with ArmRuntime::setReferenceSource() and detached with nullptr, after
// which the runtime stops the arm smoothly from the source's last output and the follower holds.
#pragma once

#include <Eigen/Geometry>

#include "compliant/core/joint_state.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/latest_value.hpp"
#include "compliant/trajectory/cartesian_frontend.hpp"

namespace compliant::ros_bridge {

class CartesianPoseSource final : public ReferenceSource {
 public:
  // ---- Non-real-time ----
  // The model must outlive the source. `period` [s] is the loop period (dt of the first cycle).
  CartesianPoseSource(const RobotModel& model, const CartesianFrontEndOptions& options, double period);

  // Producer (one thread): the tool pose to reach, in the arm's base frame, already checked (finite,
  // orthonormal rotation). Takes effect in the next cycle.
  void setTarget(const Eigen::Isometry3d& base_T_tool);

  // ---- Real-time safe (loop thread) ----
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

 private:
  CartesianFrontEnd front_end_;
  LatestValue<Eigen::Isometry3d> target_;
  JointTarget step_;  // front-end output (n)
  double period_;
  double t_prev_ = 0.0;
};

}  // namespace compliant::ros_bridge
