#include "compliant/trajectory/cartesian_frontend.hpp"

#include "compliant/core/error.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "compliant/core/pose_error.hpp"
#include "compliant/core/spatial.hpp"

namespace compliant {

CartesianFrontEnd::CartesianFrontEnd(const RobotModel& model, CartesianFrontEndOptions options)
    : model_(&model), options_(std::move(options)), kin_(model) {
  const auto n = static_cast<Eigen::Index>(model.dof());
  if (options_.max_velocity.size() == 0) options_.max_velocity = model.velocityLimits();
  if (options_.max_velocity.size() != n || !(options_.max_velocity.array() > 0).all()) {
    throw InvalidArgument("max_velocity: expected " + std::to_string(n) + " positive values");
  }
  if (options_.posture.size() != 0 && options_.posture.size() != n) {
    throw InvalidArgument("posture: expected " + std::to_string(n) + " values");
  }
  if (!(options_.pose_gain > 0 && options_.damping > 0 && options_.manipulability_threshold > 0 &&
        options_.max_linear_speed > 0 && options_.max_angular_speed > 0 && options_.posture_gain >= 0 &&
        options_.limit_margin >= 0)) {
    throw InvalidArgument("CartesianFrontEndOptions: gains, speeds and damping must be positive");
  }
  q_ = dq_ = null_motion_ = Eigen::VectorXd::Zero(n);
  posture_from_reset_ = options_.posture.size() == 0;
  if (posture_from_reset_) options_.posture = q_;
  lower_ = model.lowerLimits().array() + options_.limit_margin;
  upper_ = model.upperLimits().array() - options_.limit_margin;
}

void CartesianFrontEnd::reset(const Eigen::VectorXd& q) {
  q_ = q.cwiseMax(lower_).cwiseMin(upper_);
  dq_.setZero();
  if (posture_from_reset_) options_.posture = q_;
  kin_.compute(q_, KinematicsData::kPose);
  target_ = kin_.tipPose();
}

bool CartesianFrontEnd::setTarget(const Eigen::Isometry3d& target) {
  if (!target.matrix().allFinite()) return false;
  if (!(target.linear() * target.linear().transpose()).isIdentity(1e-6)) return false;
  target_ = target;
  return true;
}

void CartesianFrontEnd::step(double dt, JointTarget& out) {
  kin_.compute(q_, KinematicsData::kPose | KinematicsData::kJacobian);
  const Jacobian& J = kin_.jacobian();

  // Twist towards the target, limited in linear and angular speed (direction kept).
  Vector6d twist = -options_.pose_gain * poseError(kin_.tipPose(), target_, OrientationError::kRotationVector);
  const double linear = twist.head<3>().norm(), angular = twist.tail<3>().norm();
  if (linear > options_.max_linear_speed) twist.head<3>() *= options_.max_linear_speed / linear;
  if (angular > options_.max_angular_speed) twist.tail<3>() *= options_.max_angular_speed / angular;

  // Damping that grows as the arm nears a singularity (manipulability below the threshold).
  Matrix6d JJt = J.lazyProduct(J.transpose());
  manipulability_ = std::sqrt(std::max(0.0, JJt.determinant()));
  const double w = std::min(manipulability_ / options_.manipulability_threshold, 1.0);
  const double lambda = options_.damping * (1.0 - w);
  JJt.diagonal().array() += lambda * lambda + 1e-9;
  const Eigen::LDLT<Matrix6d> solver(JJt);

  // q̇ = J#·v + (I − J#J)·q̇_posture
  dq_.noalias() = J.transpose().lazyProduct(solver.solve(twist));
  null_motion_ = options_.posture_gain * (options_.posture - q_);
  const Vector6d through_tip = solver.solve(J.lazyProduct(null_motion_).eval());
  null_motion_.noalias() -= J.transpose().lazyProduct(through_tip);
  dq_ += null_motion_;

  // Scale uniformly into the velocity limits, then integrate inside the position limits.
  const double scale = (dq_.cwiseAbs().array() / options_.max_velocity.array()).maxCoeff();
  if (scale > 1.0) dq_ /= scale;
  q_ = (q_ + dt * dq_).cwiseMax(lower_).cwiseMin(upper_);
  out.q = q_;
  out.dq = dq_;
  out.ddq.setZero();
}

}  // namespace compliant
