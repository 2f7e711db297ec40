// RobotModel, the controller set-up and CompliantController for Python (python/compliant_control).
// The objects are the C++ ones; only the arguments are converted (arrays.hpp).
#include <pybind11/stl.h>

#include <chrono>

#include "arrays.hpp"
#include "bindings.hpp"
#include "compliant/control/compliant_controller.hpp"
#include "compliant/model/dynamics.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "option_properties.hpp"

namespace compliant::python {

namespace {

Eigen::Index dofOf(const RobotModel& m) { return static_cast<Eigen::Index>(m.dof()); }

// One controller with its state and target storage, sized once: update() copies the arguments into them
// (same sizes, no allocation) and calls the C++ update().
class PyController {
 public:
  PyController(const RobotModel& model, const ControllerOptions& options, const GainSet& gains)
      : controller_(model, options, gains), state_(dofOf(model)), target_(dofOf(model)) {}

  CompliantController& get() { return controller_; }
  const CompliantController& get() const { return controller_; }

  void start(const py::handle& q, const py::handle& dq, const py::handle& tau_J) {
    fillState(q, dq, tau_J);
    controller_.start(state_);
  }

  ControlOutput update(const py::handle& q, const py::handle& dq, const py::handle& tau_J, const py::handle& q_d,
                       const py::handle& dq_d, const py::handle& ddq_d, double dt) {
    fillState(q, dq, tau_J);
    const Eigen::Index n = state_.q.size();
    target_.q = VectorArg(q_d, "q_d", n).map();
    if (dq_d.is_none()) {
      target_.dq.setZero();
    } else {
      target_.dq = VectorArg(dq_d, "dq_d", n).map();
    }
    if (ddq_d.is_none()) {
      target_.ddq.setZero();
    } else {
      target_.ddq = VectorArg(ddq_d, "ddq_d", n).map();
    }
    return controller_.update(state_, target_, dt);  // NaN in: a status and the safe command, as in C++
  }

  // Benchmark baseline (python/bench): n C++ update() calls on the last update's inputs, no Python in
  // between; returns the wall time [s].
  double timeUpdates(std::size_t n, double dt) {
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) controller_.update(state_, target_, dt);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  void fillState(const py::handle& q, const py::handle& dq, const py::handle& tau_J) {
    const Eigen::Index n = state_.q.size();
    state_.q = VectorArg(q, "q", n).map();
    state_.dq = VectorArg(dq, "dq", n).map();
    state_.tau_J = VectorArg(tau_J, "tau_J", n).map();
  }

