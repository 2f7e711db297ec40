// The option tables of control/ (option_table.hpp): every field of ControllerOptions, its sub-structs and GainSet,
// with the key a configuration file uses, its unit, the range a file may give and a one-line doc. The YAML
// loader (setup/), the scenario overrides (sim/), the Python bindings, dynamic_reconfigure and docs/options.md
// all read these rows; the defaults are the structs' own. completeOptions (controller_options.cpp) still checks
// a struct built in code, whose bounds are the law's (> 0, finite) rather than a file's plausible range.
#include <limits>

#include "compliant/control/controller_options.hpp"

namespace compliant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using O = ControllerOptions;

template <class E>
OptionChoice named(const char* name, E value) {
  return {name, static_cast<int>(value)};
}

OptionTable<ControllerOptions> makeControllerTable() {
  OptionTable<O> t = {
      // The robot: what the arm is, not how it is controlled.
      option<O>("rotor_inertia", &O::rotor_inertia, "kg·m²", 1e-4, 100, "B, the rotors' inertia at the link side")
          .in("robot")
          .mandatory(),
      option<O>("torque_sensor_sign", &O::torque_sensor_sign, "", -1, 1,
                "τ_link = sign·τ_J as read: 1 or -1 (Kinova's convention)")
          .in("robot"),
      option<O>("torque_limit", &O::torque_limit, "N·m", 1e-3, 1e4, "|τ| bound; default the URDF effort limits")
          .in("robot"),
      option<O>("velocity_limit", &O::velocity_limit, "rad/s", 0, kInf,
                "v_lim of velocity limiting; default the URDF limits (0 or inf: off)")
          .in("robot"),
      option<O>("joint_stiffness", &O::joint_stiffness, "N·m/rad", 1.0, 1e7,
                "K_s of the joints; required by flexible_joint_offset and motor_angle_from_torque")
          .in("robot"),
      option<O>("nominal_period", &O::nominal_period, "s", 1e-5, 0.1, "expected control period").in("robot"),
      // The law: τ = τ_q + τ_x + τ̂f + g and the choices in each term.
      choice<&O::gravity_source>("gravity_source",
                                 {named("controller", GravitySource::kController),
                                  named("driver", GravitySource::kDriver), named("none", GravitySource::kNone)},
                                 "who compensates gravity: the controller adds g, the driver does, or nobody")
          .in("law"),
      choice<&O::gravity_at>(
          "gravity_at",
          {named("measured", GravityConfiguration::kMeasured), named("desired", GravityConfiguration::kDesired)},
          "g(q) or g(q*) (as the paper writes it)")
          .in("law"),
      choice<&O::feedback>("feedback", {named("nominal", Feedback::kNominal), named("measured", Feedback::kMeasured)},
                           "q_fb = θn (Kim et al.) or the measured q")
          .in("law"),
      option<O>("observer_enabled", &O::observer_enabled, "false: τ̂f = 0 and q_fb = q (the observer-off ablation)")
          .at("observer.enabled")
          .in("law"),
      option<O>("observer_window", &O::observer_window, "s", 0, 60, "T of the observer's window integral")
          .at("observer.window")
          .in("law"),
      option<O>("observer_integral_clamp", &O::observer_integral_clamp, "rad·s", 0, 10,
                "bound on the window integral (0: no integral term)")
          .at("observer.integral_clamp")
          .in("law"),
      option<O>("observer_rest_hold", &O::observer_rest_hold,
                "hold the nominal motor at rest against torque-sensor drift (our cycle order only)")
          .at("observer.rest_hold")
          .in("law"),
      option<O>("flexible_joint_offset", &O::flexible_joint_offset, "τ_q at q* + K_s⁻¹·g (motor-side equilibrium)")
          .in("law"),
      option<O>("motor_angle_from_torque", &O::motor_angle_from_torque,
                "estimate the motor angle θ = q + K_s⁻¹·τ_link for a robot that reports only q")
          .in("law"),
      option<O>("motor_velocity_filter_hz", &O::motor_velocity_filter_hz, "Hz", 0, kInf,
                "low-pass of the K_s⁻¹·τ̇_link part of θ̇ (inf: none, 0: θ̇ = q̇)")
          .in("law"),
      option<O>("joint_stiffness_adaptation", &O::joint_stiffness_adaptation,
                "correct that K_s online when a joint rings (acts only with motor_angle_from_torque)")
          .in("law"),
      option<O>("joint_stiffness_min", &O::joint_stiffness_min, "N·m/rad", 1, 1e7, "lower bound of the adapted K_s")
          .in("law"),
      option<O>("joint_stiffness_max", &O::joint_stiffness_max, "N·m/rad", 1, 1e7, "upper bound of the adapted K_s")
          .in("law"),
      choice<&O::orientation_error>("orientation_error",
                                    {named("rotation_vector", OrientationError::kRotationVector),
                                     named("quaternion", OrientationError::kQuaternion),
                                     named("quaternion_vector", OrientationError::kQuaternionVector)},
                                    "the task spring's orientation error")
          .in("law"),
      option<O>("velocity_feedforward", &O::velocity_feedforward, "false: q̇* = ẋ* = 0 in the damping terms").in("law"),
      option<O>("null_space_projection", &O::null_space_projection, "project τ_q into the task's null space").in("law"),
      option<O>("null_space_regularization", &O::null_space_regularization, "", 1e-6, 10,
                "λ of the damped pseudo-inverse (J·Jᵀ + λ²·I)⁻¹")
          .in("law"),
      option<O>("ramp_time", &O::ramp_time, "s", 0, 60, "default ramp of gain and blend changes").in("law"),
      section<O>("damping_design", "the damping from ratios and the arm's inertia (DampingDesignOptions)").in("law"),
      // The guards: what bounds the law's command and its changes.
      option<O>("torque_rate_limit", &O::torque_rate_limit, "N·m/s", 1e-3, kInf, "|dτ/dt| bound (inf: off)")
          .in("guards"),
      option<O>("max_joint_damping_torque", &O::max_joint_damping_torque, "N·m", 1e-6, kInf,
                "|D_q·(q̇_fb − q̇*)| bound; default none")
          .in("guards"),
      option<O>("max_task_damping_wrench", &O::max_task_damping_wrench, "N, N·m", 1e-6, kInf,
                "bound on each axis of the task damping wrench")
          .in("guards"),
      option<O>("velocity_limiting", &O::velocity_limiting, "damping above onset·v_lim, braking above ratio·v_lim")
          .in("guards"),
      option<O>("velocity_limit_onset", &O::velocity_limit_onset, "", 1e-3, 0.999,
                "fraction of v_lim where the velocity damping starts")
          .in("guards"),
      option<O>("velocity_limit_damping", &O::velocity_limit_damping, "N·m·s/rad", 0, kInf,
                "D_v of velocity limiting; default torque_limit / v_lim")
          .in("guards"),
      option<O>("velocity_hard_limit_ratio", &O::velocity_hard_limit_ratio, "", 1, 10,
                "hard bound / v_lim: above it the joint brakes with its whole torque")
          .in("guards"),
      option<O>("max_period", &O::max_period, "s", 1e-5, 10,
                "a longer cycle restarts the observer (at least nominal_period)")
          .in("guards"),
      option<O>("fault_damping", &O::fault_damping, "N·m·s/rad", 0, 1e3, "D of the safe command g − D·q̇; default 2")
          .in("guards"),
      option<O>("max_stiffening_power", &O::max_stiffening_power, "W", 1e-3, kInf,
                "elastic power a stiffness rise may inject, ½·eᵀ·K̇·e (inf: off)")
          .in("guards"),
      option<O>("min_damping_ratio", &O::min_damping_ratio, "", 0, 10,
                "floor of each joint's damping ratio on its rotor (0: off)")
          .in("guards"),
      section<O>("limits", "task force, tool speed and energy tank limits (PowerForceLimits)").in("guards"),
      section<O>("collision", "collision detection and reaction (CollisionOptions)").in("guards"),
      // The baseline switches: the paper's published code, for comparison (config/paper_code.yaml).
      choice<&O::cycle_order>("cycle_order",
                              {named("ours", CycleOrder::kOurs), named("paper_code", CycleOrder::kPaperCode)},
                              "when the nominal motor is integrated relative to the law")
          .in("baseline"),
      choice<&O::desired_tip_velocity>("desired_tip_velocity",
                                       {named("desired_jacobian", DesiredTipVelocity::kDesiredJacobian),
                                        named("feedback_jacobian", DesiredTipVelocity::kFeedbackJacobian)},
                                       "ẋ* = J(q*)·q̇* or the paper code's J(q_fb)·q̇*")
          .in("baseline"),
      option<O>("fixed_period", &O::fixed_period, "integrate with nominal_period instead of the measured dt")
          .in("baseline"),
  };
  return t;
}

