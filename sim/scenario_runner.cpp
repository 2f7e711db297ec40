#include "compliant/sim/scenario_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#include "compliant/sim/scenario_targets.hpp"

#ifndef COMPLIANT_SOURCE_DIR
#define COMPLIANT_SOURCE_DIR "."
#endif

namespace compliant {

double RunReport::value(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return m.second;
  throw ScenarioError("metric '" + name + "' was not produced");
}

bool RunReport::has(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return true;
  return false;
}

void writeMetricsJson(const std::string& path, const Metrics& metrics) {
  std::ofstream f(path);
  if (!f) throw ScenarioError("cannot write " + path);
  f << "{\n";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    f << "  \"" << metrics[i].first << "\": ";
    if (std::isfinite(metrics[i].second)) {
      f << std::setprecision(10) << metrics[i].second;
    } else {
      f << "null";
    }
    f << (i + 1 < metrics.size() ? ",\n" : "\n");
  }
  f << "}\n";
}

namespace {

constexpr int kN = 7;  // joints per Gen3 arm
using Vec7 = Eigen::Matrix<double, kN, 1>;

struct ArmRecord {
  Eigen::Vector3d p, p_des;  // tool position, measured FK(q) and commanded FK(q*), world [m]
  Vec7 q, q_des, tau, tau_J;
};

// One cycle as the recorder saw it (fixed-size members only: a preallocated vector of these never
// allocates when a sample is added).
struct Sample {
  double t = 0.0;
  int phase = -1;
  ArmRecord arm[2];
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // contact force on the pin (MuJoCo), world [N]
  double fz_est = 0.0;                                // from joint torques through Jᵀ, world z [N]
  Eigen::Vector3d dist_point = Eigen::Vector3d::Zero();  // first disturbance's application point, world
  Eigen::Vector3d applied = Eigen::Vector3d::Zero();     // force applied by the disturbances [N]
  double tip_depth = 0.0;    // pin tip below the real hole top [m]
  double torque_step = 0.0;  // max_j |τ_k − τ_{k−1}| over both arms [N·m]
};

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * v.size())) - 1);
  return v[k];
}

std::string prefixOf(const std::string& body) {
  if (body.rfind("left", 0) == 0) return "left";
  if (body.rfind("right", 0) == 0) return "right";
  return "";
}

double rmse(double sum_sq, double n) { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; }

}  // namespace

// ---- One run: plant, controllers, runtimes, sources, loop, recorder ----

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
    double t = 0.0;
    std::size_t arm = 0;
    bool gains = false;
    GainSet g;
    double blend = 0.0, ramp = -1.0;
  };

  Impl(const Scenario& scenario, int run, const VariantSpec* variant);
  int armIndex(const std::string& name) const {
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (arms[i].name == name) return static_cast<int>(i);
    return -1;
  }
  void sendDue(double t);
  void expectStatic();
  void record(const ControlLoop& l);
  static void hook(void* user, const ControlLoop& l, std::uint64_t) { static_cast<Impl*>(user)->record(l); }

  const Scenario& s;
  const VariantSpec* variant;
  ControllerSetup setup;
  ObserverMode mode = ObserverMode::kDefault;
  std::unique_ptr<MujocoPlant> plant;
  std::vector<Arm> arms;
  std::unique_ptr<ControlLoop> loop;
  std::vector<Event> events;
  std::size_t next_event = 0;
  std::vector<int> dist_body;
  // Pin insertion: the source (owned by its arm) and the plant's truth for the metrics.
  PinInsertionSource* pin = nullptr;
  int pin_arm = -1, tip_site = -1, pin_body = -1;
  double real_hole_z = 0.0, max_depth = 0.0, max_force = 0.0;
  // The first disturbance's static response predicted by the controller's linearised spring [m].
  double expected_tool = -1.0, expected_point = -1.0;
  // Record.
  std::vector<Sample> samples;
  std::vector<float> controller_us, cycle_us;
  Vec7 prev_tau[2];
  double hook_s = 0.0, wall_s = 0.0;
  std::size_t total = 0, done = 0;
  std::vector<std::string> notes;
};

