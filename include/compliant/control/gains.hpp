// Gain sets of the compliant law. A GainSet is what a profile (joint-only, task-only, combined) holds and
// what the GainSchedule ramps between; every field is a plain value so that a set can be copied into
// preallocated storage on the real-time side without allocating.
#pragma once

#include <Eigen/Core>

#include "compliant/core/option_table.hpp"
#include "compliant/core/spatial.hpp"

namespace compliant {

struct GainSet {
  // Joint impedance τ_q = −K_q (q_fb − q*) − D_q (q̇_fb − q̇*).
  Eigen::VectorXd joint_stiffness;  // K_q (n) [N·m/rad]
  Eigen::VectorXd joint_damping;    // D_q (n) [N·m·s/rad]
  // Task impedance τ_x = Jᵀ (−K_x e − D_x (ẋ − ẋ*)), e = [position; orientation] error in the base frame.
  // Rows/cols: x, y, z [N/m, N·s/m], then rx, ry, rz [N·m/rad, N·m·s/rad]. Full 6×6 allowed.
  Matrix6d task_stiffness = Matrix6d::Zero();
  Matrix6d task_damping = Matrix6d::Zero();
  // Friction observer τ̂_f = B·L·((θ̇n − θ̇) + L_p (θn − θ) + L_i ∫(θn − θ) dt) (n each).
  Eigen::VectorXd observer_gain;          // L [1/s]
  Eigen::VectorXd observer_proportional;  // L_p [1/s]
  Eigen::VectorXd observer_integral;      // L_i [1/s²]; zero gives the PD observer
  // Fraction of g(q) the controller adds (1 = full compensation, 0 = none), ramped like every gain, so that
  // gravity compensation can be switched at runtime without a torque step. Only acts with
  // GravitySource::kController; the safe fault command always holds full gravity.
  double gravity_scale = 1.0;
  // Fraction in [0, 1] of the inverse-dynamics feed-forward τ_ff = (M(q*) + B)·q̈* + C(q*, q̇*)·q̇* the
  // controller adds (0, the paper's law, by default), ramped like every gain: the desired motion's own torque,
  // so the springs need not lag to produce it. B, the rotors' inertia, is in it because the motors must
  // accelerate their rotors too; g is not (the gravity term holds it).
  double feedforward_scale = 0.0;

  GainSet() = default;
  explicit GainSet(Eigen::Index n)
      : joint_stiffness(Eigen::VectorXd::Zero(n)),
        joint_damping(Eigen::VectorXd::Zero(n)),
        observer_gain(Eigen::VectorXd::Zero(n)),
        observer_proportional(Eigen::VectorXd::Zero(n)),
        observer_integral(Eigen::VectorXd::Zero(n)) {}

  Eigen::Index dof() const { return joint_stiffness.size(); }
  bool sameShape(const GainSet& other) const;
};

// Every field of a GainSet as a profile in a file names it (control/option_tables.cpp): the observer gains are
// L, Lp and Li there.
const OptionTable<GainSet>& gainTable();

// ---- The rules every gain set obeys, at every door (the controller's constructor, setGains, setBlendProfiles,
// ArmRuntime::sendGains, the YAML profiles, scenario overrides, dynamic_reconfigure, both Python paths):
//   * shape: every per-joint vector has n entries;
//   * per-joint values (K_q, D_q, L, L_p, L_i) finite and within their row's range of gainTable(), whose lower
//     bound is 0: a negative K_q or D_q pushes the arm away from q* (and the damping floor 2·ζ_min·√(K_q·B)
//     the controller applies needs K_q ≥ 0);
//   * K_x, D_x symmetric (to 1e-9 relative) and positive semi-definite, with every eigenvalue within the row's
//     range: the task spring's energy ½·eᵀ·K_x·e and the damper's power ẋᵀ·D_x·ẋ are then never negative
//     whatever the error's direction (a negative eigenvalue flings the tool along its eigenvector);
//   * the friction observer stable: its error e = θn − θ obeys ë + L·ė + L·L_p·e + L·L_i·∫e = τ_f/B, whose
//     characteristic polynomial s³ + L·s² + L·L_p·s + L·L_i is Hurwitz iff L, L_p, L_i > 0 and L_i < L·L_p
//     (Routh); with L_i = 0 (the PD observer) L, L_p ≥ 0 suffice, and L = 0 switches the compensation off
//     (τ̂f ≡ 0). The project also keeps Kim et al.'s L_i < L_p²/2 (config/frank.yaml's note), so a gain with
//     L_i > 0 must be below both L_p²/2 and, when L > 0, L·L_p;
//   * gravity_scale and feedforward_scale in [0, 1] (their rows' ranges): fractions of a torque, not gains.
// A refusal names the field, the joint or element and the value. Real-time safe: no allocation (the eigenvalues
// come from Eigen's fixed-size SelfAdjointEigenSolver<Matrix6d>, the reason is written into a fixed buffer).
struct GainCheck {
  bool ok = true;
  const char* field = "";  // the GainSet field (gainTable()'s name, also the Python attribute), "" when ok
  const char* key = "";    // the same field's key in a file (observer_gain is L there)
  int index = -1;          // the joint (per-joint fields), or -1 for the whole field
  double value = 0.0;      // the value refused (an eigenvalue for a matrix)
  char detail[128] = "";   // what is wrong, without the field: "-1000 is outside [0, 100000]"
  char reason[192] = "";   // "field[index]: detail"

  explicit operator bool() const { return ok; }
};

// Checks `gains` against the rules above for an arm of n joints. Real-time safe.
GainCheck checkGains(const GainSet& gains, Eigen::Index n);

// out = (1 − s)·a + s·b, field by field. Real-time safe when out already has a's shape.
void interpolate(const GainSet& a, const GainSet& b, double s, GainSet& out);

inline bool GainSet::sameShape(const GainSet& o) const {
  const Eigen::Index n = dof();
  return o.joint_stiffness.size() == n && joint_damping.size() == n && o.joint_damping.size() == n &&
         observer_gain.size() == n && o.observer_gain.size() == n && observer_proportional.size() == n &&
         o.observer_proportional.size() == n && observer_integral.size() == n && o.observer_integral.size() == n;
}

inline void interpolate(const GainSet& a, const GainSet& b, double s, GainSet& out) {
  const double r = 1.0 - s;
  out.joint_stiffness = r * a.joint_stiffness + s * b.joint_stiffness;
  out.joint_damping = r * a.joint_damping + s * b.joint_damping;
  out.task_stiffness = r * a.task_stiffness + s * b.task_stiffness;
  out.task_damping = r * a.task_damping + s * b.task_damping;
  out.observer_gain = r * a.observer_gain + s * b.observer_gain;
  out.observer_proportional = r * a.observer_proportional + s * b.observer_proportional;
  out.observer_integral = r * a.observer_integral + s * b.observer_integral;
  out.gravity_scale = r * a.gravity_scale + s * b.gravity_scale;
  out.feedforward_scale = r * a.feedforward_scale + s * b.feedforward_scale;
}

}  // namespace compliant
