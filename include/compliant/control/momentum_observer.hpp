// MomentumObserver: the generalised-momentum observer of De Luca & Mattone (ICRA 2003; Haddadin, De Luca,
// Albu-Schäffer, "Robot Collisions: A Survey on Detection, Isolation, and Identification", T-RO 2017, §IV):
//     r(t) = K_O·( p(t) − p(0) − ∫₀ᵗ (τ + Cᵀ(q, q̇)·q̇ − g(q) + r) ds ),   p = M(q)·q̇,
// so that ṙ = K_O·(τ_ext − r): each r_i is τ_ext,i seen through a first-order low-pass of bandwidth K_O,i
// [1/s], with no joint acceleration and no inversion of M. r(0) = 0 after reset().
//
// Which τ drives the link. On a robot with joint torque sensors and elastic joints (the Gen3; the realistic
// plant) the link-side dynamics are
//     M(q)·q̈ + C(q, q̇)·q̇ + g(q) = τ_J + τ_ext,
// with τ_J the MEASURED link-side joint torque (sensor reading × torque_sensor_sign), not the motor command:
// the motor torque reaches the link only through the joint's spring and gearbox, after motor friction and the
// rotor's inertia. Using τ_J makes r independent of motor friction, rotor inertia and joint elasticity; what
// is left in r besides τ_ext is the link model's error (mass, inertia, gravity) and the sensor's (offset,
// drift, noise).
//
// Discretisation, period dt (the real one, per call). Over one period ṙ = K_O·(ṗ − τ − β' − r) with
// β' = Cᵀq̇ − g, taken as constant: ṗ ≈ (p_k − p_{k−1})/dt, τ ≈ τ_J,k (the reading after the period: the
// sensor's average over it on the simulated rigid plant), β' ≈ (β'_k + β'_{k−1})/2 (trapezoid), and r is
// advanced exactly:
//     r_k = a·r_{k−1} + (1 − a)·( (p_k − p_{k−1})/dt − τ_J,k − β'_avg ),   a = exp(−K_O·dt)
// — the integral form above (its integral telescopes to p differences) with a step response exactly
// 1 − e^(−K_O·t) and stable for any K_O·dt, also over a long period.
//
// The tool wrench: with J the 6 × n base-aligned tip Jacobian (KinematicsData, linear rows first), a wrench
// F at the tip gives τ_ext = Jᵀ·F, and the damped pseudo-inverse of Jᵀ recovers it:
//     F̂ = (J·Jᵀ + λ²·I)⁻¹·J·r      (6) [N; N·m], base-aligned, about the tip point.
// It is only F when the contact is at the tool: a push on the elbow maps onto some tip wrench.
//
// Real-time safe after construction: update() and estimateWrench() do not allocate, lock or throw.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "compliant/core/joint_state.hpp"
#include "compliant/core/spatial.hpp"
#include "compliant/model/dynamics.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/model/robot_model.hpp"

namespace compliant {

struct MomentumObserverOptions {
  Eigen::VectorXd gain;             // K_O (n) [1/s], > 0: per-joint bandwidth of r; time constant 1/K_O
  double torque_sensor_sign = 1.0;  // ±1: link-side torque = sign × JointState::tau_J (Kinova: −1)
  double wrench_damping = 0.01;     // λ of the damped pseudo-inverse, ≥ 0 [m]: bounds F̂ near singularities
  double max_period = 0.05;         // [s] a longer dt restarts the observer (r = 0) instead of integrating
};

enum class ObserverStatus : unsigned char {
  kOk,
  kRestarted,  // first call, or dt > max_period: reset to the measured state, r = 0
  kRejected,   // bad size, NaN/Inf in the inputs or dt ≤ 0: nothing changed
};

class MomentumObserver {
 public:
  // ---- Non-real-time ----
  // Throws InvalidArgument when a gain is not finite and > 0, the gain size is not model.dof(), the sign is
  // not ±1, λ < 0 or max_period ≤ 0. The model must outlive the observer.
  MomentumObserver(const RobotModel& model, MomentumObserverOptions options);

  // ---- Real-time safe ----
  // Starts from the measured state: p(0) = M(q)·q̇, r = 0, F̂ = 0. q, dq (n) [rad, rad/s].
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  // One period: q, dq measured at its end (n), tau_link the link-side joint torque over it (n) [N·m] (sign
  // already applied), dt [s] its real length. The first call after construction resets instead.
  ObserverStatus update(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& tau_link,
                        double dt);
  // The same from a JointState: tau_link = torque_sensor_sign × state.tau_J.
  ObserverStatus update(const JointState& state, double dt);
  // F̂ from the last residual and J (6 × n) at the configuration of the last update(); returns wrench().
  const Vector6d& estimateWrench(const Jacobian& J);

  // ---- Inspection ----
  const Eigen::VectorXd& residual() const { return r_; }  // r ≈ τ_ext (n) [N·m]
  const Vector6d& wrench() const { return wrench_; }      // F̂ (6) [N; N·m], base-aligned, at the tip
  const Eigen::VectorXd& gain() const { return options_.gain; }
  const MomentumObserverOptions& options() const { return options_; }
  const DynamicsData& dynamics() const { return dyn_; }  // M, p, Cᵀq̇, g at the last update's state
  bool started() const { return started_; }

 private:
  bool inputsValid(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& tau_link,
                   double dt) const;

  MomentumObserverOptions options_;
  DynamicsData dyn_;
  Eigen::VectorXd r_;            // residual (n) [N·m]
  Eigen::VectorXd p_prev_;       // p at the last update (n) [N·m·s]
  Eigen::VectorXd beta_prev_;    // Cᵀq̇ − g at the last update (n) [N·m]
  Eigen::VectorXd beta_;         // Cᵀq̇ − g now (n) [N·m]
  Eigen::VectorXd tau_scratch_;  // sign × τ_J for update(JointState) (n) [N·m]
  Vector6d wrench_ = Vector6d::Zero();
  Matrix6d jjt_ = Matrix6d::Zero();  // J·Jᵀ + λ²·I (6 × 6)
  Eigen::LDLT<Matrix6d> solver_;     // fixed-size: factorising it does not allocate
  bool started_ = false;
};

}  // namespace compliant