ScenarioRun::Impl::Impl(const Scenario& scenario, int run, const VariantSpec* v)
    : s(scenario), variant(v), setup(loadControllerSetup(scenario.controller_config)) {
  for (const auto& a : setup.arms) {
    if (a.model.dof() != kN) throw ScenarioError("arm '" + a.name + "': the simulator expects 7 joints");
    setup.arm(a.name).profile(s.profile);  // validates the profile name
  }
  for (const auto& t : s.targets) setup.arm(t.first);
  for (const auto& e : s.schedule)
    if (!e.profile.empty()) setup.arms.front().profile(e.profile);

  // Plant.
  PlantOptions po = s.plant;
  if (variant && variant->friction_scale >= 0.0) po.friction_scale = variant->friction_scale;
  po.seed = s.plant.seed + static_cast<std::uint32_t>(run);
  std::vector<ArmDescription> descs;
  for (const auto& a : setup.arms) descs.push_back({a.name, a.model.jointNames()});
  plant = std::make_unique<MujocoPlant>(po, descs);
  std::vector<Eigen::VectorXd> q0(setup.arms.size());
  for (std::size_t i = 0; i < setup.arms.size(); ++i) {
    auto it = s.initial.find(setup.arms[i].name);
    if (it != s.initial.end()) q0[i] = it->second;
  }
  plant->reset(s.keyframe, q0);

  // One controller and one ArmRuntime per arm.
  mode = (variant && variant->observer != ObserverMode::kDefault) ? variant->observer : s.observer;
  auto adjust = [&](GainSet g) {
    if (mode == ObserverMode::kPd) g.observer_integral.setZero();
    return g;
  };
  arms.resize(setup.arms.size());
  std::vector<ArmRuntime*> runtimes;
  for (std::size_t i = 0; i < setup.arms.size(); ++i) {
    Arm& a = arms[i];
    a.setup = &setup.arms[i];
    a.name = a.setup->name;
    ControllerOptions opt = a.setup->options;
    if (mode == ObserverMode::kOff) opt.observer_enabled = false;
    if (mode == ObserverMode::kPd || mode == ObserverMode::kPid) opt.observer_enabled = true;
    if (s.torque_rate_limit > 0.0) opt.torque_rate_limit = s.torque_rate_limit;
    if (s.null_space_set) opt.null_space_projection = s.null_space_projection;
    GainSet g = adjust(a.setup->profile(s.profile));
    for (const auto& kv : s.gains.values) {
      const Eigen::Map<const Eigen::VectorXd> val(kv.second.data(), static_cast<Eigen::Index>(kv.second.size()));
      if (kv.first == "joint_stiffness") g.joint_stiffness = val;
      if (kv.first == "joint_damping") g.joint_damping = val;
      if (kv.first == "task_stiffness") g.task_stiffness = val.asDiagonal();
      if (kv.first == "task_damping") g.task_damping = val.asDiagonal();
    }
    a.controller = std::make_unique<CompliantController>(a.setup->model, opt, g);
    a.controller->setBlendProfiles(adjust(a.setup->profile(a.setup->blend_joint_profile)),
                                   adjust(a.setup->profile(a.setup->blend_task_profile)));
    a.runtime = std::make_unique<ArmRuntime>(a.name, *a.controller, followerConfigFor(a.setup->model));
    runtimes.push_back(a.runtime.get());
    a.kin_meas = std::make_unique<KinematicsData>(a.setup->model);
    a.kin_des = std::make_unique<KinematicsData>(a.setup->model);
    a.base = a.setup->model.basePoseInRoot();
    auto it = s.targets.find(a.name);
    if (it != s.targets.end()) a.spec = it->second;
  }

  // The loop, on the plant's simulated clock. No telemetry ring (the hook records every cycle).
  LoopOptions lo;
  lo.period = s.plant.control_period;
  lo.telemetry_decimation = 0;
  lo.telemetry_capacity = 1;
  lo.print_realtime_notice = false;
  loop = std::make_unique<ControlLoop>(*plant, runtimes, lo);
  loop->setCycleHook(&Impl::hook, this);

  // The scenario's targets as reference sources.
  const double period = s.plant.control_period;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    Arm& a = arms[i];
    const RobotModel& model = a.setup->model;
    switch (a.spec.kind) {
      case TargetKind::kHold:
        break;  // the follower holds the measured start position
      case TargetKind::kJointWaypoints:
        a.source = std::make_unique<JointWaypointSource>(a.spec.joint_waypoints, kN);
        break;
      case TargetKind::kSine:
        a.source = std::make_unique<SineSource>(a.spec.sine_amplitude, a.spec.sine_frequency, a.spec.sine_fade_in,
                                                a.spec.sine_start);
        break;
      case TargetKind::kCartesianWaypoints:
        a.source = std::make_unique<CartesianWaypointSource>(model, period, a.spec.cartesian_waypoints);
        break;
      case TargetKind::kMirror: {
        const int leader = armIndex(a.spec.mirror_of);
        if (leader < 0) throw ScenarioError(s.source + ": arms." + a.name + ".of: no arm '" + a.spec.mirror_of + "'");
        a.source = std::make_unique<MirrorSource>(model, period, arms[leader].setup->model,
                                                  &loop->measuredState(static_cast<std::size_t>(leader)));
        break;
      }
      case TargetKind::kPinInsertion: {
        const PinInsertionSpec& p = s.pin;
        tip_site = plant->siteId(p.tip_site);
        const int hole_site = plant->siteId(p.hole_site);
        pin_body = plant->bodyId(p.pin_body);
        const int tool_site = plant->siteId(p.tool_site);
        // The robot knows its pin (tip in the tool frame) and believes the hole is where the MJCF puts it;
        // the real hole is moved by the estimation error.
        const Eigen::Vector3d est_hole = plant->sitePosition(hole_site);
        const Eigen::Vector3d tip_in_tool = plant->siteRotation(tool_site).transpose() *
                                            (plant->sitePosition(tip_site) - plant->sitePosition(tool_site));
        std::mt19937 rng(p.hole_seed + 1000u * static_cast<unsigned>(run));
        std::uniform_real_distribution<double> u(-p.hole_error_mm * 1e-3, p.hole_error_mm * 1e-3);
        const Eigen::Vector3d err(u(rng), u(rng), 0.0);
        plant->offsetBody(p.hole_body, err);
        real_hole_z = plant->sitePosition(hole_site).z();
        std::ostringstream note;
        note << "run " << run << ": hole moved by (" << err.x() * 1e3 << ", " << err.y() * 1e3 << ") mm";
        notes.push_back(note.str());
        auto src = std::make_unique<PinInsertionSource>(model, period, p, a.setup->options.torque_sensor_sign,
                                                        est_hole, tip_in_tool);
        pin = src.get();
        pin_arm = static_cast<int>(i);
        a.source = std::move(src);
        break;
      }
    }
    if (a.source) a.runtime->setReferenceSource(a.source.get());
  }

  // Schedule: every event's gain set built now; the ones due at the start go out before the first cycle.
  for (const ScheduleEvent& e : s.schedule) {
    for (std::size_t i = 0; i < arms.size(); ++i) {
      if (e.arm != "both" && e.arm != arms[i].name) continue;
      Event ev;
      ev.t = e.t;
      ev.arm = i;
      ev.gains = !e.profile.empty();
      ev.g = ev.gains ? adjust(arms[i].setup->profile(e.profile)) : arms[i].controller->activeGains();
      ev.blend = e.blend;
      ev.ramp = e.ramp;
      events.push_back(std::move(ev));
    }
  }
  sendDue(plant->time() + 1e-9);

  for (const auto& d : s.disturbances) dist_body.push_back(plant->bodyId(d.body));
  if (!s.disturbances.empty()) expectStatic();

  total = static_cast<std::size_t>(std::llround(s.duration / period));
  samples.reserve(total + 2);
  controller_us.reserve(total + 2);
  cycle_us.reserve(total + 2);
  for (auto& p : prev_tau) p.setZero();
}

