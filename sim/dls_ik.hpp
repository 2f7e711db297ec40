// DlsIk: damped-least-squares inverse kinematics of one chain, for the scenario runner's Cartesian targets.
// Warm-started from the previous solution, a few Newton steps per call, with a null-space pull towards a
// posture. Real-time safe after construction (fixed workspace, no allocation).
//     Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e  +  k_n (I − J⁺J)(q_posture − q)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/kinematics.hpp"

namespace compliant {

struct IkOptions {
  int max_iterations = 8;
  double damping = 0.02;         // λ
  double tolerance = 1e-7;       // stop when |e| [m / rad] is below
  double posture_gain = 0.05;    // k_n, per iteration
};

class DlsIk {
 public:
  // Non-real-time. The model must outlive the solver.
  explicit DlsIk(const RobotModel& model, IkOptions options = {});

  void setPosture(const Eigen::VectorXd& q_posture) { posture_ = q_posture; }

  // Real-time safe. Solves for the tip pose `goal` (base frame) from the seed `q` (n), in place.
  // Returns the final error norm.
  double solve(const Eigen::Isometry3d& goal, Eigen::VectorXd& q);

  KinematicsData& kinematics() { return kin_; }

 private:
  KinematicsData kin_;
  IkOptions options_;
  Eigen::VectorXd posture_, dq_, null_;
  Eigen::Matrix<double, 6, 6> A_;
  Eigen::Matrix<double, 6, 1> e_, w_;
  Eigen::MatrixXd N_;  // n × n
  Jacobian M6n_;       // 6 × n
};

}  // namespace compliant
