// Scenario: what one simulated experiment is, as read from scenarios/NAME.yaml (non-real-time).
// Every key is validated; an error names the file, the line and the key:
//   "pin_insertion.yaml:12: plant.friction_scale: expected a number >= 0, got 'abc'".
// Schema (all times in s, lengths in m unless the key says _mm, forces in N):
//   name, description, duration (per run), repetitions (default 1), log_decimation (default 1)
//   controller: {config: config/frank.yaml, profile: combined, observer: pid|pd|off, motor_angle_from_torque,
//                torque_rate_limit, null_space_projection,
//                options: {any key of the config's options}  (merged into them map by map, every arm),
//                gains: {joint_stiffness, joint_damping, task_stiffness, task_damping, gravity_scale,
//                        feedforward_scale, L, Lp, Li}  (merged into every gain profile),
//                collision: {enabled, reaction, thresholds, ...}}  (replaces the config's options.collision)
//              options, gains and collision are the keys of setup/controller_setup.cpp, validated by its loader;
//              an error names the scenario's line of the offending key.
//   plant: {model, friction_scale, coulomb, viscous, stribeck_velocity, rotor_inertia, torque_noise_std, seed,
//           substeps, payload: {body, mass, com}}
//   initial: {keyframe: home, left: [7], right: [7]}
//   arms: {<arm>: {target: hold | joint_waypoints | sine | cartesian_waypoints | mirror | pin_insertion |
//                          pin_pick_insert, ...}}
//         (cartesian_waypoints: waypoints [{t, offset}], max_speed [m/s], default 0.25)
//   pin_insertion: {...}            (the routine's parameters, see PinInsertionSpec)
//   pin_pick: {...}                 (target pin_pick_insert: the pick and the planner, see PinPickSpec; its
//                                    insertion from the hover on takes pin_insertion's keys)
//   disturbances: [{body, force: [3], offset: [3] (body frame), start, end}]
//   schedule: [{t, arm: left|right|both, profile | blend, ramp, label, contact_scale}]
//             contact_scale: k > 0 or inf — CompliantController::setContactScale(k) from that cycle on, in
//             the loop thread (the cycle hook); k ≠ 1 declares intentional contact (false_positives skip it)
//   obstacle: {body, appear, hidden_offset: [3]}      (the body waits at hidden_offset until `appear` [s])
//   variants: [{name, observer, friction_scale, collision_reaction,
//               controller: {options, gains, collision}}]  (one run per variant; its controller block is
//               merged over the scenario's)
//   metrics: [names]; metric_options: {return_delay, rmse_window_start, rmse_window_length, settle_time}
#pragma once

#include "compliant/setup/yaml_reader.hpp"

#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "compliant/model/robot_model.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {

class ScenarioError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

enum class TargetKind { kHold, kJointWaypoints, kSine, kCartesianWaypoints, kMirror, kPinInsertion, kPinPickInsert };
enum class ObserverMode { kDefault, kOff, kPd, kPid };

struct JointWaypoint {
  double t = 0.0;
  Eigen::VectorXd q;      // absolute (n) [rad]; or
  bool relative = false;  // q is an offset from the initial configuration
  int line = 0;           // line of the waypoint in the scenario file (1-based; 0 = not from a file)
  std::string key;        // its dotted key, e.g. arms.left.waypoints[2]
};

struct CartesianWaypoint {
  double t = 0.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // tool position offset from its initial one, world [m]
};

struct ArmTargetSpec {
  TargetKind kind = TargetKind::kHold;
  std::vector<JointWaypoint> joint_waypoints;
  std::vector<CartesianWaypoint> cartesian_waypoints;
  Eigen::VectorXd sine_amplitude;  // (n) [rad]
  double sine_frequency = 0.5;     // [Hz]
  double sine_fade_in = 1.0;       // [s]
  double sine_start = 0.0;         // [s]
  std::string mirror_of;           // arm whose measured tool this one mirrors through y = 0
  // cartesian_waypoints: the front-end's tool speed limit [m/s] (max_speed); < 0: its default, 0.25 m/s
  double max_linear_speed = -1.0;
};

