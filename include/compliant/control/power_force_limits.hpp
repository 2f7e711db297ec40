// Power and force limiting in the spirit of ISO/TS 15066 (ControllerOptions::limits), every limit off (inf) by
// default, so the paper's law is unchanged:
//   task_force_limit, task_torque_limit: the task spring's wrench −K_x·e is scaled along its own direction so
//     that its force stays within F_max [N] and its moment within M_max [N·m] — however far q* runs away from
//     the tip (a planner's jump, a lost hand-over), the spring never pulls harder than that. The damping
//     wrench is bounded separately (max_task_damping_wrench).
//   tool_speed_limit: above v_max [m/s] (the tip's linear speed, J(q_fb)·q̇ with the measured q̇), the law's
//     drive along the motion is taken out (its tip force along v̂, through the damped pseudo-inverse of Jᵀ,
//     when it pushes forward) and a braking force −D_v·(|v| − v_max)·v̂ at the tip comes in, through Jᵀ, in
//     every profile (joint-only included; not in a collision reaction, which holds the arm anyway).
//   energy_tank_capacity: the energy [J] a stiffness increase may inject into the springs' errors. The tank
//     starts full, is drawn by ½·eᵀ·ΔK·e of every gain, blend or profile change (at the last cycle's errors),
//     and refilled by what the law's damping dissipates (capped at the capacity): when it is empty, the ramp
//     waits for the arm to dissipate — a gain rise cannot make the controller non-passive by more than the
//     capacity.
#pragma once

#include <limits>

#include "compliant/core/option_table.hpp"
#include "compliant/core/spatial.hpp"

namespace compliant {

struct PowerForceLimits {
  static constexpr double kOff = std::numeric_limits<double>::infinity();
  double task_force_limit = kOff;      // F_max [N], > 0
  double task_torque_limit = kOff;     // M_max [N·m], > 0
  double tool_speed_limit = kOff;      // v_max [m/s], > 0
  double tool_speed_damping = 400.0;   // D_v [N·s/m], > 0: 0.1 m/s over v_max brakes with 40 N
  double energy_tank_capacity = kOff;  // [J], > 0

  bool anyTool() const { return tool_speed_limit < kOff; }
};
const OptionTable<PowerForceLimits>& powerForceLimitTable();  // control/option_tables.cpp

// Scales the spring wrench w = −K_x·e (6: force, moment) in place so that |force| ≤ force_limit and
// |moment| ≤ torque_limit, each along its own direction. Returns whether it cut. Real-time safe.
bool saturateSpringWrench(Vector6d& w, double force_limit, double torque_limit);

// The braking wrench (6; zero moment) at the tip for the tip velocity `twist` (6: linear first) above
// speed_limit: −damping·(|v| − v_max)·v̂, or zero below. Real-time safe.
Vector6d toolSpeedBrake(const Vector6d& twist, double speed_limit, double damping);

}  // namespace compliant