  CompliantController controller_;
  JointState state_;
  JointTarget target_;
};

// A KinematicsData per call: fk/jacobian/gravity are conveniences off the real-time path.
KinematicsData computed(const RobotModel& m, const py::handle& q, unsigned outputs) {
  KinematicsData kin(m);
  kin.compute(VectorArg(q, "q", dofOf(m)).requireFinite().map(), outputs);
  return kin;
}

// A DynamicsData per call, like computed(): M(q), C(q, q̇)·q̇, g(q) and the observer's terms.
py::dict dynamicsDict(const RobotModel& m, const py::handle& q, const py::handle& dq) {
  const Eigen::Index n = dofOf(m);
  const VectorArg qa(q, "q", n);
  qa.requireFinite();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  if (!dq.is_none()) v = VectorArg(dq, "dq", n).requireFinite().map();
  DynamicsData dyn(m);
  dyn.compute(qa.map(), v, DynamicsData::kAll);
  py::dict d;
  d["mass_matrix"] = matrixToNumpy(dyn.massMatrix());
  d["coriolis"] = toNumpy(dyn.coriolisTorque());
  d["gravity"] = toNumpy(dyn.gravityTorque());
  d["momentum"] = toNumpy(dyn.momentum());
  d["coriolis_transpose"] = toNumpy(dyn.coriolisTransposeTorque());
  return d;
}

}  // namespace

void bindControl(py::module_& m) {
  py::enum_<JointKind>(m, "JointKind")
      .value("revolute", JointKind::kRevolute)
      .value("continuous", JointKind::kContinuous)
      .value("prismatic", JointKind::kPrismatic);

  py::class_<RobotModel>(m, "RobotModel",
                         "A serial chain from base_link to tip_link of a URDF (immutable). Poses in the base "
                         "frame [m]; Jacobian base-aligned at the tip, linear rows first.")
      .def_static("from_urdf_file", &RobotModel::fromUrdfFile, py::arg("path"), py::arg("base_link"),
                  py::arg("tip_link"),
                  "A RobotModel of the chain base_link -> tip_link of a URDF file; ModelError for a missing link or a "
                  "malformed file.")
      .def_static("from_urdf_string", &RobotModel::fromUrdfString, py::arg("urdf_xml"), py::arg("base_link"),
                  py::arg("tip_link"), "As from_urdf_file, from the URDF's XML text.")
      .def_property_readonly("dof", &RobotModel::dof, "Number of joints n of the chain.")
      .def_property_readonly("base_link", &RobotModel::baseLink,
                             "Name of the chain's base link (the frame of fk() and jacobian()).")
      .def_property_readonly("tip_link", &RobotModel::tipLink, "Name of the chain's tip link (the tool).")
      .def_property_readonly("joint_names", &RobotModel::jointNames, "The n joint names, base to tip.")
      .def_property_readonly("joint_kinds", &RobotModel::jointKinds,
                             "The n JointKind values (revolute, continuous, prismatic).")
      .def_property_readonly(
          "lower_limits", [](const RobotModel& r) { return toNumpy(r.lowerLimits()); },
          "Lower position limits (n,) [rad] (prismatic: [m]); -inf for a continuous joint.")
      .def_property_readonly(
          "upper_limits", [](const RobotModel& r) { return toNumpy(r.upperLimits()); },
          "Upper position limits (n,) [rad] (prismatic: [m]); +inf for a continuous joint.")
      .def_property_readonly(
          "velocity_limits", [](const RobotModel& r) { return toNumpy(r.velocityLimits()); },
          "Velocity limits of the URDF (n,) [rad/s] (prismatic: [m/s]).")
      .def_property_readonly(
          "effort_limits", [](const RobotModel& r) { return toNumpy(r.effortLimits()); },
          "Effort limits of the URDF (n,) [N·m] (prismatic: [N]).")
      .def_property_readonly(
          "gravity_acceleration", [](const RobotModel& r) { return toNumpy(Eigen::VectorXd(r.gravity())); },
          "Gravity acceleration in the base frame (3,) [m/s²].")
      .def_property_readonly(
          "base_pose_in_root",
          [](const RobotModel& r) { return matrixToNumpy(Eigen::MatrixXd(r.basePoseInRoot().matrix())); },
          "Pose of base_link in the URDF's root frame, (4, 4) homogeneous transform [m].")
      .def_property_readonly("moving_mass", &RobotModel::movingMass,
                             "Total mass of the links that move with the chain (everything after the base link) [kg].")
      .def(
          "fk",
          [](const RobotModel& r, const py::handle& q) {
            return matrixToNumpy(Eigen::MatrixXd(computed(r, q, KinematicsData::kPose).tipPose().matrix()));
          },
          py::arg("q"), "Tip pose in the base frame at q (n,) [rad]: a (4, 4) homogeneous transform.")
      .def(
          "jacobian",
          [](const RobotModel& r, const py::handle& q) {
            return matrixToNumpy(Eigen::MatrixXd(computed(r, q, KinematicsData::kJacobian).jacobian()));
          },
          py::arg("q"), "Geometric Jacobian (6, n) at q: base-aligned, tip reference point, linear rows first.")
      .def(
          "gravity",
          [](const RobotModel& r, const py::handle& q) {
            return toNumpy(computed(r, q, KinematicsData::kGravity).gravityTorque());
          },
          py::arg("q"), "Gravity torques g(q) (n,) [N·m].")
      .def(
          "mass_matrix",
          [](const RobotModel& r, const py::handle& q) {
            DynamicsData dyn(r);
            dyn.compute(VectorArg(q, "q", dofOf(r)).requireFinite().map(), DynamicsData::kMass);
            return matrixToNumpy(dyn.massMatrix());
          },
          py::arg("q"), "Joint-space inertia M(q) (n, n) [kg·m²], symmetric positive definite.")
      .def("dynamics", &dynamicsDict, py::arg("q"), py::arg("dq") = py::none(),
           "τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) at q, dq (n,) (dq default zero), one pass (model/dynamics.hpp): "
           "{mass_matrix (n, n), coriolis C·q̇ (n,), gravity g (n,), momentum p = M·q̇ (n,), coriolis_transpose "
           "Cᵀ·q̇ (n,)} [SI]. C is the Christoffel factorisation (Ṁ = C + Cᵀ).")
      .def("__repr__", [](const RobotModel& r) {
        return "<RobotModel " + r.baseLink() + " -> " + r.tipLink() + ", " + std::to_string(r.dof()) + " joints>";
      });

  py::class_<GainSet> gains(m, "GainSet",
                            "Gains of the compliant law (one profile). Per-joint vectors (n,), 6x6 task gains; "
                            "one property per row of the gain table (docs/options.md).");
  gains.def(py::init<Eigen::Index>(), py::arg("n"))
      .def_property_readonly("dof", &GainSet::dof, "Number of joints n the gain set is sized for.")
      .def(
          "copy", [](const GainSet& g) { return GainSet(g); }, "An independent copy.");
  defineOptionProperties(gains, gainTable());

  py::class_<ControllerOptions> options(m, "ControllerOptions",
                                        "The controller's options (config/*.yaml 'options'): one property per row of "
                                        "its option table (docs/options.md); enumerations as their names.");
  options.def_readwrite("limits", &ControllerOptions::limits, "PowerForceLimits (every limit off by default)")
      .def_readwrite("damping_design", &ControllerOptions::damping_design, "DampingDesignOptions (off by default)")
      .def_readwrite("collision", &ControllerOptions::collision,
                     "CollisionOptions (off by default); edit a copy() of a set-up's options before building a "
                     "controller from it.")
      .def(
          "copy", [](const ControllerOptions& o) { return ControllerOptions(o); }, "An independent copy.");
  defineOptionProperties(options, controllerOptionTable());

  py::class_<ArmSetup>(m, "ArmSetup", "One arm of a controller configuration: model, options, gain profiles.")
      .def_readonly("name", &ArmSetup::name, "The arm's name in the configuration (e.g. left).")
      .def_readonly("model", &ArmSetup::model, "The arm's RobotModel.")
      .def_readonly("options", &ArmSetup::options, "The arm's ControllerOptions.")
      .def_readonly("profiles", &ArmSetup::profiles, "Gain profiles by name: {name: GainSet}.")
      .def_readonly("initial_profile", &ArmSetup::initial_profile, "Name of the profile the arm starts with.")
      .def_readonly("blend_joint_profile", &ArmSetup::blend_joint_profile,
                    "Name of the joint-space end of the blend (blend 0).")
      .def_readonly("blend_task_profile", &ArmSetup::blend_task_profile,
                    "Name of the task-space end of the blend (blend 1).")
      .def("profile", &ArmSetup::profile, py::arg("name"), py::return_value_policy::reference_internal,
           "The gain profile `name` (ConfigError naming the known ones when absent).");

  py::class_<ControllerSetup>(m, "ControllerSetup", "Every arm of a controller configuration file.")
      .def_readonly("source", &ControllerSetup::source, "The configuration file it was read from.")
      .def_readonly("urdf_path", &ControllerSetup::urdf_path, "The URDF file the arms' models come from.")
      .def_readonly("arms", &ControllerSetup::arms, "Every arm's ArmSetup, in file order.")
      .def("arm", &ControllerSetup::arm, py::arg("name"), py::return_value_policy::reference_internal,
           "The ArmSetup of arm `name` (ConfigError naming the known ones when absent).");

  m.def("_load_setup", &loadControllerSetup, py::arg("yaml_path"),
        "The ControllerSetup of a configuration file (compliant_control.load_setup resolves names).");
  m.def("_load_setup_from_string", &loadControllerSetupFromString, py::arg("yaml_text"), py::arg("base_dir"),
        py::arg("source_name") = "<string>",
        "The ControllerSetup of configuration YAML text; relative paths are taken from base_dir.");

  py::enum_<ControlStatus>(m, "ControlStatus")
      .value("ok", ControlStatus::kOk)
      .value("restarted", ControlStatus::kRestarted)
      .value("bad_size", ControlStatus::kBadSize)
      .value("non_finite_input", ControlStatus::kNonFiniteInput)
      .value("bad_period", ControlStatus::kBadPeriod)
      .value("non_finite_output", ControlStatus::kNonFiniteOutput)
      .def_property_readonly(
          "description", [](ControlStatus s) { return std::string(toString(s)); },
          "The status as text (e.g. non_finite_input).")
      .def_property_readonly(
          "is_fault", [](ControlStatus s) { return isFault(s); },
          "Whether the status is a fault (the command is the safe one).");

  // Outputs are copies owned by the Python object; their arrays are read-only views into it.
  py::class_<ControlOutput>(m, "ControlOutput",
                            "One cycle's command and its terms (n,) [N·m], its limiter flags, and the collision "
                            "stage's outputs (options.collision.enabled; else False, kind none and zeros).")
      .def_readonly("tau", &ControlOutput::tau, "The command τ (n,) [N·m] written to the arm.")
      .def_readonly("tau_joint", &ControlOutput::tau_joint, "τ_q, the joint spring-damper term (n,) [N·m].")
      .def_readonly("tau_task", &ControlOutput::tau_task, "τ_x = Jᵀ·F, the task spring-damper term (n,) [N·m].")
      .def_readonly("tau_friction", &ControlOutput::tau_friction,
                    "τ̂_f, the friction observer's compensation (n,) [N·m].")
      .def_readonly("gravity", &ControlOutput::gravity,
                    "g(q) (n,) [N·m], whoever adds it (the controller adds gravity_scale·g).")
      .def_readonly("tau_velocity", &ControlOutput::tau_velocity,
                    "The velocity-limiting torque added to τ (n,) [N·m]: joints and tool (zeros below the onsets).")
      .def_readonly("tau_feedforward", &ControlOutput::tau_feedforward,
                    "feedforward_scale·((M(q*) + B)q̈* + C(q*, q̇*)q̇*), the feed-forward added to τ (n,) [N·m].")
      .def_readonly("task_force_limited", &ControlOutput::task_force_limited,
                    "Whether the task spring's wrench was cut to its limits this cycle (options.limits).")
      .def_readonly("tool_speed_limited", &ControlOutput::tool_speed_limited,
                    "Whether the tool was braked this cycle for being above its speed limit.")
      .def_readonly("energy_tank", &ControlOutput::energy_tank, "energy left in the tank [J] (inf: none)")
      .def_readonly("status", &ControlOutput::status,
                    "The cycle's ControlStatus (ok, or the fault that gave the safe command).")
      .def_readonly("saturated", &ControlOutput::saturated, "Whether a joint hit its torque limit this cycle.")
      .def_readonly("rate_limited", &ControlOutput::rate_limited,
                    "Whether a joint hit the torque-rate limit this cycle.")
      .def_readonly("velocity_limited", &ControlOutput::velocity_limited,
                    "Whether a joint was above the velocity-limiting onset this cycle.")
      .def_readonly("collision", &ControlOutput::collision, "a collision is latched (until reset_collision())")
      .def_readonly("collision_reacting", &ControlOutput::collision_reacting,
                    "the reaction (stop, float) is in the command, fully or fading out")
      .def_readonly("collision_event", &ControlOutput::collision_event, "the latched CollisionEvent (kind none: none)")
      .def_readonly("external_torque", &ControlOutput::external_torque,
                    "r, the momentum observer's estimate of τ_ext (n,) [N·m] (zeros with collision monitoring off)")
      .def_readonly("external_wrench", &ControlOutput::external_wrench,
                    "F̂ (6,) [N; N·m], base-aligned, at the tip (zeros with collision monitoring off)");

  py::class_<PyController>(m, "CompliantController",
                           "The compliant law for one arm (control/compliant_controller.hpp). update() runs one "
                           "cycle; a NaN input yields ControlStatus.non_finite_input and the safe command, as "
                           "in C++.")
      .def(py::init<const RobotModel&, const ControllerOptions&, const GainSet&>(), py::arg("model"),
           py::arg("options"), py::arg("gains"), py::keep_alive<1, 2>(),
           "From a model, options and a GainSet sized for it (InvalidArgument when not).")
      .def(py::init([](const ArmSetup& arm, const std::string& profile) {
             auto c = std::make_unique<PyController>(arm.model, arm.options,
                                                     arm.profile(profile.empty() ? arm.initial_profile : profile));
             c->get().setBlendProfiles(arm.profile(arm.blend_joint_profile), arm.profile(arm.blend_task_profile));
             return c;
           }),
           py::arg("arm"), py::arg("profile") = "", py::keep_alive<1, 2>(),
           "From an ArmSetup of load_setup(): its model and options, `profile` (default: the initial one) and "
           "its blend profiles.")
      .def("start", &PyController::start, py::arg("q"), py::arg("dq"), py::arg("tau_J"),
           "Initialises the nominal state to the measured q, dq (n,) [rad, rad/s] and tau_J (n,) [N·m], so a (re)start "
           "makes no torque jump; update() calls it itself on its first cycle and after a fault.")
      .def("update", &PyController::update, py::arg("q"), py::arg("dq"), py::arg("tau_J"), py::arg("q_d"),
           py::arg("dq_d") = py::none(), py::arg("ddq_d") = py::none(), py::arg("dt") = 0.001,
           "One cycle: measured q, dq, tau_J and desired q_d (dq_d, ddq_d default zero), dt [s].")
      .def(
          "set_gains",
          [](PyController& c, const GainSet& g, double ramp) {
            // The controller's own check (gains.hpp's rules) and its reason: the field, the joint, the value.
            if (c.get().setGains(g, ramp)) return;
            const GainSet& shape = c.get().activeGains();
            const bool shaped = g.dof() == shape.dof() && g.sameShape(shape);
            throw InvalidArgument(std::string("set_gains: ") +
                                  (shaped ? ""
                                          : "the gain set does not have the controller's shape (" +
                                                std::to_string(shape.dof()) + " joints): ") +
                                  c.get().lastGainRefusal().reason);
          },
          py::arg("gains"), py::arg("ramp_time") = -1.0,
          "Ramps to `gains` over ramp_time [s] (negative: the options' ramp_time). Raises ValueError naming the "
          "field, joint and value when the set breaks the gain rules (negative or non-finite per-joint gains, "
          "task matrices not symmetric positive semi-definite, an unstable observer, scales outside [0, 1]); the "
          "gains in force stay.")
      .def(
          "set_blend",
          [](PyController& c, double beta, double ramp) {
            if (!c.get().setBlend(beta, ramp)) throw py::value_error("set_blend: blend and ramp must be finite");
          },
          py::arg("blend"), py::arg("ramp_time") = -1.0,
          "Ramps to the gains interpolated between the blend profiles: 0 the joint profile, 1 the task profile "
          "(clamped to [0, 1]), over ramp_time [s] (negative: options.ramp_time).")
      .def(
          "stop", [](PyController& c) { c.get().stop(); },
          "Marks the controller stopped: the next start() (or update()) begins from gravity compensation, as after "
          "construction.")
      .def(
          "reset_collision", [](PyController& c, double ramp) { return c.get().resetCollision(ramp); },
          py::arg("ramp_time") = -1.0,
          "Clears the collision latch; a reaction in force fades out over ramp_time [s] (negative: the options' "
          "ramp_time) while the law's gains ramp up from zero. Returns False when collision monitoring is off.")
      .def(
          "set_contact_scale",
          [](PyController& c, double k) {
            // Bad input raises, as set_gains and set_blend do; monitoring off is a state, not an error.
            if (!(k > 0.0))
              throw py::value_error("set_contact_scale: expected a scale k > 0 (inf = detection off), got " +
                                    std::to_string(k));
            return c.get().setContactScale(k);
          },
          py::arg("k"),
          "Multiplies every collision threshold by k in (0, inf] (inf: detection off) for intentional contact. "
          "Returns False (nothing changes) when collision monitoring is off.")
      .def_property_readonly(
          "contact_scale",
          [](const PyController& c) -> py::object {
            const CollisionMonitor* mon = c.get().collisionMonitor();
            return mon ? py::object(py::float_(mon->detector().contactScale())) : py::object(py::none());
          },
          "The contact scale in force (None when collision monitoring is off).")
      .def_property_readonly(
          "options", [](const PyController& c) { return ControllerOptions(c.get().options()); },
          "A copy of the options in force, defaults filled in (e.g. options.collision.stop_stiffness).")
      .def_property_readonly(
          "time", [](const PyController& c) { return c.get().time(); },
          "Σ dt of the valid cycles since construction [s] (the clock of CollisionEvent.time)")
      .def("_time_updates", &PyController::timeUpdates, py::arg("n"), py::arg("dt") = 0.001,
           "Benchmark baseline: n update() calls in C++ on the last update()'s inputs; wall seconds.")
      .def_property_readonly(
          "model", [](const PyController& c) -> const RobotModel& { return c.get().model(); },
          py::return_value_policy::reference_internal, "The controller's RobotModel.")
      .def_property_readonly(
          "active_gains", [](const PyController& c) { return GainSet(c.get().activeGains()); },
          "The gains in force this cycle (ramps and blend applied), a copy.")
      .def_property_readonly(
          "last_output", [](const PyController& c) { return ControlOutput(c.get().lastOutput()); },
          "The last update()'s ControlOutput, a copy.")
      .def_property_readonly(
          "fault_count", [](const PyController& c) { return c.get().faultCount(); },
          "Faults (cycles that gave the safe command) since construction.")
      .def_property_readonly(
          "started", [](const PyController& c) { return c.get().started(); },
          "Whether the controller is starting or running (False before the first cycle and after stop()).");
}

}  // namespace compliant::python