// The static response to the first disturbance that the controller's gains predict at the initial
// configuration (the arm's linearised spring; gravity is compensated and friction observed, so neither
// enters):  (K_q' + J_tᵀ K_x J_t) δq = J_pᵀ F,  δx_tool = J_t,pos δq,  δp = J_p δq,
// with J_t the tool Jacobian (controller model, base-aligned), J_p the point Jacobian of the push point
// (MuJoCo, rotated into the base frame), K_q' = (I − J_t⁺J_t) K_q with null-space projection, else K_q.
void ScenarioRun::Impl::expectStatic() {
  const DisturbanceSpec& ds = s.disturbances.front();
  const int ai = armIndex(prefixOf(ds.body));
  if (ai < 0) return;
  const Arm& a = arms[static_cast<std::size_t>(ai)];
  const PlantArm& pa = plant->arm(static_cast<std::size_t>(ai));
  const mjModel* m = plant->model();
  const mjData* d = plant->data();
  Eigen::VectorXd q(kN);
  for (int j = 0; j < kN; ++j) q[j] = d->qpos[pa.qpos_adr[static_cast<std::size_t>(j)]];
  KinematicsData kin(a.setup->model);
  kin.compute(q, KinematicsData::kJacobian);
  const Jacobian& Jt = kin.jacobian();
  const int b = dist_body.front();
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * b + 3 * r + c];
  const Eigen::Vector3d point = Eigen::Vector3d(d->xpos + 3 * b) + R * ds.offset;
  std::vector<mjtNum> jp(3 * static_cast<std::size_t>(m->nv)), jr(jp.size());
  mj_jac(m, d, jp.data(), jr.data(), point.data(), b);
  const Eigen::Matrix3d Rb = a.base.linear();  // world → base: Rbᵀ
  Eigen::Matrix<double, 3, kN> Jp_world;
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < kN; ++j) Jp_world(r, j) = jp[static_cast<std::size_t>(r * m->nv + pa.dof_adr[static_cast<std::size_t>(j)])];
  const Eigen::Matrix<double, 3, kN> Jp = Rb.transpose() * Jp_world;
  const GainSet& g = a.controller->activeGains();
  Eigen::MatrixXd Kq = g.joint_stiffness.asDiagonal();
  if (a.controller->options().null_space_projection) {
    const Eigen::Matrix<double, 6, 6> JJt = Jt * Jt.transpose();
    Kq = (Eigen::MatrixXd::Identity(kN, kN) - Jt.transpose() * JJt.inverse() * Jt) * Kq;
  }
  const Eigen::MatrixXd K = Kq + Jt.transpose() * g.task_stiffness * Jt;
  const Eigen::VectorXd dq = K.fullPivLu().solve(Jp.transpose() * (Rb.transpose() * ds.force));
  expected_tool = (Jt.topRows<3>() * dq).norm();
  expected_point = (Jp * dq).norm();
}

