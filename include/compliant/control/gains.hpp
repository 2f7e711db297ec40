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
