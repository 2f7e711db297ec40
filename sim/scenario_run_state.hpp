// ScenarioRun::Impl: one run's plant, arms, loop and per-cycle record (private to sim/, not installed).
// scenario_run.cpp builds and steps it; the metric families (metrics/) and run_output.cpp read it after
// the run.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#include "compliant/sim/pin_pick_insert_source.hpp"
#include "compliant/sim/scenario_run.hpp"
#include "compliant/sim/scenario_targets.hpp"

namespace compliant {

constexpr int kSimArmJoints = 7;  // joints per Gen3 arm
using SimArmVector = Eigen::Matrix<double, kSimArmJoints, 1>;

struct ArmRecord {
  Eigen::Vector3d p, p_des;  // tool position, measured FK(q) and commanded FK(q*), world [m]
  SimArmVector q, q_des;     // [rad]
  SimArmVector tau, tau_J;   // command and sensor [N·m]
};

// One cycle as the recorder saw it (fixed-size members only: a preallocated vector of these never
// allocates when a sample is added).
struct Sample {
  double t = 0.0;  // [s]
  int phase = -1;  // PinInsertionSource::Phase (PinPickInsertSource::Phase), −1 without one
  ArmRecord arm[2];
  // contact force on the pin (MuJoCo), world [N]: all of it; with the pick, the hole block's only
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  double fz_est = 0.0;                                   // from joint torques through Jᵀ, world z [N]
  Eigen::Vector3d dist_point = Eigen::Vector3d::Zero();  // first disturbance's application point, world [m]
  Eigen::Vector3d applied = Eigen::Vector3d::Zero();     // force applied by the disturbances, world [N]
  double tip_depth = 0.0;                                // pin tip below the real hole top [m]
  double torque_step = 0.0;                              // max_j |τ_k − τ_{k−1}| over both arms [N·m]
  int rate_limited = 0;                                  // arms whose command hit the torque-rate limit
  Eigen::Vector3d obstacle = Eigen::Vector3d::Zero();    // contact force on the obstacle body (MuJoCo), world [N]
  // Collision monitoring per arm (ControlOutput of this cycle): latched, the contact scale in force, and the
  // residual band: max_i |r_i| [N·m] and ‖F̂ linear‖ [N] (0 with monitoring off).
  bool collision[2] = {false, false};
  double contact_scale[2] = {1.0, 1.0};
  double residual[2] = {0.0, 0.0};
  double wrench[2] = {0.0, 0.0};
};

// "left_forearm" → "left": the arm a body of Frank belongs to ("" for neither).
std::string armOfBody(const std::string& body);

struct ScenarioRun::Impl {
  struct Arm {
    std::string name;
    const ArmSetup* setup = nullptr;
    std::unique_ptr<CompliantController> controller;
    std::unique_ptr<ArmRuntime> runtime;
    std::unique_ptr<ReferenceSource> source;  // nullptr: the follower holds
    std::unique_ptr<KinematicsData> kin_meas, kin_des;
    ArmTargetSpec spec;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // base link in the world
  };
  // A schedule event for one arm, its gain set built before the first cycle.
  struct Event {
    double t = 0.0;  // [s]
    std::size_t arm = 0;
    bool gains = false;        // true: send g
    bool blend_event = false;  // true: send blend
    GainSet g;
    double blend = 0.0, ramp = -1.0;  // ramp [s], < 0: the controller's default
    double contact_scale = -1.0;      // > 0: setContactScale (in the loop thread)
  };

  // A force from outside the scenario (ScenarioRun::setExternalForce), applied in the hook every cycle.
  struct ExternalForce {
    int body = -1;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   // world [N]
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // application point in the body frame [m]
  };

  Impl(const Scenario& scenario, int run, const VariantSpec* variant, const ScenarioRunOptions& options);
  int armIndex(const std::string& name) const;
  std::size_t recordedArms() const { return arms.size() < 2 ? arms.size() : 2; }

  const Scenario& s;
  const int index;             // repetition / variant number: noise seed, hole perturbation
  const VariantSpec* variant;  // nullptr: the scenario as written
  const ScenarioRunOptions options;
  ControllerSetup setup;
  ObserverMode mode = ObserverMode::kDefault;
  std::unique_ptr<MujocoPlant> plant;
  std::vector<Arm> arms;
  std::unique_ptr<ControlLoop> loop;
  std::vector<Event> events;
  std::size_t next_event = 0;
  std::vector<int> dist_body;  // MuJoCo body id per disturbance
  std::vector<ExternalForce> external;
  // Pin insertion: the source (owned by its arm) and the plant's truth for the metrics.
  PinInsertionSource* pin = nullptr;
  int pin_arm = -1, tip_site = -1, pin_body = -1;
  double real_hole_z = 0.0;           // world [m]
  bool pin_contact_declared = false;  // pin_insertion.contact_scale applied
  double pick_contact_scale = 1.0;    // the contact scale the pick last set (declared contact, holding, none)
  // Pick and insert (target pin_pick_insert): the source (owned by its arm) and the plant's truth; it shares
  // pin_arm, tip_site, pin_body, real_hole_z, max_depth and max_force with the pin insertion.
  PinPickInsertSource* pick = nullptr;
  int hole_body = -1;
  double fixture_top_z = 0.0;                           // world [m]
  Eigen::Vector3d real_hole = Eigen::Vector3d::Zero();  // the hole's top centre, world [m]
  int grasped = -1;  // when the lift ended: 1 the pin came out of the fixture, 0 not; −1 not yet
  Eigen::Vector3d grasp_offset = Eigen::Vector3d::Zero();  // then: real tip − believed tip, world [m]
  // The tip below the real hole top when the gripper opened, 0 off the hole's axis by 1 mm or more [m]; < 0 not yet
  double depth_at_release = -1.0;
  int obstacle_body = -1;                   // MuJoCo body of scenario.obstacle, −1 without one
  bool obstacle_in = false;                 // moved to its MJCF place
  double max_depth = 0.0, max_force = 0.0;  // [m], [N]
  // The first disturbance's static response predicted by the controller's linearised spring [m]; < 0: none.
  double expected_tool = -1.0, expected_point = -1.0;
  // Record.
  std::vector<Sample> samples;
  std::vector<float> controller_us, cycle_us;  // per cycle [µs]
  SimArmVector prev_tau[2];
  double hook_s = 0.0, wall_s = 0.0;  // wall time in the cycle hook, in the loop [s]
  std::size_t total = 0, done = 0;    // cycles
  std::vector<std::string> notes;

 private:
  GainSet forObserverMode(GainSet g) const;  // kPd: without the observer's integral
  void applyScenarioOptions(ControllerOptions& opt) const;
  void buildArms();
  void buildSources();
  void buildPickSource(std::size_t arm);  // target pin_pick_insert
  void drivePick();                       // the cycle hook's part for it
  void buildSchedule();
  void predictStaticResponse();
  void sendDue(double t);
  void record(const ControlLoop& l);
  static void hook(void* user, const ControlLoop& l, std::uint64_t) { static_cast<Impl*>(user)->record(l); }
};

}  // namespace compliant
