// FrankSim: the simulated Frank of a scenario file for Python — sim/'s ScenarioRun (MujocoPlant, one
// CompliantController + ArmRuntime per arm, the ControlLoop on the simulated clock, the scenario's schedule
// and disturbances) driven from Python. Commands go through each ArmRuntime's own channels (setpoints,
// trajectories, gains, blend, stop, reference source), exactly as a C++ or ROS client sends them; the
// binding adds no control logic.
//
// Threads. step(n) runs the loop in the calling thread with the GIL released, holding the sim's mutex;
// observe(), reset(), apply_force() and render() take the mutex too (waiting without the GIL), so they see
// the state between cycles. The send_* commands do not take it: ArmRuntime's channels are wait-free and
// may be used while the loop runs (one producer per channel; the GIL serialises Python callers). They
// only wait for a reset() rebuilding the run (a shared lock that reset() takes exclusively).
#include <pybind11/stl.h>

#include <mujoco/mujoco.h>

#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#include "compliant/sim/scenario.hpp"
#include "compliant/sim/scenario_run.hpp"
#include "compliant/sim/scenario_runner.hpp"
#include "compliant/sim/scenario_targets.hpp"
#ifdef COMPLIANT_HAVE_RENDERER
#include "compliant/sim/renderer.hpp"
#endif

namespace compliant::python {

namespace {

// A Scenario with only a controller and a plant (what a scenario file's controller: and plant: say).
Scenario configScenario(const std::string& config_path, const std::string& data_root, const py::dict& plant,
                        const std::string& profile, const std::string& keyframe) {
  Scenario s;
  s.source = config_path;
  s.name = "config";
  s.duration = 0.0;  // no end: FrankSim keeps no record
  s.controller_config = config_path;
  s.profile = profile;
  s.keyframe = keyframe;
  s.plant.model_path = data_root + "/models/frank.xml";
  for (const auto& kv : plant) {
    const std::string key = py::str(kv.first);
    const py::handle v = kv.second;
    if (key == "model") {
      const std::string m = py::str(v);
      s.plant.model_path = !m.empty() && m[0] == '/' ? m : data_root + "/" + m;
    } else if (key == "control_period") {
      s.plant.control_period = v.cast<double>();
    } else if (key == "substeps") {
      s.plant.substeps = v.cast<int>();
    } else if (key == "torque_noise_std") {
      s.plant.torque_noise_std = v.cast<double>();
    } else if (key == "friction_scale") {
      s.plant.friction_scale = v.cast<double>();
    } else if (key == "seed") {
      s.plant.seed = v.cast<std::uint32_t>();
    } else if (key == "flexible_joints") {
      s.plant.flexible_joints = v.cast<bool>();
    } else {
      throw InvalidArgument("plant: unknown option '" + key +
                            "' (known: model, control_period, substeps, torque_noise_std, friction_scale, seed, "
                            "flexible_joints)");
    }
  }
  if (!(s.plant.control_period > 0.0) || s.plant.torque_noise_std < 0.0 || s.plant.friction_scale < 0.0)
    throw InvalidArgument("plant: control_period must be > 0, torque_noise_std and friction_scale >= 0");
  return s;
}

class FrankSim {
 public:
  // Non-real-time: loads the scenario (paths relative to `data_root`) and builds run `seed`; a non-empty
  // `preset` (ideal | realistic) replaces the file's plant preset, as compliant_sim's --preset does.
  FrankSim(const std::string& scenario_path, const std::string& data_root, bool targets, int seed,
           const std::string& preset)
      : scenario_(loadScenario(scenario_path, data_root)), targets_(targets) {
    if (!preset.empty()) {
      applyPlantPreset(scenario_.plant, plantPresetFromString(preset));
      scenario_.plant.preset = preset;
    }
    build(seed);
  }
  // From a controller configuration and plant options instead of a scenario file: no targets, schedule
  // or disturbances; the arms hold their start in the MJCF keyframe `keyframe`.
  FrankSim(const std::string& config_path, const std::string& data_root, const py::dict& plant,
           const std::string& profile, const std::string& keyframe, int seed)
      : scenario_(configScenario(config_path, data_root, plant, profile, keyframe)), targets_(false) {
    build(seed);
  }

  void reset(std::optional<int> seed) {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_lock<std::shared_mutex> rebuild(run_guard_);
    build(seed ? *seed : run_index_ + 1);
  }