OptionTable<CollisionOptions> makeCollisionTable() {
  using C = CollisionOptions;
  return {
      option<C>("enabled", &C::enabled, "run the momentum observer and the detector"),
      option<C>("observer_gain", &C::observer_gain, "1/s", 1e-3, 1e4, "K_O of the momentum observer; default 50"),
      option<C>("wrench_damping", &C::wrench_damping, "m", 0, 1, "λ of the tool wrench estimate"),
      section<C>("thresholds", "rest and moving thresholds (CollisionDetectorOptions); default the Gen3's"),
      choice<&C::reaction>("reaction",
                           {named("ignore", CollisionReaction::kIgnore), named("stop", CollisionReaction::kStop),
                            named("float", CollisionReaction::kFloat), named("retract", CollisionReaction::kRetract)},
                           "what replaces the law once a collision latched"),
      option<C>("stop_stiffness", &C::stop_stiffness, "N·m/rad", 0, 1e5, "K_stop; default 2.5/rad · τ_max"),
      option<C>("stop_damping", &C::stop_damping, "N·m·s/rad", 0, 1e4, "D_stop; default 0.5 s/rad · τ_max"),
      option<C>("float_damping", &C::float_damping, "N·m·s/rad", 0, 1e4, "D_float; default 0.1 s/rad · τ_max"),
      option<C>("retract_distance", &C::retract_distance, "m", 0, 0.2, "δ the tool backs off along the force"),
      option<C>("retract_time", &C::retract_time, "s", 1e-3, 10, "duration of the retract motion"),
  };
}

