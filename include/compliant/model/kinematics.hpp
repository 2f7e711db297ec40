// KinematicsData: the preallocated workspace for one RobotModel, and the single recursive pass that fills
// it. One pass over the chain yields the tip pose, the 6×n Jacobian and the gravity torques together,
// which is what a 1 kHz impedance law needs at each configuration it looks at. The pass uses KDL's own
// joint and segment maths; tests cross-check it against KDL's separate FK, Jacobian and dynamics solvers.
// Real-time safe: compute() does not allocate, lock or throw.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "compliant/model/robot_model.hpp"

namespace compliant {

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class KinematicsData {
 public:
  enum Outputs : unsigned { kPose = 1u, kJacobian = 2u, kGravity = 4u, kAll = 7u };

  // Non-real-time: sizes every buffer from the model. The model must outlive this object.
  explicit KinematicsData(const RobotModel& model);

  // Real-time safe. q: joint positions (n). Fills the requested outputs; kPose is always computed.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& q, unsigned outputs = kAll);

  // Tip pose in the base frame [m].
  const Eigen::Isometry3d& tipPose() const { return tip_pose_; }
  // Geometric Jacobian (6 × n), base-aligned, reference point at the tip; rows: linear (3), angular (3).
  const Jacobian& jacobian() const { return jacobian_; }
  // Torques that hold the chain against gravity at q (n) [N·m or N]: the gravity compensation term g(q).
  const Eigen::VectorXd& gravityTorque() const { return gravity_; }

  const RobotModel& model() const { return *model_; }

 private:
  const RobotModel* model_;
  Eigen::Isometry3d tip_pose_;
  Jacobian jacobian_;
  Eigen::VectorXd gravity_;
  // Per movable joint, filled during the pass: axis and origin in the base frame, and the mass and
  // first mass moment (Σ m·c) of every link after it, for the gravity term.
  Eigen::Matrix3Xd axis_, origin_;
  Eigen::VectorXd mass_after_;
  Eigen::Matrix3Xd moment_after_;
  std::vector<int> segment_joint_;  // per KDL segment: index of its movable joint, or -1 if fixed
};

}  // namespace compliant
