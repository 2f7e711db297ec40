// DynamicsData: the preallocated workspace for the rigid-body dynamics of one RobotModel's chain,
//   τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q),
// and what a generalised-momentum observer (De Luca) needs: p = M(q)·q̇ and C(q, q̇)ᵀ·q̇, so that
//   ṗ = τ − β,  β = g − Cᵀq̇   (C the Christoffel factorisation: Ṁ = C + Cᵀ).
// One fused pass in the base frame over the chain's moving bodies (each body = a movable joint's segment
// plus the fixed segments after it, with the side branches RobotModel already lumped in, so the inertias
// are those of the gravity pass in KinematicsData):
//   forward:  body poses, joint screws S_j, and (with q̇) body twists V_j and the screw rates Ṡ_j = V_j × S_j;
//   backward: composite inertias Ic_j (→ M by the composite-rigid-body algorithm: M_ij = S_iᵀ·Ic_j·S_j,
//             i ≤ j; → g_j = S_jᵀ·Ic_j·(0, −g)), and the Newton–Euler forces with q̈ = 0 and no gravity
//             (→ C·q̇), with the composite momenta H_j = Σ_{b≥j} I_b·V_b (→ p_j = S_jᵀ·H_j and
//             (Cᵀq̇)_j = Ṡ_jᵀ·H_j, because ṗ at q̈ = 0 is (Ṁ·q̇)_j = Ṡ_jᵀ·H_j + (C·q̇)_j and Cᵀq̇ = (Ṁ − C)·q̇).
// No Coriolis matrix is formed: the observer terms cost two 6-vector dot products per joint on top of C·q̇
// (not measurable in bench/bench_dynamics.cpp). M + C·q̇ + g of the 7-DoF Gen3: ~0.8 µs, KDL ~5 µs.
// Tests cross-check it against KDL's ChainDynParam, finite differences of M, the energy and momentum
// balances along an integrated motion, and MuJoCo (tests/model/test_dynamics.cpp,
// tests/sim/test_dynamics_mujoco.cpp). Real-time safe: compute() does not allocate, lock or throw.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "compliant/model/robot_model.hpp"

namespace compliant {

class DynamicsData {
 public:
  enum Outputs : unsigned {
    kMass = 1u,      // M(q)
    kCoriolis = 2u,  // C(q, q̇)·q̇
    kGravity = 4u,   // g(q)
    kMomentum = 8u,  // p = M(q)·q̇ and C(q, q̇)ᵀ·q̇ (observer terms)
    kAll = 15u
  };

  // ---- Non-real-time ----
  // Sizes every buffer from the model. The model must outlive this object. Throws ModelError if the chain's
  // movable joints do not match model.dof() (never for a RobotModel built from a URDF).
  explicit DynamicsData(const RobotModel& model);

  // ---- Real-time safe ----
  // q: joint positions (n) [rad or m]; dq: joint velocities (n) [rad/s or m/s], read only for kCoriolis
  // and kMomentum. Fills the requested outputs (kCoriolis and kMomentum share one velocity pass: either
  // fills C·q̇, p and Cᵀq̇); the others keep their last values.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
               unsigned outputs = kAll);
  // Position-only outputs (kMass, kGravity); velocity outputs in `outputs` are ignored.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& q, unsigned outputs = kMass | kGravity);

  // Joint-space inertia matrix M(q) (n × n, symmetric positive definite) [kg·m², kg·m or kg].
  const Eigen::MatrixXd& massMatrix() const { return mass_; }
  // Coriolis and centrifugal torques C(q, q̇)·q̇ (n) [N·m or N].
  const Eigen::VectorXd& coriolisTorque() const { return coriolis_; }
  // Torques that hold the chain against gravity at q (n) [N·m or N]: the same g(q) as KinematicsData.
  const Eigen::VectorXd& gravityTorque() const { return gravity_; }
  // Generalised momentum p = M(q)·q̇ (n) [N·m·s or N·s].
  const Eigen::VectorXd& momentum() const { return momentum_; }
  // C(q, q̇)ᵀ·q̇ (n) [N·m or N] = (Ṁ − C)·q̇ = ½·∂(q̇ᵀMq̇)/∂q: the observer's β = g − Cᵀq̇.
  const Eigen::VectorXd& coriolisTransposeTorque() const { return coriolis_transpose_; }

  const RobotModel& model() const { return *model_; }

 private:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  // One moving body per movable joint, constant: F_j = F_{j−1}·T_j·Joint_z(q_j) is the joint frame (joint
  // axis = its z axis, origin on the axis), F_{−1} = the base; the body's inertia is expressed in F_j.
  struct Body {
    Eigen::Matrix3d T_R = Eigen::Matrix3d::Identity();      // rotation of T_j
    Eigen::Vector3d T_p = Eigen::Vector3d::Zero();          // translation of T_j [m]
    bool prismatic = false;                                 // translation along z instead of rotation about it
    double mass = 0.0;                                      // [kg]
    Eigen::Vector3d com = Eigen::Vector3d::Zero();          // centre of mass in F_j [m]
    Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  // about the centre of mass, F_j axes [kg·m²]
  };

  const RobotModel* model_;
  std::vector<Body> bodies_;
  Eigen::MatrixXd mass_;
  Eigen::VectorXd coriolis_, gravity_, momentum_, coriolis_transpose_;
  // Per body, filled during the pass (base frame, spatial vectors as (angular; linear) at the base origin).
  std::vector<Eigen::Matrix3d> inertia_origin_;  // body's rotational inertia about the base origin [kg·m²]
  Eigen::Matrix3Xd first_moment_;                // m·c (3 × n) [kg·m]
  // Per joint (6 × n): screw S_j, its rate Ṡ_j, the body's Newton–Euler force and momentum I_j·V_j.
  Eigen::Matrix<double, 6, Eigen::Dynamic> screw_, screw_rate_, force_, momentum_body_;
};

}  // namespace compliant
