// Collision monitoring for Python: the option structs of ControllerOptions::collision, the latched
// CollisionEvent a ControlOutput carries, and the MomentumObserver on its own (offline estimates of τ_ext and
// the tool wrench from logged or simulated q, q̇, τ_J). The objects are the C++ ones; the thresholds and gains
// are checked where C++ checks them (the controller's or observer's constructor, InvalidArgument naming them).
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "arrays.hpp"
#include "bindings.hpp"
#include "compliant/control/collision_options.hpp"
#include "compliant/control/momentum_observer.hpp"
#include "compliant/model/kinematics.hpp"
#include "option_properties.hpp"

namespace compliant::python {

namespace {

// Thresholds may be ∞ (that joint not checked) but not NaN: NaN would silently never trip.
void setThresholds(Eigen::VectorXd& field, const py::handle& v, const char* name) {
  const VectorArg a(v, name, -1);
  for (Eigen::Index j = 0; j < a.size(); ++j)
    if (std::isnan(a.map()[j]))
      throw py::value_error(std::string(name) + "[" + std::to_string(j) +
                            "]: expected a threshold > 0 (inf = off), got nan");
  field = a.map();
}

double thresholdScalar(double v, const char* name) {
  if (std::isnan(v)) throw py::value_error(std::string(name) + ": expected a threshold > 0 (inf = off), got nan");
  return v;
}

std::string eventRepr(const CollisionEvent& e) {
  if (e.kind == CollisionKind::kNone) return "<CollisionEvent none>";
  std::ostringstream s;
  s << "<CollisionEvent " << toString(e.kind);
  if (e.kind == CollisionKind::kJoint) s << " " << e.joint;
  s << " at t=" << e.time << " s: " << e.magnitude << " > " << e.threshold
    << (e.kind == CollisionKind::kToolForce ? " N" : " N·m") << (e.moving ? ", moving" : ", at rest") << ">";
  return s.str();
}

// A scalar applies to every joint; otherwise an (n,) array.
Eigen::VectorXd perJoint(const py::handle& v, const char* name, Eigen::Index n) {
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
    return Eigen::VectorXd::Constant(n, v.cast<double>());
  return VectorArg(v, name, n).map();  // finiteness and sign: the observer's constructor says what is wrong
}

// The observer with its inputs' storage, sized once (update() copies the arguments into it, no allocation).
class PyMomentumObserver {
 public:
  PyMomentumObserver(const RobotModel& model, const py::handle& gain, double torque_sensor_sign, double wrench_damping,
                     double max_period)
      : observer_(model, options(model, gain, torque_sensor_sign, wrench_damping, max_period)),
        kin_(model),
        state_(static_cast<Eigen::Index>(model.dof())) {}

  void reset(const py::handle& q, const py::handle& dq) {
    fill(q, dq, py::none());
    observer_.reset(state_.q, state_.dq);
  }

  ObserverStatus update(const py::handle& q, const py::handle& dq, const py::handle& tau_J, double dt) {
    fill(q, dq, tau_J);
    return observer_.update(state_, dt);  // NaN in: kRejected and nothing changes, as in C++
  }

  // F̂ from the last residual; J (6, n) defaults to the Jacobian at the last update's q.
  py::array_t<double> estimateWrench(const py::handle& J) {
    const auto n = static_cast<Eigen::Index>(state_.q.size());
    if (J.is_none()) {
      kin_.compute(state_.q, KinematicsData::kJacobian);
      return toNumpy(Eigen::VectorXd(observer_.estimateWrench(kin_.jacobian())));
    }
    const Jacobian jac = matrixArg(J, "jacobian", 6, n);
    return toNumpy(Eigen::VectorXd(observer_.estimateWrench(jac)));
  }

  const MomentumObserver& get() const { return observer_; }

 private:
  static MomentumObserverOptions options(const RobotModel& m, const py::handle& gain, double sign, double damping,
                                         double max_period) {
    MomentumObserverOptions o;
    o.gain = perJoint(gain, "gain", static_cast<Eigen::Index>(m.dof()));
    o.torque_sensor_sign = sign;
    o.wrench_damping = damping;
    o.max_period = max_period;
    return o;
  }