OptionTable<CollisionDetectorOptions> makeDetectorTable() {
  using D = CollisionDetectorOptions;
  return {
      section<D>("rest", "thresholds at rest (CollisionThresholds)"),
      section<D>("moving", "thresholds while moving (CollisionThresholds)"),
      option<D>("moving_speed", &D::moving_speed, "rad/s", 0, 100, "above it in any joint the arm is moving"),
      option<D>("moving_hold", &D::moving_hold, "s", 0, 60, "the moving set stays this long after the motion"),
      option<D>("measured_speed", &D::measured_speed, "whether the measured q̇ counts (false: only q̇*)"),
  };
}

OptionTable<CollisionThresholds> makeThresholdTable() {
  using T = CollisionThresholds;
  return {
      option<T>("joint", &T::joint, "N·m", 1e-6, kInf, "on each |r_i|; required for an arm other than the Gen3"),
      option<T>("force", &T::force, "N", 1e-6, kInf, "on the tool force estimate's norm"),
      option<T>("torque", &T::torque, "N·m", 1e-6, kInf, "on the tool torque estimate's norm"),
  };
}

OptionTable<DampingDesignOptions> makeDampingDesignTable() {
  using D = DampingDesignOptions;
  return {
      option<D>("enabled", &D::enabled, "design D from ratios (off: the gains' D)"),
      option<D>("joint_ratio", &D::joint_ratio, "", 0, 10, "ζ_q per joint; default 0.8"),
      option<D>("task_ratio", &D::task_ratio, "", 0, 10, "ζ_x per task axis"),
      option<D>("update_period", &D::update_period, "s", 0, 1, "recompute period (0: every cycle)"),
      option<D>("inverse_inertia_regularization", &D::inverse_inertia_regularization, "1/kg", 1e-9, 1,
                "ε keeping Λ finite at a singularity"),
  };
}