// Sends every schedule event due at or before t (the hook sends those of the next cycle).
void ScenarioRun::Impl::sendDue(double t) {
  while (next_event < events.size() && events[next_event].t <= t) {
    const Event& e = events[next_event++];
    ArmRuntime& rt = *arms[e.arm].runtime;
    if (e.gains) {
      rt.sendGains(e.g, e.ramp);  // same shape as the controller's: copied, no allocation
    } else {
      rt.sendBlend(e.blend, e.ramp);
    }
  }
}

// The cycle hook: after the torques are written, before the physics advances. Real-time safe.
void ScenarioRun::Impl::record(const ControlLoop& l) {
  const auto h0 = std::chrono::steady_clock::now();
  const CycleSample& cs = l.lastSample();
  const double t = cs.t;
  sendDue(t + s.plant.control_period + 1e-9);  // applied in the next cycle's step, at its time

  Sample& rec = samples.emplace_back();  // reserved: no allocation
  rec.t = t;
  // Disturbances over the coming physics step.
  plant->clearForces();
  const mjData* d = plant->data();
  for (std::size_t k = 0; k < s.disturbances.size(); ++k) {
    const DisturbanceSpec& ds = s.disturbances[k];
    const int b = dist_body[k];
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * b + 3 * r + c];
    const Eigen::Vector3d point = Eigen::Vector3d(d->xpos + 3 * b) + R * ds.offset;
    if (k == 0) rec.dist_point = point;
    if (t + 1e-9 >= ds.start && t < ds.end) {
      plant->applyForce(b, ds.force, point);
      rec.applied += ds.force;
    }
  }
  // Both arms: measured and commanded tool positions, joints, torques.
  double us = 0.0;
  for (std::size_t i = 0; i < arms.size() && i < 2; ++i) {
    Arm& a = arms[i];
    ArmRecord& r = rec.arm[i];
    const JointState& st = l.measuredState(i);
    const DesiredJointState& des = a.runtime->desired();
    a.kin_meas->compute(st.q, KinematicsData::kPose);
    a.kin_des->compute(des.q, KinematicsData::kPose);
    r.p = (a.base * a.kin_meas->tipPose()).translation();
    r.p_des = (a.base * a.kin_des->tipPose()).translation();
    r.q = st.q;
    r.q_des = des.q;
    r.tau = cs.arms[i].tau;
    r.tau_J = st.tau_J;
    if (samples.size() > 1) rec.torque_step = std::max(rec.torque_step, (r.tau - prev_tau[i]).cwiseAbs().maxCoeff());
    prev_tau[i] = r.tau;
    us += a.runtime->lastControllerSeconds() * 1e6;
  }
  controller_us.push_back(static_cast<float>(us));
  cycle_us.push_back(static_cast<float>(cs.compute_time * 1e6));
  if (pin != nullptr) {
    rec.phase = pin->phase();
    rec.fz_est = pin->forceEstimateZ();
    rec.contact = plant->contactForceOn(pin_body);
    rec.tip_depth = real_hole_z - plant->sitePosition(tip_site).z();
    max_depth = std::max(max_depth, rec.tip_depth);
    max_force = std::max(max_force, rec.contact.norm());
  }
  hook_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - h0).count();
}

ScenarioRun::ScenarioRun(const Scenario& scenario, int run, const VariantSpec* variant)
    : impl_(std::make_unique<Impl>(scenario, run, variant)) {}
ScenarioRun::~ScenarioRun() = default;
std::size_t ScenarioRun::totalCycles() const { return impl_->total; }
std::size_t ScenarioRun::cyclesDone() const { return impl_->done; }
const ControlLoop& ScenarioRun::loop() const { return *impl_->loop; }
int ScenarioRun::pinPhase() const { return impl_->pin != nullptr ? impl_->pin->phase() : -1; }

