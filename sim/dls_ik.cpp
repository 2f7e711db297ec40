#include "sim/dls_ik.hpp"

#include "control/pose_error.hpp"

namespace compliant {

DlsIk::DlsIk(const RobotModel& model, IkOptions options)
    : kin_(model),
      options_(options),
      posture_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()))),
      dq_(posture_),
      null_(posture_),
      N_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(model.dof()), static_cast<Eigen::Index>(model.dof()))) {
  M6n_ = Jacobian::Zero(6, static_cast<Eigen::Index>(model.dof()));
}

double DlsIk::solve(const Eigen::Isometry3d& goal, Eigen::VectorXd& q) {
  double err = 0.0;
  const double lambda2 = options_.damping * options_.damping;
  for (int it = 0; it < options_.max_iterations; ++it) {
    kin_.compute(q, KinematicsData::kPose | KinematicsData::kJacobian);
    e_ = -poseError(kin_.tipPose(), goal, OrientationError::kRotationVector);
    err = e_.norm();
    if (err < options_.tolerance) break;
    const Jacobian& J = kin_.jacobian();
    A_.noalias() = J * J.transpose();
    A_.diagonal().array() += lambda2;
    const Eigen::Matrix<double, 6, 6> Ainv = A_.inverse();
    w_.noalias() = Ainv * e_;
    dq_.noalias() = J.transpose() * w_;
    if (options_.posture_gain > 0.0) {
      M6n_.noalias() = Ainv * J;
      N_.noalias() = -J.transpose() * M6n_;
      N_.diagonal().array() += 1.0;
      null_ = posture_ - q;
      dq_.noalias() += options_.posture_gain * (N_ * null_);
    }
    q += dq_;
  }
  return err;
}

}  // namespace compliant