OptionTable<PowerForceLimits> makeLimitsTable() {
  using L = PowerForceLimits;
  return {
      option<L>("task_force_limit", &L::task_force_limit, "N", 1e-6, kInf, "F_max of the task spring (inf: off)"),
      option<L>("task_torque_limit", &L::task_torque_limit, "N·m", 1e-6, kInf, "M_max of the task spring (inf: off)"),
      option<L>("tool_speed_limit", &L::tool_speed_limit, "m/s", 1e-6, kInf, "v_max of the tool (inf: off)"),
      option<L>("tool_speed_damping", &L::tool_speed_damping, "N·s/m", 1e-3, 1e6, "D_v braking above v_max"),
      option<L>("energy_tank_capacity", &L::energy_tank_capacity, "J", 1e-6, kInf,
                "energy a stiffness rise may inject (inf: off)"),
  };
}

OptionTable<GainSet> makeGainTable() {
  using G = GainSet;
  return {
      option<G>("joint_stiffness", &G::joint_stiffness, "N·m/rad", 0, 1e5, "K_q of the joint spring").mandatory(),
      option<G>("joint_damping", &G::joint_damping, "N·m·s/rad", 0, 1e4, "D_q of the joint damper").mandatory(),
      option<G>("task_stiffness", &G::task_stiffness, "N/m, N·m/rad", 0, 1e6, "K_x (6 diagonal or 36 symmetric)")
          .mandatory(),
      option<G>("task_damping", &G::task_damping, "N·s/m, N·m·s/rad", 0, 1e5, "D_x (6 diagonal or 36 symmetric)")
          .mandatory(),
      option<G>("observer_gain", &G::observer_gain, "1/s", 0, 1e4, "L of the friction observer").at("L"),
      option<G>("observer_proportional", &G::observer_proportional, "1/s", 0, 1e4, "L_p of the friction observer")
          .at("Lp"),
      option<G>("observer_integral", &G::observer_integral, "1/s²", 0, 1e6,
                "L_i of the friction observer, below L_p²/2 (0: PD)")
          .at("Li"),
      option<G>("gravity_scale", &G::gravity_scale, "", 0, 1, "fraction of g(q) the controller adds"),
      option<G>("feedforward_scale", &G::feedforward_scale, "", 0, 1,
                "fraction of the inverse-dynamics feed-forward τ_ff added"),
  };
}

}  // namespace

const OptionTable<ControllerOptions>& controllerOptionTable() {
  static const OptionTable<ControllerOptions> table = makeControllerTable();
  return table;
}
const OptionTable<CollisionOptions>& collisionOptionTable() {
  static const OptionTable<CollisionOptions> table = makeCollisionTable();
  return table;
}
const OptionTable<CollisionDetectorOptions>& collisionDetectorOptionTable() {
  static const OptionTable<CollisionDetectorOptions> table = makeDetectorTable();
  return table;
}
const OptionTable<CollisionThresholds>& collisionThresholdTable() {
  static const OptionTable<CollisionThresholds> table = makeThresholdTable();
  return table;
}
const OptionTable<DampingDesignOptions>& dampingDesignOptionTable() {
  static const OptionTable<DampingDesignOptions> table = makeDampingDesignTable();
  return table;
}
const OptionTable<PowerForceLimits>& powerForceLimitTable() {
  static const OptionTable<PowerForceLimits> table = makeLimitsTable();
  return table;
}
const OptionTable<GainSet>& gainTable() {
  static const OptionTable<GainSet> table = makeGainTable();
  return table;
}

}  // namespace compliant