  // Runs n control periods; returns how many ran (fewer only if the loop ended, see stop_reason).
  std::size_t step(std::size_t n) {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    return run_->advance(n);
  }

  py::dict observe() {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    const ControlLoop& loop = run_->loop();
    const MujocoPlant& plant = run_->plant();
    const bool cycled = loop.cycles() > 0;
    py::dict arms;
    for (std::size_t i = 0; i < loop.numArms(); ++i) {
      const ArmRuntime& rt = loop.arm(i);
      const ControlOutput& out = rt.controller().lastOutput();
      Arm& a = arms_[i];
      py::dict d;
      if (cycled) {
        const ArmSample& s = loop.lastSample().arms[i];
        const JointState& st = loop.measuredState(i);
        d["q"] = toNumpy(st.q);
        d["dq"] = toNumpy(st.dq);
        d["tau_J"] = toNumpy(st.tau_J);
        d["q_d"] = toNumpy(s.q_d);
        d["dq_d"] = toNumpy(s.dq_d);
        d["tau"] = toNumpy(s.tau);
        d["tau_joint"] = toNumpy(s.tau_q);
        d["tau_task"] = toNumpy(s.tau_x);
        d["tau_friction"] = toNumpy(s.tau_f);
        d["external_torque"] = toNumpy(out.external_torque);  // zeros with collision monitoring off
        d["external_wrench"] = toNumpy(Eigen::VectorXd(out.external_wrench));
        a.kin->compute(st.q, KinematicsData::kPose);
      } else {  // before the first cycle: the plant's start configuration, at rest, no command yet
        const PlantArm& pa = plant.arm(i);
        Eigen::VectorXd q(static_cast<Eigen::Index>(pa.qpos_adr.size()));
        for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = plant.data()->qpos[pa.qpos_adr[static_cast<std::size_t>(j)]];
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
        for (const char* k : {"dq", "tau_J", "dq_d", "tau", "tau_joint", "tau_task", "tau_friction", "external_torque"})
          d[k] = toNumpy(zero);
        d["external_wrench"] = toNumpy(Eigen::VectorXd::Zero(6));
        d["q"] = toNumpy(q);
        d["q_d"] = toNumpy(q);
        a.kin->compute(q, KinematicsData::kPose);
      }
      d["tool_pose"] = poseDict(a.base * a.kin->tipPose());  // world frame (the URDF's root)
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      for (int b : a.bodies) f += plant.contactForceOn(b);
      d["contact_force"] = toNumpy(Eigen::VectorXd(f));  // on the arm's bodies (gripper, pin), world [N]
      const ArmFeedback& fb = rt.status();
      py::dict status;
      status["control_status"] = cycled ? out.status : ControlStatus::kOk;
      status["mode"] = toString(fb.mode);
      status["goal"] = toString(fb.goal.state);
      status["goal_reason"] = std::string(fb.goal.reason);
      status["stream_stale"] = fb.stream_stale;
      status["last_motion_status"] = toString(fb.last_motion_status);
      status["rejection"] = std::string(rt.follower().lastRejection());
      status["commands_rejected"] = fb.commands_rejected;
      status["controller_faults"] = fb.controller_faults;
      status["reference_source_active"] = fb.reference_source_active;
      status["handing_back"] = fb.handing_back;
      status["saturated"] = cycled && out.saturated;
      status["rate_limited"] = cycled && out.rate_limited;
      status["velocity_limited"] = cycled && out.velocity_limited;
      status["collision"] = cycled && out.collision;
      status["collision_reacting"] = cycled && out.collision_reacting;
      status["collision_event"] = cycled ? out.collision_event : CollisionEvent{};
      status["trajectory_seq"] = fb.trajectory_seq;
      status["setpoint_seq"] = fb.setpoint_seq;
      status["gains_seq"] = fb.gains_seq;
      status["blend_seq"] = fb.blend_seq;
      d["status"] = status;
      arms[py::str(rt.name())] = d;
    }
    py::dict o;
    o["time"] = cycled ? loop.lastSample().t : plant.time();  // [s] of the cycle the values come from
    o["cycles"] = loop.cycles();
    o["arms"] = arms;
    return o;
  }

