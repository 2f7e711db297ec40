// The dynamic_reconfigure parameters of one arm, built from its actual joints (any number of them), and the
// mapping between their values and what the arm is sent (GainSet through ArmRuntime::sendGains, a blend
// through sendBlend) or what the ROS side checks (InputLimits). Non-real-time.
//
// Names (group):
//   ramp_time, blend                                              (motion)      [s], [0 joint … 1 task]
//   <joint>_stiffness, <joint>_damping                            (<joint>)     K_q [N·m/rad], D_q [N·m·s/rad]
//   <joint>_observer_L, <joint>_observer_Lp, <joint>_observer_Li  (<joint>)     L, L_p [1/s], L_i [1/s²]
//   <joint>_velocity_limit                                        (<joint>)     [rad/s], ≤ URDF
//   task_stiffness_{x,y,z,rx,ry,rz}, task_damping_{…}             (task)        diagonal of K_x, D_x
//   position_limit_margin                                         (limits)      [rad]
//   contact_scale, collision_detection                            (collision)   threshold scale, on/off
//     (only with collision monitoring; addCollisionTuning): the contact scale sent is contact_scale, or ∞
//     when collision_detection is false. The reaction is not here: the controller fixes it at start-up.
// Task gains edit the diagonal only; off-diagonal entries of a full 6×6 profile are kept.
#pragma once

#include <string>
#include <vector>

#include "compliant/control/gains.hpp"
#include "compliant_control_ros/conversions.hpp"
#include "compliant_control_ros/reconfigure_server.hpp"

namespace compliant::ros_bridge {

struct TuningLayout {
  std::vector<std::string> groups;
  std::vector<ReconfigureParam> params;
};

extern const char* const kTaskAxes[6];  // x y z rx ry rz

// Ranges: gains from 0 to generous bounds (or 4× the initial value if larger), velocity limits up to
// `limits.max_velocity` (the URDF's), blend [0, 1], ramp_time [0, 10] s.
TuningLayout makeTuningLayout(const std::vector<std::string>& joints, const GainSet& gains, double blend,
                              double ramp_time, const InputLimits& limits);

// Adds the "collision" group and its two parameters (contact_scale [0.1, 100], default 1; collision_detection).
void addCollisionTuning(TuningLayout& layout);
// The contact scale the collision parameters in `values` ask for: contact_scale, or ∞ when detection is off.
double contactScaleOf(const ParamValues& values);

// GainSet → the gain parameters (diagonals of the task gains).
void gainsToValues(const GainSet& gains, const std::vector<std::string>& joints, ParamValues& values);
// The gain parameters → `gains` (shape kept; only the diagonal of the task matrices is written).
void valuesToGains(const ParamValues& values, const std::vector<std::string>& joints, GainSet& gains);
// valuesToGains, then the gain rules every door applies (checkGains, gains.hpp): false — `gains` unchanged, `why`
// naming the parameter, the field, the joint and the value ("arm_joint_2_damping refused (joint_damping[1]: -1
// is outside [0, 10000]); the arm keeps its gains") — when the tuned set breaks them. Set-up (allocates).
bool tuneGains(const ParamValues& values, const std::vector<std::string>& joints, GainSet& gains, std::string& why);
// The limit parameters → `limits` (velocity limits, margin).
void valuesToLimits(const ParamValues& values, const std::vector<std::string>& joints, InputLimits& limits);
// Whether any of `names` is a gain parameter (as opposed to ramp_time, blend or a limit).
bool touchesGains(const std::vector<std::string>& names);

}  // namespace compliant::ros_bridge