struct PinInsertionSpec {
  std::string arm = "right";
  std::string tip_site = "right_pin_tip";
  std::string tool_site = "right_tool";
  std::string hole_site = "hole_top";
  std::string hole_body = "hole_block";
  std::string pin_body = "right_pin";
  double approach_time = 2.0;  // [s] home → hover
  double settle_time = 0.5;    // [s] at the hover point
  double hover_mm = 5.0;       // above the estimated hole
  double descend_speed_mm_s = 5.0;
  double force_threshold_n = 4.0;  // |F̂z| that counts as contact
  double force_filter_hz = 20.0;   // first-order low-pass of the force estimate
  double press_mm = 3.0;           // z* below the contact height while searching
  double entry_drop_mm = 2.0;      // a drop this far below contact height ends the search
  double success_depth_mm = 5.0;   // success: tip this far below the contact height
  double insert_depth_mm = 20.0;   // z* goes this far below the contact height
  double hold_time = 1.0;          // [s] after reaching the insertion depth
  double spiral_r0_mm = 5.0;       // r = r0·e^(growth·θ)
  double spiral_growth = 0.02;     // [1/rad]
  double spiral_step_deg = 4.0;
  int spiral_steps = 120;
  double spiral_step_time = 0.05;  // [s] per step
  double hole_error_mm = 1.0;      // per-axis uniform error of the hole estimate, per repetition
  // > 0 (∞ allowed): the contact scale of the arm's collision detector from the descent on (the routine's
  // intentional contact); ≤ 0: the detector keeps its scale.
  double contact_scale = -1.0;
  std::uint32_t hole_seed = 7;
};

// The pick of target pin_pick_insert (PinPickInsertSource): the pin stands in its fixture, the planner knows
// its pose and the hole's from tags (with an error), moves the tool like a motion planner (minimum-jerk
// segments, peak speeds below), opens and closes the gripper through its driver.
struct PinPickSpec {
  std::string pin_body = "pin";  // free body; its frame is the head's top face, z along the pin
  std::string fixture_body = "pin_fixture";
  double grasp_depth_mm = 10.0;  // the head's top face this far below the tool frame in the grasp
  double pregrasp_mm = 60.0;     // pre-grasp this far above the grasp
  double lift_mm = 60.0;         // straight up out of the fixture (the shaft hangs 30 mm in it)
  double above_hole_mm = 40.0;   // the carry ends this far above the hover point
  double retract_mm = 60.0;      // straight up after the release
  double speed = 0.15;           // [m/s] peak tool speed of the free-space moves (approach, carry)
  double slow_speed = 0.03;      // [m/s] peak tool speed near the parts (to the grasp, lift, to the hover)
  double open_time = 0.5;        // [s] gripper opening before the approach
  double grip_time = 1.0;        // [s] from the close command to the lift (the pads close and squeeze)
  double release_time = 1.0;     // [s] from the open command to the retract
  double open_mm = 85.0;         // gripper opening commanded to open (the 2F-85's full stroke)
  double tag_sigma_mm = 1.0;     // tag position error, per axis, of the pin's and the hole's estimate
  // While the gripper holds the pin outside declared contact: the collision thresholds × this, declared like
  // a contact (setContactScale). The pin is a payload the controller's model lacks; its weight is in the
  // residual. 1: none.
  double holding_contact_scale = 1.0;
  std::uint32_t tag_seed = 11;
};

struct DisturbanceSpec {
  std::string body;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // world [N]
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // application point in the body frame [m]
  double start = 0.0, end = 0.0;                     // [s]
};

struct ScheduleEvent {
  double t = 0.0;
  std::string arm = "both";
  std::string profile;          // set the gains to this profile; or
  double blend = -1.0;          // ≥ 0: setBlend(blend)
  double ramp = -1.0;           // [s]; < 0: the controller's default
  std::string label;            // names the segment that starts here (per-mode metrics)
  double contact_scale = -1.0;  // > 0 (∞ allowed): setContactScale from this cycle on; ≤ 0: unchanged
};

// A body that appears during the run: parked at hidden_offset [m] (world) from its MJCF place, moved back
// there at `appear` [s] (the collision scenario's forearm).
struct ObstacleSpec {
  std::string body;
  double appear = 0.0;
  Eigen::Vector3d hidden_offset = Eigen::Vector3d::Zero();
};