  // ---- Commands (ArmRuntime's channels) ----
  std::uint64_t sendSetpoint(const std::string& arm, const py::handle& q, const py::handle& dq,
                             double time_from_start) {
    const auto guard = commandLock();
    const std::size_t i = armIndex(arm);
    ArmRuntime& rt = run_->loop().arm(i);
    const auto n = static_cast<Eigen::Index>(rt.dof());
    StreamSetpoint& sp = arms_[i].setpoint;
    sp.positions = VectorArg(q, "q", n).requireFinite().map();
    sp.has_velocities = !dq.is_none();
    if (sp.has_velocities) sp.velocities = VectorArg(dq, "dq", n).requireFinite().map();
    sp.time_from_start = time_from_start;
    handBack(i);
    return rt.sendSetpoint(sp);  // limits are checked in the loop (observe()['arms'][arm]['status'])
  }

  std::uint64_t sendTrajectory(const std::string& arm, const py::handle& times, const py::handle& positions,
                               const py::handle& velocities, const py::handle& accelerations, double start_time) {
    const auto guard = commandLock();
    const std::size_t i = armIndex(arm);
    ArmRuntime& rt = run_->loop().arm(i);
    const auto n = static_cast<Eigen::Index>(rt.dof());
    const VectorArg t(times, "times", -1);
    t.requireFinite();
    const Eigen::MatrixXd p = matrixArg(positions, "positions", t.size(), n);
    Eigen::MatrixXd v, acc;
    if (!velocities.is_none()) v = matrixArg(velocities, "velocities", t.size(), n);
    if (!accelerations.is_none()) acc = matrixArg(accelerations, "accelerations", t.size(), n);
    JointTrajectory traj;
    traj.joint_names = rt.jointNames();
    traj.start_time = start_time;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      JointTrajectoryPoint pt;
      pt.time_from_start = t.map()[k];
      for (Eigen::Index j = 0; j < n; ++j) {
        pt.positions.push_back(p(k, j));
        if (v.size()) pt.velocities.push_back(v(k, j));
        if (acc.size()) pt.accelerations.push_back(acc(k, j));
      }
      traj.points.push_back(std::move(pt));
    }
    handBack(i);
    std::uint64_t seq = 0;
    const Validation val = rt.sendTrajectory(traj, &seq);
    if (!val) throw TrajectoryError("send_trajectory(" + arm + "): " + val.reason);
    return seq;
  }

  // A tool pose target in the world frame: position (3,) [m], quaternion (4,) (w, x, y, z).
  std::uint64_t sendTargetPose(const std::string& arm, const py::handle& position, const py::handle& quaternion) {
    const auto guard = commandLock();
    const std::size_t i = armIndex(arm);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = VectorArg(position, "position", 3).requireFinite().map();
    pose.linear() = quaternionArg(quaternion, "quaternion").toRotationMatrix();
    Arm& a = arms_[i];
    a.pose->setTarget(pose);
    if (!a.pose_attached) {
      a.pose_attached = true;
      a.scenario_source = false;
      return run_->loop().arm(i).setReferenceSource(a.pose.get());
    }
    return 0;
  }

  std::uint64_t setBlend(const std::string& arm, double blend, double ramp) {
    if (!std::isfinite(blend) || blend < 0.0 || blend > 1.0)
      throw py::value_error("set_blend: blend " + std::to_string(blend) + ": expected a number in [0, 1]");
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).sendBlend(blend, ramp);
  }