  void fill(const py::handle& q, const py::handle& dq, const py::handle& tau_J) {
    const auto n = static_cast<Eigen::Index>(state_.q.size());
    state_.q = VectorArg(q, "q", n).map();
    state_.dq = VectorArg(dq, "dq", n).map();
    if (!tau_J.is_none()) state_.tau_J = VectorArg(tau_J, "tau_J", n).map();
  }

  MomentumObserver observer_;
  KinematicsData kin_;
  JointState state_;
};

}  // namespace

void bindCollisionTypes(py::module_& m) {
  py::enum_<CollisionReaction>(m, "CollisionReaction", "What the controller does once a collision is latched.")
      .value("ignore", CollisionReaction::kIgnore, "report only; the law runs on")
      .value("stop", CollisionReaction::kStop, "hold the motor position measured at detection")
      .value("float", CollisionReaction::kFloat, "gravity compensation and joint damping only")
      .value("retract", CollisionReaction::kRetract,
             "back the tool off retract_distance along the estimated contact force, then hold");

  py::enum_<CollisionKind>(m, "CollisionKind", "What crossed its threshold.")
      .value("none", CollisionKind::kNone)
      .value("joint", CollisionKind::kJoint, "|r_i| of one joint [N·m]")
      .value("tool_force", CollisionKind::kToolForce, "‖F̂ force‖ at the tool [N]")
      .value("tool_torque", CollisionKind::kToolTorque, "‖F̂ torque‖ at the tool [N·m]");

  py::class_<CollisionEvent>(m, "CollisionEvent",
                             "The latched collision: the first crossing (the largest magnitude/threshold ratio if "
                             "several crossed in that cycle). kind none: nothing latched.")
      .def(py::init<>())
      .def_readonly("kind", &CollisionEvent::kind, "What crossed its threshold (CollisionKind; none: nothing latched).")
      .def_readonly("time", &CollisionEvent::time, "[s] the controller's clock at the cycle that crossed")
      .def_readonly("joint", &CollisionEvent::joint, "joint index (0-based) for kind joint, else -1")
      .def_readonly("magnitude", &CollisionEvent::magnitude, "|r_i| [N·m], ‖F̂ force‖ [N] or ‖F̂ torque‖ [N·m]")
      .def_readonly("threshold", &CollisionEvent::threshold, "the threshold crossed (contact scale applied)")
      .def_readonly("moving", &CollisionEvent::moving, "whether the moving threshold set was in force")
      .def("__repr__", &eventRepr);

  py::class_<CollisionThresholds>(m, "CollisionThresholds",
                                  "One threshold set: joint (n,) on |r_i| [N·m], force on ‖F̂ force‖ [N], torque on "
                                  "‖F̂ torque‖ [N·m]; each > 0, inf = not checked.")
      .def(py::init<>())
      .def_property(
          "joint", [](const CollisionThresholds& t) { return toNumpy(t.joint); },
          [](CollisionThresholds& t, const py::handle& v) { setThresholds(t.joint, v, "joint"); },
          "Per-joint thresholds on |r_i| (n,) [N·m] (empty: the controller's defaults).")
      .def_property(
          "force", [](const CollisionThresholds& t) { return t.force; },
          [](CollisionThresholds& t, double v) { t.force = thresholdScalar(v, "force"); },
          "Threshold on the tool force ‖F̂ force‖ [N].")
      .def_property(
          "torque", [](const CollisionThresholds& t) { return t.torque; },
          [](CollisionThresholds& t, double v) { t.torque = thresholdScalar(v, "torque"); },
          "Threshold on the tool torque ‖F̂ torque‖ [N·m].")
      .def(
          "copy", [](const CollisionThresholds& t) { return CollisionThresholds(t); }, "An independent copy.");

  py::class_<CollisionDetectorOptions> detector(m, "CollisionDetectorOptions",
                                                "The rest and moving threshold sets and when the arm counts as "
                                                "moving (control/collision_detector.hpp).");
  detector.def(py::init<>())
      .def_readwrite("rest", &CollisionDetectorOptions::rest, "CollisionThresholds in force while the arm is at rest.")
      .def_readwrite("moving", &CollisionDetectorOptions::moving,
                     "CollisionThresholds in force while the arm moves (see moving_speed).")
      .def(
          "copy", [](const CollisionDetectorOptions& o) { return CollisionDetectorOptions(o); },
          "An independent copy.");
  defineOptionProperties(detector, collisionDetectorOptionTable());

  m.def("gen3_collision_defaults", &gen3CollisionDefaults,
        "The proposed thresholds for a 7-joint Gen3 with observer gain 50 1/s (collision_detector.hpp).");

  py::class_<CollisionOptions> collision(m, "CollisionOptions",
                                         "ControllerOptions.collision: the momentum observer, thresholds and reaction "
                                         "(control/collision_options.hpp). Off by default. Empty vectors take the "
                                         "controller's defaults (CompliantController.options shows them).");
  collision.def(py::init<>())
      .def_readwrite("thresholds", &CollisionOptions::thresholds,
                     "The detector's CollisionDetectorOptions (rest and moving sets).")
      .def_readwrite("reaction", &CollisionOptions::reaction, "CollisionReaction once a collision latched")
      .def(
          "copy", [](const CollisionOptions& o) { return CollisionOptions(o); }, "An independent copy.");
  defineOptionProperties(collision, collisionOptionTable());
}

void bindMomentumObserver(py::module_& m) {
  py::enum_<ObserverStatus>(m, "ObserverStatus")
      .value("ok", ObserverStatus::kOk)
      .value("restarted", ObserverStatus::kRestarted, "first call, or dt > max_period: r = 0 from this state")
      .value("rejected", ObserverStatus::kRejected, "bad size, NaN/Inf or dt <= 0: nothing changed");

  py::class_<PyMomentumObserver>(
      m, "MomentumObserver",
      "The generalised-momentum observer (control/momentum_observer.hpp): r ≈ τ_ext (n,) [N·m], each r_i a "
      "first-order low-pass of bandwidth gain_i [1/s] of the external joint torque, from measured q, dq and the "
      "link-side joint torque = torque_sensor_sign × tau_J. The controller runs one when "
      "options.collision.enabled; this one is for offline use (logs, a simulator's states).")
      .def(py::init<const RobotModel&, const py::handle&, double, double, double>(), py::arg("model"),
           py::arg("gain") = 50.0, py::arg("torque_sensor_sign") = 1.0, py::arg("wrench_damping") = 0.01,
           py::arg("max_period") = 0.05, py::keep_alive<1, 2>(),
           "gain: K_O, a number or (n,) [1/s]; torque_sensor_sign: ±1 (Kinova: -1); wrench_damping: λ [m].")
      .def("reset", &PyMomentumObserver::reset, py::arg("q"), py::arg("dq"), "Starts from this state: r = 0.")
      .def("update", &PyMomentumObserver::update, py::arg("q"), py::arg("dq"), py::arg("tau_J"), py::arg("dt"),
           "One period of dt [s] ending at q, dq (n,); tau_J (n,) the joint torque over it as the sensor reads "
           "it. The first call resets instead.")
      .def("estimate_wrench", &PyMomentumObserver::estimateWrench, py::arg("jacobian") = py::none(),
           "F̂ = (J·Jᵀ + λ²·I)⁻¹·J·r (6,) [N; N·m], base-aligned, at the tip; J (6, n) defaults to the model's "
           "Jacobian at the last update's q. Only the tool wrench when the contact is at the tool.")
      .def_property_readonly(
          "residual", [](const PyMomentumObserver& o) { return toNumpy(o.get().residual()); }, "r (n,) [N·m]")
      .def_property_readonly(
          "wrench", [](const PyMomentumObserver& o) { return toNumpy(Eigen::VectorXd(o.get().wrench())); },
          "the last estimate_wrench() (6,) [N; N·m]")
      .def_property_readonly(
          "gain", [](const PyMomentumObserver& o) { return toNumpy(o.get().gain()); },
          "K_O, the observer gain per joint (n,) [1/s].")
      .def_property_readonly(
          "started", [](const PyMomentumObserver& o) { return o.get().started(); },
          "Whether the observer has been started (first update()).");
}

}  // namespace compliant::python