// Set-up overrides of a scenario or a variant, kept as the scenario file's own YAML nodes (their marks give
// the line an error of the set-up loader is reported at). Null nodes: nothing to override.
struct ControllerOverrides {
  std::string key;       // where they are in the file: "controller" or "variants[2].controller"
  YAML::Node options;    // a map merged into the config's options (maps key by key, other values replaced)
  YAML::Node gains;      // a map merged into every gain profile
  YAML::Node collision;  // a map replacing options.collision
  bool empty() const { return !options.IsMap() && !gains.IsMap() && !collision.IsMap(); }

  ControllerOverrides() = default;
  ControllerOverrides(const ControllerOverrides&) = default;
  // yaml-cpp's Node::operator= writes into the node it refers to (the scenario file's tree, shared by every
  // copy); rebinding is what a copy means here.
  ControllerOverrides& operator=(const ControllerOverrides& o) {
    key = o.key;
    options.reset(o.options);
    gains.reset(o.gains);
    collision.reset(o.collision);
    return *this;
  }
};

struct VariantSpec {
  std::string name;
  ObserverMode observer = ObserverMode::kDefault;
  double friction_scale = -1.0;    // < 0: the plant's
  std::string collision_reaction;  // ignore | stop | float | retract; empty: the scenario's
  ControllerOverrides controller;  // over the scenario's
};

struct Scenario {
  std::string source;  // path of the YAML file
  std::string name, description;
  double duration = 5.0;
  int repetitions = 1;
  int log_decimation = 1;

  std::string controller_config = "config/frank.yaml";
  std::string profile = "combined";
  ObserverMode observer = ObserverMode::kDefault;
  double torque_rate_limit = -1.0;  // < 0: the config's
  bool null_space_projection = false;
  bool null_space_set = false;
  // controller.motor_angle_from_torque (with flexible_joint_offset): the motor angle θ = q + K_s⁻¹·τ_J for the
  // observer, what an elastic plant needs (sim/README.md); < 0: the config's.
  int motor_angle_from_torque = -1;
  ControllerOverrides controller;  // controller.options, .gains, .collision

  PlantOptions plant;
  std::string keyframe = "home";
  std::map<std::string, Eigen::VectorXd> initial;  // per arm
  std::map<std::string, ArmTargetSpec> targets;    // per arm; missing = hold
  bool has_pin_insertion = false;
  PinInsertionSpec pin;
  bool has_pin_pick = false;  // target pin_pick_insert: `pin` holds its insertion, `pick` the rest
  PinPickSpec pick;
  std::vector<DisturbanceSpec> disturbances;
  bool has_obstacle = false;
  ObstacleSpec obstacle;
  std::vector<ScheduleEvent> schedule;
  std::vector<VariantSpec> variants;
  std::vector<std::string> metrics;

  double return_delay = 2.0;         // [s] after a disturbance ends, for return errors
  double rmse_window_start = 0.0;    // [s] into each run (pin_pick_insert: after the lift-off)
  double rmse_window_length = 24.0;  // [s]
  double settle_time = 0.0;          // [s] ignored at the start of each run for RMSE metrics
};

// Throws ScenarioError. Relative paths (controller.config, plant.model) are resolved against `root`
// (the repository) when given, else against the scenario file's directory's parent.
Scenario loadScenario(const std::string& path, const std::string& root = "");

// Throws ScenarioError "<file>:<line>: <key>.q: <joint> = X rad outside the limits [lo, hi]" when a joint
// waypoint of `spec` (absolute, or an offset from q0 (n) [rad], the arm's initial configuration) lies
// beyond a position limit of `model` (continuous joints have none). The run checks every arm's waypoints
// this way before the first cycle; call it yourself to check a scenario without running it.
void checkJointWaypoints(const std::string& source, const std::string& arm, const ArmTargetSpec& spec,
                         const RobotModel& model, const Eigen::VectorXd& q0);

// The controller set-up a run of `scenario` (and `variant`, if given) uses: controller.config with the
// scenario's overrides, then the variant's, merged in. Throws ScenarioError naming the scenario file, the
// line and the key when an override is wrong, ConfigError / ModelError for the config itself.
ControllerSetup loadScenarioControllerSetup(const Scenario& scenario, const VariantSpec* variant = nullptr);

// Names of the metrics the runner knows (for validation and `list`).
const std::vector<std::string>& knownMetrics();

}  // namespace compliant