std::size_t ScenarioRun::advance(std::size_t n) {
  Impl& r = *impl_;
  n = std::min(n, r.total - r.done);
  if (n == 0) return 0;
  const std::uint64_t before = r.loop->cycles();
  const auto w0 = std::chrono::steady_clock::now();
  r.loop->run(n);
  r.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const std::size_t ran = static_cast<std::size_t>(r.loop->cycles() - before);
  r.done += ran;
  return ran;
}

// ---- Metrics over runs ----

namespace {

class Runner {
 public:
  Runner(const Scenario& s, const RunnerOptions& o) : s_(s), o_(o) {}
  RunReport run();

 private:
  void evaluateRun(ScenarioRun::Impl& r, int run, const VariantSpec* variant);
  void writeRun(const ScenarioRun::Impl& r, int run, std::ofstream& csv, bool header);

  const Scenario& s_;
  const RunnerOptions& o_;
  std::vector<float> controller_us_, cycle_us_;
  double sim_time_total_ = 0.0, wall_total_ = 0.0, physics_s_ = 0.0;
  std::uint64_t faults_ = 0, plant_warnings_ = 0;
  std::map<std::string, std::vector<double>> per_run_;       // metric → one value per run
  std::map<std::string, std::pair<double, double>> pooled_;  // metric → (Σ e², count)
  std::vector<std::string> notes_;
  double default_ramp_ = 0.5;
};

void Runner::evaluateRun(ScenarioRun::Impl& sim, int run, const VariantSpec* variant) {
  auto pool = [&](const std::string& k, double e2) {
    auto& p = pooled_[k];
    p.first += e2;
    p.second += 1.0;
  };
  const double settle = s_.settle_time;
  // Generic tracking metrics, both arms, after settle_time.
  double sum_tool = 0, n_tool = 0, sum_joint = 0, n_joint = 0;
  for (const Sample& r : sim.samples) {
    if (r.t < settle) continue;
    for (std::size_t i = 0; i < sim.arms.size() && i < 2; ++i) {
      sum_tool += (r.arm[i].p - r.arm[i].p_des).squaredNorm();
      n_tool += 1;
      sum_joint += (r.arm[i].q - r.arm[i].q_des).squaredNorm();
      n_joint += kN;
    }
  }
  pooled_["tool_rmse_mm"].first += sum_tool * 1e6;
  pooled_["tool_rmse_mm"].second += n_tool;
  pooled_["joint_rmse_rad"].first += sum_joint;
  pooled_["joint_rmse_rad"].second += n_joint;
  if (variant) per_run_["rmse_mm_" + variant->name].push_back(rmse(sum_tool, n_tool) * 1e3);

  if (s_.has_pin_insertion) {
    const int ai = sim.armIndex(s_.pin.arm);
    const double w0 = s_.rmse_window_start, w1 = w0 + s_.rmse_window_length;
    for (const Sample& r : sim.samples) {
      if (r.t < w0 || r.t > w1) continue;
      const Eigen::Vector3d e = (r.arm[ai].p - r.arm[ai].p_des) * 100.0;  // cm
      pool("rmse_cm_x", e.x() * e.x());
      pool("rmse_cm_y", e.y() * e.y());
      pool("rmse_cm_z", e.z() * e.z());
    }
    const double depth = sim.samples.empty() ? 0.0 : sim.samples.back().tip_depth;
    const bool success = depth > s_.pin.success_depth_mm * 1e-3;
    per_run_["success_rate"].push_back(success ? 1.0 : 0.0);
    per_run_["insertion_depth_mm"].push_back(std::max(0.0, depth) * 1e3);
    per_run_["max_contact_force_n"].push_back(sim.max_force);
    per_run_["searches"].push_back(sim.pin->searched() ? 1.0 : 0.0);
    std::ostringstream note;
    note << "run " << run << ": " << (success ? "inserted" : "NOT inserted") << ", depth "
         << std::setprecision(3) << depth * 1e3 << " mm, phase " << sim.pin->phase()
         << (sim.pin->searched() ? ", spiral search used" : ", no search needed") << ", contact at "
         << (sim.real_hole_z - sim.pin->contactHeight()) * 1e3 << " mm below the hole top";
    notes_.push_back(note.str());
  }

  if (!s_.disturbances.empty()) {
    const DisturbanceSpec& ds = s_.disturbances.front();
    const int ai = sim.armIndex(prefixOf(ds.body));
    if (ai >= 0) {
      const double t_ret = ds.end + s_.return_delay;
      double peak = 0, dev_peak = 0, body_peak = 0, ret_err = 0, joint_ret = 0;
      bool have_start = false;
      Eigen::Vector3d body0 = Eigen::Vector3d::Zero();
      Vec7 q_start = Vec7::Zero();
      const Sample* ret = nullptr;
      for (const Sample& r : sim.samples) {
        if (!have_start && r.t >= ds.start) {
          body0 = r.dist_point;
          q_start = r.arm[ai].q;
          have_start = true;
        }
        const double e = (r.arm[ai].p - r.arm[ai].p_des).norm();
        if (r.t >= ds.start && r.t <= ds.end) peak = std::max(peak, e);
        if (r.t >= ds.start && r.t <= t_ret) {
          dev_peak = std::max(dev_peak, e);
          body_peak = std::max(body_peak, (r.dist_point - body0).norm());
        }
        if (r.t <= t_ret) ret = &r;
      }
      if (ret) {
        ret_err = (ret->arm[ai].p - ret->arm[ai].p_des).norm();
        joint_ret = (ret->arm[ai].q - q_start).cwiseAbs().maxCoeff();
      }
      const std::string arm = sim.arms[ai].name;
      per_run_[arm + "_peak_deflection_mm"].push_back(peak * 1e3);
      per_run_[arm + "_return_error_mm"].push_back(ret_err * 1e3);
      per_run_["tool_peak_deviation_mm"].push_back(dev_peak * 1e3);
      per_run_["elbow_peak_displacement_mm"].push_back(body_peak * 1e3);
      per_run_["joint_return_error_rad"].push_back(joint_ret);
      if (sim.expected_tool >= 0.0) {
        per_run_["expected_tool_deviation_mm"].push_back(sim.expected_tool * 1e3);
        per_run_["expected_elbow_displacement_mm"].push_back(sim.expected_point * 1e3);
      }
      // Expected spring deflection |F| / (dᵀ K_x d), with the arm's task stiffness (position block).
      const Eigen::Matrix3d K = sim.arms[ai].controller->activeGains().task_stiffness.topLeftCorner<3, 3>();
      const double f = ds.force.norm();
      if (f > 0) {
        const Eigen::Vector3d dir = sim.arms[ai].base.linear().transpose() * (ds.force / f);
        const double k = dir.dot(K * dir);
        per_run_["expected_deflection_mm"].push_back(k > 0 ? f / k * 1e3 : std::numeric_limits<double>::infinity());
      }
      // Follow error of a mirroring arm: its tool vs its own commanded (mirrored) tool.
      for (std::size_t j = 0; j < sim.arms.size(); ++j) {
        if (sim.arms[j].spec.kind != TargetKind::kMirror) continue;
        double s2 = 0, n = 0;
        for (const Sample& r : sim.samples) {
          if (r.t < settle) continue;
          s2 += (r.arm[j].p - r.arm[j].p_des).squaredNorm();
          n += 1;
        }
        per_run_[sim.arms[j].name + "_follow_rmse_mm"].push_back(rmse(s2, n) * 1e3);
      }
    }
  }

  if (!s_.schedule.empty()) {
    double max_step = 0.0, max_jump = 0.0, max_drift = 0.0, max_step_all = 0.0;
    for (std::size_t k = 0; k < s_.schedule.size(); ++k) {
      const ScheduleEvent& e = s_.schedule[k];
      const double ramp = e.ramp >= 0 ? e.ramp : sim.setup.arms.front().options.ramp_time;
      const double w_end = e.t + ramp + 0.2;
      const double seg_end = (k + 1 < s_.schedule.size()) ? s_.schedule[k + 1].t : s_.duration;
      Eigen::Vector3d e0[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      Eigen::Vector3d prev_err[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      bool have0 = false, have_prev = false;
      double s2 = 0, n = 0;
      for (const Sample& r : sim.samples) {
        if (r.t >= e.t && r.t <= w_end) {
          if (!have0) {
            for (int i = 0; i < 2; ++i) e0[i] = r.arm[i].p - r.arm[i].p_des;
            have0 = true;
          }
          max_step = std::max(max_step, r.torque_step);
          for (int i = 0; i < 2; ++i) {
            const Eigen::Vector3d err = r.arm[i].p - r.arm[i].p_des;
            max_drift = std::max(max_drift, (err - e0[i]).norm());
            if (have_prev) max_jump = std::max(max_jump, (err - prev_err[i]).norm());
            prev_err[i] = err;
          }
          have_prev = true;
        }
        if (!e.label.empty() && r.t >= e.t + ramp && r.t < seg_end) {
          for (int i = 0; i < 2; ++i) s2 += (r.arm[i].p - r.arm[i].p_des).squaredNorm();
          n += 2;
        }
      }
      if (!e.label.empty()) {
        auto& p = pooled_["rmse_mm_" + e.label];
        p.first += s2 * 1e6;
        p.second += n;
      }
    }
    for (const Sample& r : sim.samples) max_step_all = std::max(max_step_all, r.torque_step);
    per_run_["max_torque_step_nm"].push_back(max_step);
    per_run_["max_torque_step_nm_whole_run"].push_back(max_step_all);
    // A jump is a change of the tool's tracking error from one cycle to the next; the drift is how far
    // that error moves over a whole switch (the new profile's own tracking error).
    per_run_["max_tool_jump_mm"].push_back(max_jump * 1e3);
    per_run_["max_tool_error_change_mm"].push_back(max_drift * 1e3);
  }
}

void Runner::writeRun(const ScenarioRun::Impl& sim, int run, std::ofstream& csv, bool header) {
  const std::size_t na = std::min<std::size_t>(sim.arms.size(), 2);
  if (header) {
    csv << "run,t,phase";
    for (std::size_t i = 0; i < na; ++i) {
      const std::string& a = sim.arms[i].name;
      for (const char* f : {"q_d", "q", "tau", "tau_J"})
        for (int j = 0; j < kN; ++j) csv << "," << a << "." << f << "." << j;
      for (const char* f : {"tool_x", "tool_y", "tool_z", "tool_d_x", "tool_d_y", "tool_d_z"}) csv << "," << a << "." << f;
    }
    csv << ",contact_fx,contact_fy,contact_fz,f_est_z,applied_fx,applied_fy,applied_fz,dist_x,dist_y,dist_z,tip_depth\n";
  }
  csv << std::setprecision(7);
  for (std::size_t k = 0; k < sim.samples.size(); k += static_cast<std::size_t>(s_.log_decimation)) {
    const Sample& r = sim.samples[k];
    csv << run << "," << r.t << "," << r.phase;
    for (std::size_t i = 0; i < na; ++i) {
      const ArmRecord& a = r.arm[i];
      for (const Vec7* v : {&a.q_des, &a.q, &a.tau, &a.tau_J})
        for (int j = 0; j < kN; ++j) csv << "," << (*v)[j];
      for (int j = 0; j < 3; ++j) csv << "," << a.p[j];
      for (int j = 0; j < 3; ++j) csv << "," << a.p_des[j];
    }
    for (int j = 0; j < 3; ++j) csv << "," << r.contact[j];
    csv << "," << r.fz_est;
    for (int j = 0; j < 3; ++j) csv << "," << r.applied[j];
    for (int j = 0; j < 3; ++j) csv << "," << r.dist_point[j];
    csv << "," << r.tip_depth << "\n";
  }
}

RunReport Runner::run() {
  std::vector<const VariantSpec*> runs;
  if (!s_.variants.empty()) {
    for (const auto& v : s_.variants)
      for (int r = 0; r < s_.repetitions; ++r) runs.push_back(&v);
  } else {
    runs.assign(static_cast<std::size_t>(s_.repetitions), nullptr);
  }
  std::ofstream csv;
  if (!o_.out_dir.empty()) {
    csv.open(o_.out_dir + "/log.csv");
    if (!csv) throw ScenarioError("cannot write " + o_.out_dir + "/log.csv");
  }
  const bool tty = o_.progress && isatty(STDERR_FILENO);
  const double total_sim = s_.duration * static_cast<double>(runs.size());
  for (std::size_t run = 0; run < runs.size(); ++run) {
    ScenarioRun sim_run(s_, static_cast<int>(run), runs[run]);
    ScenarioRun::Impl& sim = sim_run.impl();
    auto last_print = std::chrono::steady_clock::now();
    while (sim_run.cyclesDone() < sim_run.totalCycles()) {
      if (sim_run.advance(200) == 0) break;  // the loop ended early (never on the simulated plant)
      if (tty) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_print).count() > 0.1) {
          last_print = now;
          const double done =
              (run * s_.duration + sim_run.cyclesDone() * s_.plant.control_period) / total_sim;
          const int width = 40, fill = static_cast<int>(done * width);
          std::fprintf(stderr, "\r%s [%s%s] %3d%%  run %zu/%zu", s_.name.c_str(), std::string(fill, '#').c_str(),
                       std::string(width - fill, '.').c_str(), static_cast<int>(done * 100), run + 1, runs.size());
          std::fflush(stderr);
        }
      }
    }
    const double cycles = static_cast<double>(sim_run.cyclesDone());
    wall_total_ += sim.wall_s;
    sim_time_total_ += cycles * s_.plant.control_period;
    double compute_s = 0.0;
    for (float us : sim.cycle_us) compute_s += us * 1e-6;
    physics_s_ += sim.wall_s - sim.hook_s - compute_s;
    controller_us_.insert(controller_us_.end(), sim.controller_us.begin(), sim.controller_us.end());
    cycle_us_.insert(cycle_us_.end(), sim.cycle_us.begin(), sim.cycle_us.end());
    plant_warnings_ += sim.plant->warnings();
    faults_ += sim.loop->stats().controller_faults;
    notes_.insert(notes_.end(), sim.notes.begin(), sim.notes.end());
    evaluateRun(sim, static_cast<int>(run), runs[run]);
    if (csv.is_open()) writeRun(sim, static_cast<int>(run), csv, run == 0);
  }
  if (tty) std::fprintf(stderr, "\r%-80s\r", "");