  std::uint64_t setGains(const std::string& arm, const GainSet& gains, double ramp) {
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).sendGains(gains, ramp);  // RuntimeError for a wrong shape
  }

  // Collision monitoring through the arm's runtime channel (applied by the loop in its next cycle): False when
  // the arm's monitoring is off, ValueError for a scale outside (0, inf] or a non-finite ramp.
  bool resetCollision(const std::string& arm, double ramp) {
    if (std::isnan(ramp) || std::isinf(ramp)) throw py::value_error("reset_collision: ramp_time must be finite");
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).sendCollisionReset(ramp).ok;
  }
  bool setContactScale(const std::string& arm, double scale) {
    if (!(scale > 0.0)) throw py::value_error("set_contact_scale: expected a value in (0, inf] (inf: detection off)");
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).sendContactScale(scale).ok;
  }

  std::uint64_t stopArm(const std::string& arm) {
    const auto guard = commandLock();
    const std::size_t i = armIndex(arm);
    arms_[i].pose_attached = arms_[i].scenario_source = false;  // a stop detaches any source
    return run_->loop().arm(i).requestStop();
  }

  // ---- The plant ----
  void applyForce(const std::string& body, const py::handle& force, const py::handle& point) {
    const Eigen::Vector3d f = VectorArg(force, "force", 3).requireFinite().map();
    const Eigen::Vector3d p =
        point.is_none() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(VectorArg(point, "point", 3).requireFinite().map());
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    run_->setExternalForce(body, f, p);
  }

  void clearForces() {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    run_->clearExternalForces();
  }

  py::array_t<double> contactForce(const std::string& body) {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    const MujocoPlant& plant = run_->plant();
    return toNumpy(Eigen::VectorXd(plant.contactForceOn(plant.bodyId(body))));
  }

  py::array_t<double> bodyPosition(const std::string& body) {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    const MujocoPlant& plant = run_->plant();
    return toNumpy(Eigen::VectorXd(plant.bodyPosition(plant.bodyId(body))));
  }

  py::array_t<double> sitePosition(const std::string& site) {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    const MujocoPlant& plant = run_->plant();
    return toNumpy(Eigen::VectorXd(plant.sitePosition(plant.siteId(site))));
  }

  void offsetBody(const std::string& body, const py::handle& offset) {
    const Eigen::Vector3d o = VectorArg(offset, "offset", 3).requireFinite().map();
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    run_->plant().offsetBody(body, o);
  }

  py::array_t<unsigned char> render(const std::string& camera, int width, int height) {
#ifdef COMPLIANT_HAVE_RENDERER
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    if (!renderer_ || render_size_[0] != width || render_size_[1] != height) {
      renderer_.reset();
      renderer_ = std::make_unique<Renderer>(run_->plant().model(), width, height);  // clamped to the MJCF's
      render_size_[0] = width;
      render_size_[1] = height;
    }
    renderer_->render(run_->plant().data(), camera);
    const auto& px = renderer_->pixels();
    py::array_t<unsigned char> img({renderer_->height(), renderer_->width(), 3});
    std::copy(px.begin(), px.end(), img.mutable_data());
    return img;
#else
    (void)camera;
    (void)width;
    (void)height;
    throw RenderError("render: this build has no renderer (EGL, OpenGL and libpng were not found)");
#endif
  }

  // ---- Inspection ----
  std::vector<std::string> armNames() {
    const auto guard = commandLock();
    return run_->loop().armNames();
  }
  std::vector<std::string> jointNames(const std::string& arm) {
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).jointNames();
  }
  RobotModel model(const std::string& arm) {  // a copy: the run's own goes with the next reset()
    const auto guard = commandLock();
    return run_->loop().arm(armIndex(arm)).controller().model();
  }
  double period() const { return scenario_.plant.control_period; }
  double duration() const { return scenario_.duration; }
  std::size_t cycles() {
    const auto guard = commandLock();
    return run_->loop().cycles();
  }
  int seed() const { return run_index_; }
  const Scenario& scenario() const { return scenario_; }
  std::string stopReason() {
    std::unique_lock<std::mutex> lock(lockWithoutGil());
    return toString(run_->loop().stats().stop_reason);
  }

 private:
  struct Arm {
    std::unique_ptr<PoseTargetSource> pose;
    std::unique_ptr<KinematicsData> kin;  // observe(): the tool pose of the measured q
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::vector<int> bodies;  // MuJoCo bodies of this arm (name starts with "<arm>_"; else the bodies its joints move)
    StreamSetpoint setpoint;
    bool pose_attached = false, scenario_source = false;
  };

  // Non-real-time; under the mutex (or in the constructor).
  void build(int seed) {
    ScenarioRunOptions options;
    options.targets = targets_;
    options.record = false;  // no end, nothing kept per cycle: memory stays flat however long it runs
    arms_.clear();           // the sources go first: nothing calls them once the old run is gone
    run_.reset();
#ifdef COMPLIANT_HAVE_RENDERER
    renderer_.reset();
#endif
    run_ = std::make_unique<ScenarioRun>(scenario_, seed, nullptr, options);
    run_index_ = seed;
    const ControlLoop& loop = run_->loop();
    const mjModel* m = run_->plant().model();
    arms_.resize(loop.numArms());
    for (std::size_t i = 0; i < loop.numArms(); ++i) {
      const RobotModel& model = loop.arm(i).controller().model();
      Arm& a = arms_[i];
      a.pose = std::make_unique<PoseTargetSource>(model, scenario_.plant.control_period);
      a.kin = std::make_unique<KinematicsData>(model);
      a.base = model.basePoseInRoot();
      const std::string prefix = loop.arm(i).name() + "_";
      for (int b = 0; b < m->nbody; ++b) {
        const char* name = mj_id2name(m, mjOBJ_BODY, b);
        if (name != nullptr && std::string(name).rfind(prefix, 0) == 0) a.bodies.push_back(b);
      }
      if (a.bodies.empty()) {  // a one-arm MJCF (models/gen3.xml): unprefixed names, the arm is the subtree
        const int first = m->jnt_bodyid[run_->plant().arm(i).joint_id.front()];  // of its first joint's body
        for (int b = 1; b < m->nbody; ++b) {
          int up = b;
          while (up > 0 && up != first) up = m->body_parentid[up];
          if (up == first) a.bodies.push_back(b);
        }
      }
      const auto it = scenario_.targets.find(loop.arm(i).name());
      a.scenario_source = targets_ && it != scenario_.targets.end() && it->second.kind != TargetKind::kHold;
    }
  }

  // A setpoint or trajectory is for the follower: detach a reference source (the runtime stops the arm
  // smoothly from the source's last output; the command applies once the follower holds again).
  void handBack(std::size_t i) {
    Arm& a = arms_[i];
    if (a.pose_attached || a.scenario_source) run_->loop().arm(i).setReferenceSource(nullptr);
    a.pose_attached = a.scenario_source = false;
  }

  std::size_t armIndex(const std::string& arm) const {
    const ControlLoop& loop = run_->loop();
    std::string known;
    for (std::size_t i = 0; i < loop.numArms(); ++i) {
      if (loop.arm(i).name() == arm) return i;
      known += (known.empty() ? "" : ", ") + loop.arm(i).name();
    }
    throw InvalidArgument("no arm '" + arm + "' (the arms are: " + known + ")");
  }

  // The mutex, waited for without the GIL (step() in another thread may hold it for a while); the work
  // under it is done with the GIL again.
  std::unique_lock<std::mutex> lockWithoutGil() {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      py::gil_scoped_release nogil;
      lock.lock();
    }
    return lock;
  }
  // Commands: the run must not be rebuilt under them (reset()), the loop may run.
  std::shared_lock<std::shared_mutex> commandLock() {
    std::shared_lock<std::shared_mutex> lock(run_guard_, std::try_to_lock);
    if (!lock.owns_lock()) {
      py::gil_scoped_release nogil;
      lock.lock();
    }
    return lock;
  }

  Scenario scenario_;
  bool targets_;
  int run_index_ = 0;
  std::mutex mutex_;             // the run between cycles: step(), observe(), reset(), the plant
  std::shared_mutex run_guard_;  // run_ itself: shared by commands, exclusive in reset()
  std::unique_ptr<ScenarioRun> run_;
  std::vector<Arm> arms_;
