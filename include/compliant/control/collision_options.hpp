// CollisionOptions: collision detection and reaction inside CompliantController (ControllerOptions::collision).
// Off by default: with enabled = false the controller builds no observer and its cycle is unchanged.
//
// When enabled, every cycle runs, before the law, the generalised-momentum observer (momentum_observer.hpp) on
// the measured q, q̇ and the sign-corrected τ_J, estimates the tool wrench F̂ from the Jacobian at the measured
// q, and checks both against the latched threshold detector (collision_detector.hpp). Once latched, `reaction`
// replaces the law from that same cycle on, until CompliantController::resetCollision():
//   ignore: report only (the law runs on);
//   stop:   hold the motor position measured at detection, θ_hold (= q on rigid joints):
//           τ = g + τ̂f − K_stop·(q_fb ⊖ θ_hold) − D_stop·q̇_fb   (task term off, friction observer kept);
//   float:  gravity compensation and joint damping only, τ = g + τ̂f − D_float·q̇_fb (the arm yields to a push);
//   retract: as stop, but the held position moves by Δq = J⁺·[δ·F̂/|F̂|; 0] (the damped pseudo-inverse of J at
//           detection, F̂ the estimated contact force at the tool) over retract_time with a smoothstep: the tool
//           backs off δ = retract_distance along the force the contact exerts, then holds. A contact away from
//           the tool shows as its tool-equivalent F̂, so the arm backs off along that. With |F̂| below
//           1 N there is no direction to trust and retract holds like stop.
// The reaction command passes the same
// safety pipeline as the law's: velocity limiting, finite check, saturation, rate limit.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "compliant/control/collision_detector.hpp"
#include "compliant/core/option_table.hpp"

namespace compliant {

enum class CollisionReaction : std::uint8_t { kIgnore, kStop, kFloat, kRetract };
const char* toString(CollisionReaction reaction);

struct CollisionOptions {
  bool enabled = false;
  Eigen::VectorXd observer_gain;  // K_O (n) [1/s], > 0; default 50 (what the Gen3 thresholds were measured with)
  double wrench_damping = 0.01;   // λ of F̂ = (J·Jᵀ + λ²·I)⁻¹·J·r, ≥ 0 [m]
  // Thresholds on |r_i| and on F̂ (rest and moving sets); the default is the Gen3's (7 joints): another arm
  // must give its own.
  CollisionDetectorOptions thresholds = gen3CollisionDefaults();
  CollisionReaction reaction = CollisionReaction::kStop;
  // Defaults from the torque limits: K_stop = 2.5/rad · τ_max (the whole torque at 0.4 rad), D_stop = 0.5 s/rad ·
  // τ_max; on the Gen3 97.5 / 22.5 N·m/rad and 19.5 / 4.5 N·m·s/rad (J1–4 / J5–7), ζ 1.8 / 1.1 on the
  // nominal rotors (B 0.3 / 0.18 kg·m²).
  Eigen::VectorXd stop_stiffness;  // K_stop (n) [N·m/rad], ≥ 0
  Eigen::VectorXd stop_damping;    // D_stop (n) [N·m·s/rad], ≥ 0
  // D_float (n) [N·m·s/rad], ≥ 0; default 0.1 s/rad · τ_max (Gen3 3.9 / 0.9): 6 N·m on J2 moves it at 1.5 rad/s.
  Eigen::VectorXd float_damping;
  double retract_distance = 0.01;  // δ [m], ≥ 0
  double retract_time = 0.3;       // [s], > 0
};

// The fields of CollisionOptions, of its thresholds and of one threshold set (control/option_tables.cpp).
const OptionTable<CollisionOptions>& collisionOptionTable();
const OptionTable<CollisionDetectorOptions>& collisionDetectorOptionTable();
const OptionTable<CollisionThresholds>& collisionThresholdTable();

}  // namespace compliant