  RunReport rep;
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  auto maxOf = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  Metrics all;
  for (const auto& kv : per_run_) {
    const std::string& k = kv.first;
    if (k == "success_rate" || k == "insertion_depth_mm" || k.rfind("rmse_mm_", 0) == 0 ||
        k.rfind("expected_", 0) == 0 || k.find("follow_rmse") != std::string::npos) {
      all.emplace_back(k, mean(kv.second));
    } else if (k == "searches") {
      double s = 0;
      for (double x : kv.second) s += x;
      all.emplace_back(k, s);
    } else {
      all.emplace_back(k, maxOf(kv.second));  // worst case over runs
    }
    if (k == "insertion_depth_mm") all.emplace_back("min_insertion_depth_mm", *std::min_element(kv.second.begin(), kv.second.end()));
  }
  for (const auto& kv : pooled_) {
    if (per_run_.count(kv.first)) continue;
    all.emplace_back(kv.first, rmse(kv.second.first, kv.second.second));
  }
  auto find = [&](const std::string& k) -> const double* {
    for (const auto& m : all)
      if (m.first == k) return &m.second;
    return nullptr;
  };
  if (const double* off = find("rmse_mm_observer_off")) {
    if (const double* pd = find("rmse_mm_observer_pd")) all.emplace_back("observer_rmse_ratio_pd", *off / *pd);
    if (const double* pid = find("rmse_mm_observer_pid")) all.emplace_back("observer_rmse_ratio_pid", *off / *pid);
  }
  // Requested metrics first (in the file's order), then the ones every run reports.
  if (s_.metrics.empty()) {
    rep.metrics = all;
  } else {
    for (const auto& name : s_.metrics) {
      const double* v = find(name);
      if (!v) {
        std::string have;
        for (const auto& m : all) have += (have.empty() ? "" : ", ") + m.first;
        throw ScenarioError(s_.source + ": metrics: '" + name + "' is not produced by this scenario (it produces: " + have + ")");
      }
      rep.metrics.emplace_back(name, *v);
    }
  }
  rep.metrics.emplace_back("realtime_factor", wall_total_ > 0 ? sim_time_total_ / wall_total_ : 0.0);
  rep.metrics.emplace_back("controller_us_p50", percentile(controller_us_, 50.0));
  rep.metrics.emplace_back("controller_us_p99", percentile(controller_us_, 99.0));
  rep.metrics.emplace_back("cycle_us_p50", percentile(cycle_us_, 50.0));
  rep.metrics.emplace_back("cycle_us_p99", percentile(cycle_us_, 99.0));
  rep.metrics.emplace_back("physics_us_per_cycle", sim_time_total_ > 0 ? physics_s_ / (sim_time_total_ / s_.plant.control_period) * 1e6 : 0.0);
  rep.metrics.emplace_back("loop_us_per_cycle", sim_time_total_ > 0 ? wall_total_ / (sim_time_total_ / s_.plant.control_period) * 1e6 : 0.0);
  rep.metrics.emplace_back("simulated_s", sim_time_total_);
  rep.metrics.emplace_back("runs", static_cast<double>(runs.size()));
  rep.metrics.emplace_back("controller_faults", static_cast<double>(faults_));
  rep.metrics.emplace_back("plant_warnings", static_cast<double>(plant_warnings_));
  rep.notes = notes_;
  return rep;
}

}  // namespace

RunReport runScenario(const Scenario& scenario, const RunnerOptions& options) {
  if (!options.out_dir.empty()) {
    std::string cmd = "mkdir -p '" + options.out_dir + "'";
    if (std::system(cmd.c_str()) != 0) throw ScenarioError("cannot create " + options.out_dir);
  }
  Runner runner(scenario, options);
  RunReport rep = runner.run();
  if (!options.out_dir.empty()) {
    writeMetricsJson(options.out_dir + "/metrics.json", rep.metrics);
    std::ofstream notes(options.out_dir + "/notes.txt");
    for (const auto& n : rep.notes) notes << n << "\n";
    if (options.render) rep.notes.push_back("--render: snapshots are not implemented yet; skipped");
    if (options.plots) {
      const std::string root = options.root.empty() ? std::string(COMPLIANT_SOURCE_DIR) : options.root;
      const std::string cmd = options.python + " '" + root + "/tools/plot_run.py' '" + options.out_dir + "' --title '" +
                              scenario.name + "'";
      if (std::system(cmd.c_str()) != 0) rep.notes.push_back("plots: tools/plot_run.py failed (see above)");
    }
  }
  return rep;
}

}  // namespace compliant
