#include "compliant/model/kinematics.hpp"

#include <kdl/chain.hpp>

namespace compliant {
namespace {

Eigen::Vector3d toEigen(const KDL::Vector& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

KinematicsData::KinematicsData(const RobotModel& model)
    : model_(&model),
      tip_pose_(Eigen::Isometry3d::Identity()),
      jacobian_(Jacobian::Zero(6, static_cast<Eigen::Index>(model.dof()))),
      gravity_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()))),
      axis_(Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(model.dof()))),
      origin_(Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(model.dof()))),
      mass_after_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.chain().segments.size()))),
      moment_after_(Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(model.chain().segments.size()))) {
  int joint = 0;
  for (const KDL::Segment& segment : model.chain().segments) {
    segment_joint_.push_back(segment.getJoint().getType() == KDL::Joint::None ? -1 : joint++);
  }
}

void KinematicsData::compute(const Eigen::Ref<const Eigen::VectorXd>& q, unsigned outputs) {
  const std::vector<KDL::Segment>& segments = model_->chain().segments;
  const bool want_gravity = (outputs & kGravity) != 0;
  const Eigen::Index n_segments = static_cast<Eigen::Index>(segments.size());

  // Forward: frame of each segment; joint axes and origins in the base frame; link mass and Σ m·c.
  KDL::Frame frame = KDL::Frame::Identity();
  for (Eigen::Index s = 0; s < n_segments; ++s) {
    const KDL::Segment& segment = segments[static_cast<std::size_t>(s)];
    const int j = segment_joint_[static_cast<std::size_t>(s)];
    double q_j = 0.0;
    if (j >= 0) {
      q_j = q[j];
      origin_.col(j) = toEigen(frame * segment.getJoint().JointOrigin());
      axis_.col(j) = toEigen(frame.M * segment.getJoint().JointAxis());
    }
    frame = frame * segment.pose(q_j);
    if (want_gravity) {
      const KDL::RigidBodyInertia& inertia = segment.getInertia();
      mass_after_[s] = inertia.getMass();
      moment_after_.col(s) = inertia.getMass() * toEigen(frame * inertia.getCOG());
    }
  }
  tip_pose_.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(frame.M.data);
  tip_pose_.translation() = toEigen(frame.p);

  if (outputs & kJacobian) {
    const Eigen::Vector3d tip = tip_pose_.translation();
    for (Eigen::Index j = 0; j < jacobian_.cols(); ++j) {
      if (model_->jointKinds()[static_cast<std::size_t>(j)] == JointKind::kPrismatic) {
        jacobian_.col(j) << axis_.col(j), Eigen::Vector3d::Zero();
      } else {
        jacobian_.col(j) << axis_.col(j).cross(tip - origin_.col(j)), axis_.col(j);
      }
    }
  }

  if (want_gravity) {
    // Backward: accumulate the mass and first moment of everything a joint carries, then
    // g_j = z_j · ((S − M·o_j) × (−g)) for a revolute joint and z_j · (M·(−g)) for a prismatic one.
    const Eigen::Vector3d minus_g = -model_->gravity();
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (Eigen::Index s = n_segments - 1; s >= 0; --s) {
      mass += mass_after_[s];
      moment += moment_after_.col(s);
      const int j = segment_joint_[static_cast<std::size_t>(s)];
      if (j < 0) continue;
      if (model_->jointKinds()[static_cast<std::size_t>(j)] == JointKind::kPrismatic) {
        gravity_[j] = axis_.col(j).dot(mass * minus_g);
      } else {
        gravity_[j] = axis_.col(j).dot((moment - mass * origin_.col(j)).cross(minus_g));
      }
    }
  }
}

}  // namespace compliant
