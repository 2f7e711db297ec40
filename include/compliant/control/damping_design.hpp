// DampingDesign: the damping of the law from damping ratios, the stiffness in force and the arm's current
// inertia (ControllerOptions::damping_design; off by default — the paper's profiles give D directly).
//   joint space, per joint:  D_q,i = 2·ζ_q,i·√(K_q,i·(M_ii(q) + B_i))
//   task space, the factorisation design (Albu-Schäffer et al., ICRA 2003):
//       D_x = Λ^½·Z·K_x^½ + K_x^½·Z·Λ^½,   Λ = (J·(M + B)⁻¹·Jᵀ + ε·I)⁻¹,  Z = diag(ζ_x)
//     which gives each axis of a decoupled K_x, Λ the ratio ζ_x and reduces to 2ζ√(kλ) in one dimension.
// M + B: the link inertia plus the rotors', what a spring on θn moves at low frequency. ε keeps Λ finite
// at a singularity (the tip cannot be accelerated along a lost direction: its inertia there is bounded by
// 1/ε instead of ∞). The design is recomputed every update_period (M(q), two Cholesky factorisations and
// two 6 × 6 eigen-decompositions, ~4 µs) and held in between: a cycle that recomputes costs that much more.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "compliant/control/gains.hpp"
#include "compliant/core/option_table.hpp"
#include "compliant/core/spatial.hpp"
#include "compliant/model/dynamics.hpp"
#include "compliant/model/kinematics.hpp"

namespace compliant {

struct DampingDesignOptions {
  bool enabled = false;
  Eigen::VectorXd joint_ratio;                    // ζ_q (n), ≥ 0; default 0.8
  Vector6d task_ratio = Vector6d::Constant(0.8);  // ζ_x, ≥ 0
  double update_period = 0.01;                    // [s], ≥ 0 (0: every cycle)
  double inverse_inertia_regularization = 1e-3;   // ε [1/kg], > 0
};
const OptionTable<DampingDesignOptions>& dampingDesignOptionTable();  // control/option_tables.cpp

class DampingDesign {
 public:
  // ---- Non-real-time ---- `options` complete (completeOptions); rotor_inertia B (n).
  DampingDesign(const RobotModel& model, const DampingDesignOptions& options, const Eigen::VectorXd& rotor_inertia);

  // ---- Real-time safe ----
  // Writes into `out` (which has `gains`' shape) `gains` with its damping replaced by the design at q (n) with
  // the Jacobian J (6 × n) at q (only read when `task` is true: the task damping is designed then, else
  // copied). Recomputes when `elapsed` since the last design reached update_period, or on the first call.
  void apply(const GainSet& gains, const Eigen::VectorXd& q, const Jacobian& J, bool task, double dt, GainSet& out);
  // Forces a recompute at the next apply() (a restart: q may have jumped).
  void invalidate() { fresh_ = false; }

  const Eigen::VectorXd& jointDamping() const { return joint_damping_; }  // the last design (n)
  const Matrix6d& taskDamping() const { return task_damping_; }           // the last design (6 × 6)
  const Matrix6d& taskInertia() const { return lambda_; }                 // Λ of the last design

 private:
  void design(const GainSet& gains, const Eigen::VectorXd& q, const Jacobian& J, bool task);

  DampingDesignOptions options_;
  Eigen::VectorXd rotor_inertia_;
  DynamicsData dynamics_;
  Eigen::MatrixXd inertia_;  // M + B (n × n)
  Eigen::LLT<Eigen::MatrixXd> inertia_llt_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> minv_jt_;  // (M + B)⁻¹·Jᵀ (n × 6)
  Matrix6d lambda_ = Matrix6d::Identity();
  Eigen::SelfAdjointEigenSolver<Matrix6d> eigen_;
  Eigen::VectorXd joint_damping_;
  Matrix6d task_damping_ = Matrix6d::Zero();
  double elapsed_ = 0.0;  // since the last design [s]
  bool fresh_ = false;    // a design exists
};

}  // namespace compliant
