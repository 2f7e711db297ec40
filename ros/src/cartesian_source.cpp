#include "compliant_control_ros/cartesian_source.hpp"

#include <algorithm>

namespace compliant::ros_bridge {

CartesianPoseSource::CartesianPoseSource(const RobotModel& model, const CartesianFrontEndOptions& options,
                                         double period)
    : front_end_(model, options),
      target_(Eigen::Isometry3d::Identity()),
      step_(static_cast<Eigen::Index>(model.dof())),
      period_(period) {}

void CartesianPoseSource::setTarget(const Eigen::Isometry3d& base_T_tool) { target_.publish(base_T_tool); }

void CartesianPoseSource::begin(double t, const JointState&, const DesiredJointState& current) {
  // Start from the desired state until now, so the hand-over has no step; the target is FK(q*) until a
  // pose arrives (usually one is already waiting: the first target_pose attached the source).
  front_end_.reset(current.q);
  step_.q = current.q;  // same sizes: no allocation
  step_.dq.setZero();
  if (target_.fetch()) front_end_.setTarget(target_.current());
  t_prev_ = t - period_;
}

void CartesianPoseSource::reference(double t, const JointState&, DesiredJointState& out) {
  if (target_.fetch()) front_end_.setTarget(target_.current());  // refused (kept) if not a rigid transform
  const double dt = std::clamp(t - t_prev_, 0.0, 10.0 * period_);
  t_prev_ = t;
  if (dt > 0.0) front_end_.step(dt, step_);
  out.q = step_.q;  // same sizes: no allocation
  out.dq = step_.dq;
  out.ddq.setZero();
}

}  // namespace compliant::ros_bridge