#ifdef COMPLIANT_HAVE_RENDERER
  std::unique_ptr<Renderer> renderer_;
  int render_size_[2] = {0, 0};  // as asked
#endif
};

py::dict runScenarioDict(const std::string& path, const std::string& data_root, const std::string& out_dir) {
  const Scenario s = loadScenario(path, data_root);
  RunnerOptions options;
  options.out_dir = out_dir;
  RunReport report;
  {
    py::gil_scoped_release nogil;
    report = runScenario(s, options);
  }
  py::dict metrics;
  for (const auto& kv : report.metrics) metrics[py::str(kv.first)] = kv.second;
  py::dict out;
  out["metrics"] = metrics;
  out["notes"] = report.notes;
  return out;
}

}  // namespace

void bindSim(py::module_& m) {
  py::class_<FrankSim>(m, "FrankSim")
      .def(py::init<const std::string&, const std::string&, bool, int, const std::string&>(), py::arg("scenario_path"),
           py::arg("data_root"), py::arg("targets") = false, py::arg("seed") = 0, py::arg("preset") = "")
      .def(py::init<const std::string&, const std::string&, const py::dict&, const std::string&, const std::string&,
                    int>(),
           py::arg("config_path"), py::arg("data_root"), py::arg("plant"), py::arg("profile") = "combined",
           py::arg("keyframe") = "home", py::arg("seed") = 0)
      .def("reset", &FrankSim::reset, py::arg("seed") = py::none(),
           "Rebuilds the run as run index `seed` (None: the next index): plant, controllers, loop.")
      .def("step", &FrankSim::step, py::arg("n") = 1,
           "Runs n control periods of the loop (GIL released); returns how many ran.")
      .def("observe", &FrankSim::observe,
           "The last cycle: {time, cycles, arms: {arm: q, dq, tau_J, q_d, dq_d, tau, tau_joint, tau_task, "
           "tau_friction, external_torque, external_wrench, tool_pose (world), contact_force, status (with collision, "
           "collision_reacting, collision_event)}}.")
      .def("send_setpoint", &FrankSim::sendSetpoint, py::arg("arm"), py::arg("q"), py::arg("dq") = py::none(),
           py::arg("time_from_start") = 0.0,
           "Streams a setpoint (7,) [rad] (and velocities) through the arm's runtime; detaches a reference source. "
           "Returns the sequence number; the loop's verdict is in observe()['arms'][arm]['status'].")
      .def("send_trajectory", &FrankSim::sendTrajectory, py::arg("arm"), py::arg("times"), py::arg("positions"),
           py::arg("velocities") = py::none(), py::arg("accelerations") = py::none(), py::arg("start_time") = 0.0,
           "Sends a trajectory: times (m,) [s from start], positions (m, 7) [, velocities, accelerations]. Raises "
           "TrajectoryError with the validation's reason.")
      .def("send_target_pose", &FrankSim::sendTargetPose, py::arg("arm"), py::arg("position"), py::arg("quaternion"),
           "Tool target, world frame: position (3,) [m], quaternion (4,) w, x, y, z; tracked in the loop by the arm's "
           "PoseTargetSource (attached on the first call, which returns its sequence number; later calls return 0).")
      .def("set_blend", &FrankSim::setBlend, py::arg("arm"), py::arg("blend"), py::arg("ramp_time") = -1.0)
      .def("set_gains", &FrankSim::setGains, py::arg("arm"), py::arg("gains"), py::arg("ramp_time") = -1.0)
      .def("stop", &FrankSim::stopArm, py::arg("arm"))
      .def("reset_collision", &FrankSim::resetCollision, py::arg("arm"), py::arg("ramp_time") = -1.0,
           "Clears the arm's collision latch from the next cycle (the reaction fades out over ramp_time, the "
           "follower holds where the arm is); False when its monitoring is off.")
      .def("set_contact_scale", &FrankSim::setContactScale, py::arg("arm"), py::arg("scale"),
           "Scales the arm's collision thresholds for intentional contact (inf: detection off); False when its "
           "monitoring is off.")
      .def("apply_force", &FrankSim::applyForce, py::arg("body"), py::arg("force"), py::arg("point") = py::none(),
           "Force (3,) [N], world frame, on MuJoCo body `body` at `point` (3,) [m] in the body's frame, every cycle "
           "until replaced or cleared.")
      .def("clear_forces", &FrankSim::clearForces)
      .def("contact_force", &FrankSim::contactForce, py::arg("body"))
      .def("body_position", &FrankSim::bodyPosition, py::arg("body"))
      .def("site_position", &FrankSim::sitePosition, py::arg("site"))
      .def("offset_body", &FrankSim::offsetBody, py::arg("body"), py::arg("offset"))
      .def("render", &FrankSim::render, py::arg("camera") = "overview", py::arg("width") = 640, py::arg("height") = 480,
           "An RGB image (height, width, 3) uint8 from an MJCF camera (EGL, headless).")
      .def_property_readonly("arm_names", &FrankSim::armNames)
      .def("joint_names", &FrankSim::jointNames, py::arg("arm"))
      .def("model", &FrankSim::model, py::arg("arm"))
      .def_property_readonly("period", &FrankSim::period)
      .def_property_readonly("duration", &FrankSim::duration)
      .def_property_readonly("cycles", &FrankSim::cycles)
      .def_property_readonly("seed", &FrankSim::seed)
      .def_property_readonly("stop_reason", &FrankSim::stopReason)
      .def_property_readonly("scenario_name", [](const FrankSim& s) { return s.scenario().name; });

  m.def("_run_scenario", &runScenarioDict, py::arg("path"), py::arg("data_root"), py::arg("out_dir") = "");
#ifdef COMPLIANT_HAVE_RENDERER
  m.attr("HAVE_RENDERER") = true;
#else
  m.attr("HAVE_RENDERER") = false;
#endif
}

}  // namespace compliant::python
