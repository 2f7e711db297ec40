#include "sim/scenario_runner.hpp"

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
#include <sys/stat.h>

#include "control/compliant_controller.hpp"
#include "control/config_loader.hpp"
#include "sim/dls_ik.hpp"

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
const Eigen::Matrix3d kMirror = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();  // reflection y → −y

// Minimum-jerk blend s(τ), τ ∈ [0, 1], and its first two derivatives with respect to τ.
void minJerk(double tau, double& s, double& ds, double& dds) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2);
  dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2);
}

enum Phase : int { kApproach = 0, kSettle, kDescend, kSearch, kInsert, kHoldIn, kFailed };

struct ArmRecord {
  Eigen::Vector3d p, p_des;  // tool position, measured FK(q) and commanded FK(q*), world [m]
  Vec7 q, q_des, tau, tau_J;
};

struct Sample {
  double t = 0.0;
  int phase = -1;
  ArmRecord arm[2];
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  // contact force on the pin (MuJoCo), world [N]
  double fz_est = 0.0;                                // from joint torques through Jᵀ, world z [N]
  Eigen::Vector3d dist_point = Eigen::Vector3d::Zero();  // first disturbance's application point, world
  Eigen::Vector3d applied = Eigen::Vector3d::Zero();     // force applied by the disturbances [N]
  double tip_depth = 0.0;  // pin tip below the real hole top [m]
  double torque_step = 0.0;  // max_j |τ_k − τ_{k−1}| over both arms [N·m]
};

struct Arm {
  std::string name;
  const ArmSetup* setup = nullptr;
  std::unique_ptr<CompliantController> controller;
  std::unique_ptr<DlsIk> ik;
  std::unique_ptr<KinematicsData> kin_meas, kin_des;
  ArmTargetSpec spec;
  JointTarget target;
  Eigen::VectorXd q0, q_prev_des, scratch;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // base link in the world
  Eigen::Isometry3d tool0 = Eigen::Isometry3d::Identity();  // initial tool pose, world
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();   // measured tool pose this cycle, world
  bool ik_target = false;
  bool first = true;
};

struct PinState {
  Phase phase = kApproach;
  Eigen::Vector3d est_hole = Eigen::Vector3d::Zero();  // where the robot believes the hole top is, world
  Eigen::Vector3d tip_in_tool = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_tip = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_des = Eigen::Vector3d::Zero();
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  // start of the current linear move
  double phase_t0 = 0.0;
  double z_contact = 0.0;
  double f_filt = 0.0;
  int spiral_k = 0;
  bool searched = false;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> w6 = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::VectorXd w;
  int tip_site = -1, hole_site = -1, pin_body = -1;
  double real_hole_z = 0.0;
  double max_depth = 0.0, max_force = 0.0;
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

class Runner {
 public:
  Runner(const Scenario& s, const RunnerOptions& o) : s_(s), o_(o) {
    setup_ = loadControllerSetup(s_.controller_config);
    for (const auto& a : setup_.arms) {
      if (a.model.dof() != kN) throw ScenarioError("arm '" + a.name + "': the simulator expects 7 joints");
      setup_.arm(a.name).profile(s_.profile);  // validates the profile name
    }
    for (const auto& t : s_.targets) setup_.arm(t.first);
    for (const auto& e : s_.schedule)
      if (!e.profile.empty()) setup_.arms.front().profile(e.profile);
  }

  RunReport run();

 private:
  void setupRun(int run, const VariantSpec* variant);
  void cycle(Sample& rec);
  void target(Arm& a, double t, double dt);
  void pinTarget(Arm& a, double t, double dt, Eigen::Isometry3d& goal);
  void solveIk(Arm& a, const Eigen::Isometry3d& goal_world, double dt);
  void evaluateRun(int run, const VariantSpec* variant);
  void writeRun(int run, std::ofstream& csv, bool header);
  int armIndex(const std::string& name) const {
    for (std::size_t i = 0; i < arms_.size(); ++i)
      if (arms_[i].name == name) return static_cast<int>(i);
    return -1;
  }

  const Scenario& s_;
  const RunnerOptions& o_;
  ControllerSetup setup_;
  std::unique_ptr<MujocoPlant> plant_;
  std::vector<Arm> arms_;
  std::vector<JointState> states_;
  std::vector<Eigen::VectorXd> torques_, prev_torques_;
  std::vector<int> dist_body_;
  std::size_t next_event_ = 0;
  PinState pin_;
  std::vector<Sample> samples_;
  std::vector<float> controller_us_;
  double sim_time_total_ = 0.0, wall_total_ = 0.0, physics_s_ = 0.0;
  std::uint64_t faults_ = 0, plant_warnings_ = 0;

  // Accumulators across runs.
  std::map<std::string, std::vector<double>> per_run_;  // metric → one value per run
  std::map<std::string, std::pair<double, double>> pooled_;  // metric → (Σ e², count)
  Metrics direct_;
  std::vector<std::string> notes_;
};

void Runner::setupRun(int run, const VariantSpec* variant) {
  PlantOptions po = s_.plant;
  if (variant && variant->friction_scale >= 0.0) po.friction_scale = variant->friction_scale;
  po.seed = s_.plant.seed + static_cast<std::uint32_t>(run);
  std::vector<ArmDescription> descs;
  for (const auto& a : setup_.arms) descs.push_back({a.name, a.model.jointNames()});
  plant_ = std::make_unique<MujocoPlant>(po, descs);
  std::vector<Eigen::VectorXd> q0(setup_.arms.size());
  for (std::size_t i = 0; i < setup_.arms.size(); ++i) {
    auto it = s_.initial.find(setup_.arms[i].name);
    if (it != s_.initial.end()) q0[i] = it->second;
  }
  plant_->reset(s_.keyframe, q0);

  const ObserverMode mode = (variant && variant->observer != ObserverMode::kDefault) ? variant->observer : s_.observer;
  arms_.clear();
  arms_.resize(setup_.arms.size());
  states_.assign(setup_.arms.size(), JointState(kN));
  torques_.assign(setup_.arms.size(), Eigen::VectorXd::Zero(kN));
  prev_torques_ = torques_;
  plant_->read(states_);
  for (std::size_t i = 0; i < setup_.arms.size(); ++i) {
    Arm& a = arms_[i];
    a.setup = &setup_.arms[i];
    a.name = a.setup->name;
    ControllerOptions opt = a.setup->options;
    if (mode == ObserverMode::kOff) opt.observer_enabled = false;
    if (mode == ObserverMode::kPd || mode == ObserverMode::kPid) opt.observer_enabled = true;
    if (s_.torque_rate_limit > 0.0) opt.torque_rate_limit = s_.torque_rate_limit;
    if (s_.null_space_set) opt.null_space_projection = s_.null_space_projection;
    auto adjust = [&](GainSet g) {
      if (mode == ObserverMode::kPd) g.observer_integral.setZero();
      return g;
    };
    GainSet g = adjust(a.setup->profile(s_.profile));
    for (const auto& kv : s_.gains.values) {
      const Eigen::Map<const Eigen::VectorXd> v(kv.second.data(), static_cast<Eigen::Index>(kv.second.size()));
      if (kv.first == "joint_stiffness") g.joint_stiffness = v;
      if (kv.first == "joint_damping") g.joint_damping = v;
      if (kv.first == "task_stiffness") g.task_stiffness = v.asDiagonal();
      if (kv.first == "task_damping") g.task_damping = v.asDiagonal();
    }
    a.controller = std::make_unique<CompliantController>(a.setup->model, opt, g);
    a.controller->setBlendProfiles(adjust(a.setup->profile(a.setup->blend_joint_profile)),
                                   adjust(a.setup->profile(a.setup->blend_task_profile)));
    a.ik = std::make_unique<DlsIk>(a.setup->model);
    a.kin_meas = std::make_unique<KinematicsData>(a.setup->model);
    a.kin_des = std::make_unique<KinematicsData>(a.setup->model);
    a.target = JointTarget(kN);
    a.q0 = states_[i].q;
    a.q_prev_des = a.q0;
    a.scratch = a.q0;
    a.ik->setPosture(a.q0);
    a.base = a.setup->model.basePoseInRoot();
    a.kin_meas->compute(a.q0, KinematicsData::kPose);
    a.tool0 = a.base * a.kin_meas->tipPose();
    a.tool = a.tool0;
    auto it = s_.targets.find(a.name);
    if (it != s_.targets.end()) a.spec = it->second;
    a.ik_target = a.spec.kind == TargetKind::kCartesianWaypoints || a.spec.kind == TargetKind::kMirror ||
                  a.spec.kind == TargetKind::kPinInsertion;
    a.first = true;
    a.target.q = a.q0;
  }
  for (const auto& a : arms_)
    if (a.spec.kind == TargetKind::kMirror && armIndex(a.spec.mirror_of) < 0)
      throw ScenarioError(s_.source + ": arms." + a.name + ".of: no arm '" + a.spec.mirror_of + "'");

  dist_body_.clear();
  for (const auto& d : s_.disturbances) dist_body_.push_back(plant_->bodyId(d.body));
  next_event_ = 0;

  if (s_.has_pin_insertion) {
    const PinInsertionSpec& p = s_.pin;
    pin_ = PinState();
    pin_.tip_site = plant_->siteId(p.tip_site);
    pin_.hole_site = plant_->siteId(p.hole_site);
    pin_.pin_body = plant_->bodyId(p.pin_body);
    const int tool_site = plant_->siteId(p.tool_site);
    // The robot knows its pin (tip in the tool frame) and believes the hole is where the MJCF puts it;
    // the real hole is moved by the estimation error.
    pin_.est_hole = plant_->sitePosition(pin_.hole_site);
    pin_.tip_in_tool = plant_->siteRotation(tool_site).transpose() *
                       (plant_->sitePosition(pin_.tip_site) - plant_->sitePosition(tool_site));
    std::mt19937 rng(p.hole_seed + 1000u * static_cast<unsigned>(run));
    std::uniform_real_distribution<double> u(-p.hole_error_mm * 1e-3, p.hole_error_mm * 1e-3);
    const Eigen::Vector3d err(u(rng), u(rng), 0.0);
    plant_->offsetBody(p.hole_body, err);
    pin_.real_hole_z = plant_->sitePosition(pin_.hole_site).z();
    std::ostringstream note;
    note << "run " << run << ": hole moved by (" << err.x() * 1e3 << ", " << err.y() * 1e3 << ") mm";
    notes_.push_back(note.str());
    const int ai = armIndex(p.arm);
    pin_.start_tip = arms_[ai].tool0 * pin_.tip_in_tool;
    pin_.tip_des = pin_.start_tip;
    pin_.w = Eigen::VectorXd::Zero(kN);
  }
  samples_.clear();
  samples_.reserve(static_cast<std::size_t>(s_.duration / plant_->model()->opt.timestep / plant_->substeps()) + 2);
}

void Runner::solveIk(Arm& a, const Eigen::Isometry3d& goal_world, double dt) {
  const Eigen::Isometry3d goal = a.base.inverse() * goal_world;
  a.scratch = a.target.q;
  a.ik->solve(goal, a.scratch);
  if (a.first) {
    a.target.dq.setZero();
  } else {
    a.target.dq = (a.scratch - a.target.q) / dt;
  }
  a.target.ddq.setZero();
  a.target.q = a.scratch;
}

void Runner::pinTarget(Arm& a, double t, double dt, Eigen::Isometry3d& goal) {
  const PinInsertionSpec& p = s_.pin;
  const Eigen::Vector3d hover = pin_.est_hole + Eigen::Vector3d(0, 0, p.hover_mm * 1e-3);
  // What the robot measures: tip from FK(q) and the contact force from the joint torques.
  const Eigen::Vector3d tip = a.tool * pin_.tip_in_tool;
  const double elapsed = t - pin_.phase_t0;
  const double v = p.descend_speed_mm_s * 1e-3;
  auto enter = [&](Phase ph) {
    pin_.phase = ph;
    pin_.phase_t0 = t;
    pin_.from = pin_.tip_des;
  };
  switch (pin_.phase) {
    case kApproach: {
      double sj, ds, dds;
      minJerk(t / p.approach_time, sj, ds, dds);
      pin_.tip_des = pin_.start_tip + sj * (hover - pin_.start_tip);
      if (t >= p.approach_time) enter(kSettle);
      break;
    }
    case kSettle:
      pin_.tip_des = hover;
      if (elapsed >= p.settle_time) enter(kDescend);
      break;
    case kDescend:
      pin_.tip_des.z() -= v * dt;
      if (std::abs(pin_.f_filt) > p.force_threshold_n) {
        pin_.z_contact = tip.z();
        enter(kSearch);
        pin_.tip_des.z() = pin_.z_contact - p.press_mm * 1e-3;
        pin_.from = pin_.tip_des;
      } else if (tip.z() < pin_.est_hole.z() - p.success_depth_mm * 1e-3) {
        pin_.z_contact = pin_.est_hole.z();  // slid in along the chamfer without reaching the threshold
        enter(kInsert);
      }
      break;
    case kSearch: {
      if (tip.z() < pin_.z_contact - p.entry_drop_mm * 1e-3) {
        pin_.tip_des.x() = tip.x();
        pin_.tip_des.y() = tip.y();
        enter(kInsert);
        break;
      }
      if (elapsed < 0.3) break;  // let the press force settle before judging
      pin_.searched = true;
      const double ts = elapsed - 0.3;
      const int k = static_cast<int>(ts / p.spiral_step_time);
      if (k >= p.spiral_steps) {
        enter(kFailed);
        break;
      }
      auto point = [&](int i) {
        const double th = i * p.spiral_step_deg * M_PI / 180.0;
        const double r = p.spiral_r0_mm * 1e-3 * std::exp(p.spiral_growth * th);
        return Eigen::Vector2d(pin_.est_hole.x() + r * std::cos(th), pin_.est_hole.y() + r * std::sin(th));
      };
      const double frac = (ts - k * p.spiral_step_time) / p.spiral_step_time;
      const Eigen::Vector2d a0 = (k == 0) ? Eigen::Vector2d(pin_.from.x(), pin_.from.y()) : point(k - 1);
      const Eigen::Vector2d xy = a0 + frac * (point(k) - a0);
      pin_.tip_des.x() = xy.x();
      pin_.tip_des.y() = xy.y();
      pin_.spiral_k = k;
      break;
    }
    case kInsert:
      pin_.tip_des.z() = std::max(pin_.tip_des.z() - v * dt, pin_.z_contact - p.insert_depth_mm * 1e-3);
      if (pin_.tip_des.z() <= pin_.z_contact - p.insert_depth_mm * 1e-3 + 1e-9) enter(kHoldIn);
      break;
    case kHoldIn:
    case kFailed:
      break;
  }
  goal.linear() = arms_[armIndex(p.arm)].tool0.linear();
  goal.translation() = pin_.tip_des - goal.linear() * pin_.tip_in_tool;
}

void Runner::target(Arm& a, double t, double dt) {
  const ArmTargetSpec& sp = a.spec;
  switch (sp.kind) {
    case TargetKind::kHold:
      a.target.q = a.q0;
      a.target.dq.setZero();
      a.target.ddq.setZero();
      break;
    case TargetKind::kJointWaypoints: {
      double t_prev = 0.0;
      a.target.q = a.q0;
      a.target.dq.setZero();
      a.target.ddq.setZero();
      const Eigen::VectorXd* q_prev = &a.q0;
      for (const auto& w : sp.joint_waypoints) {
        if (w.relative) {
          a.scratch = a.q0 + w.q;
        } else {
          a.scratch = w.q;
        }
        if (t < w.t) {
          double sj, ds, dds;
          const double T = w.t - t_prev;
          minJerk((t - t_prev) / T, sj, ds, dds);
          a.target.q = *q_prev + sj * (a.scratch - *q_prev);
          a.target.dq = (ds / T) * (a.scratch - *q_prev);
          a.target.ddq = (dds / (T * T)) * (a.scratch - *q_prev);
          return;
        }
        a.q_prev_des = a.scratch;
        q_prev = &a.q_prev_des;
        t_prev = w.t;
        a.target.q = a.scratch;
      }
      break;
    }
    case TargetKind::kSine: {
      const double tt = t - sp.sine_start;
      const double w = 2.0 * M_PI * sp.sine_frequency;
      double f = 0, df = 0, ddf = 0;
      if (tt > 0) {
        if (sp.sine_fade_in > 0.0) {
          minJerk(tt / sp.sine_fade_in, f, df, ddf);
          if (tt >= sp.sine_fade_in) df = ddf = 0.0;
          df /= sp.sine_fade_in;
          ddf /= sp.sine_fade_in * sp.sine_fade_in;
        } else {
          f = 1.0;
        }
      }
      const double sn = std::sin(w * std::max(tt, 0.0)), cs = std::cos(w * std::max(tt, 0.0));
      a.target.q = a.q0 + (f * sn) * sp.sine_amplitude;
      a.target.dq = (df * sn + f * w * cs) * sp.sine_amplitude;
      a.target.ddq = (ddf * sn + 2.0 * df * w * cs - f * w * w * sn) * sp.sine_amplitude;
      break;
    }
    case TargetKind::kCartesianWaypoints: {
      Eigen::Vector3d off = Eigen::Vector3d::Zero(), prev = Eigen::Vector3d::Zero();
      double t_prev = 0.0;
      off = sp.cartesian_waypoints.back().offset;
      for (const auto& w : sp.cartesian_waypoints) {
        if (t < w.t) {
          double sj, ds, dds;
          minJerk((t - t_prev) / (w.t - t_prev), sj, ds, dds);
          off = prev + sj * (w.offset - prev);
          break;
        }
        prev = w.offset;
        t_prev = w.t;
      }
      Eigen::Isometry3d goal = a.tool0;
      goal.translation() += off;
      solveIk(a, goal, dt);
      break;
    }
    case TargetKind::kMirror: {
      const Arm& o = arms_[armIndex(sp.mirror_of)];
      // Mirror the other arm's motion (from its start) through the platform's mid-plane y = 0.
      Eigen::Isometry3d goal = a.tool0;
      goal.translation() += kMirror * (o.tool.translation() - o.tool0.translation());
      const Eigen::Matrix3d dR = o.tool.linear() * o.tool0.linear().transpose();
      goal.linear() = (kMirror * dR * kMirror) * a.tool0.linear();
      solveIk(a, goal, dt);
      break;
    }
    case TargetKind::kPinInsertion: {
      Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
      pinTarget(a, t, dt, goal);
      solveIk(a, goal, dt);
      break;
    }
  }
}

void Runner::cycle(Sample& rec) {
  const double dt = s_.plant.control_period;
  plant_->read(states_);
  const double t = plant_->time();
  rec.t = t;
  // Measured tool poses (FK of the measured q: what the robot itself knows).
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    Arm& a = arms_[i];
    const bool pin_arm = s_.has_pin_insertion && a.name == s_.pin.arm;
    a.kin_meas->compute(states_[i].q, pin_arm ? KinematicsData::kAll : KinematicsData::kPose);
    a.tool = a.base * a.kin_meas->tipPose();
    if (pin_arm) {
      // Contact force as the paper measures it: joint torques through the Jacobian (quasi-static),
      //   Jᵀ F_ext = g(q) − τ_link  →  F = (J Jᵀ + λ²I)⁻¹ J (g − τ_link), world-aligned, low-passed.
      const Jacobian& J = a.kin_meas->jacobian();
      pin_.w = a.kin_meas->gravityTorque() - a.setup->options.torque_sensor_sign * states_[i].tau_J;
      pin_.A.noalias() = J * J.transpose();
      pin_.A.diagonal().array() += 1e-4;
      pin_.w6.noalias() = J * pin_.w;
      const Eigen::Matrix<double, 6, 1> F = pin_.A.ldlt().solve(pin_.w6);
      const double fz = (a.base.linear() * F.head<3>()).z();
      const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * s_.pin.force_filter_hz));
      pin_.f_filt += alpha * (fz - pin_.f_filt);
      rec.fz_est = pin_.f_filt;
    }
  }
  // Gain / blend schedule.
  while (next_event_ < s_.schedule.size() && t + 1e-9 >= s_.schedule[next_event_].t) {
    const ScheduleEvent& e = s_.schedule[next_event_++];
    for (auto& a : arms_) {
      if (e.arm != "both" && e.arm != a.name) continue;
      if (!e.profile.empty()) {
        GainSet g = a.setup->profile(e.profile);
        if (s_.observer == ObserverMode::kPd) g.observer_integral.setZero();
        a.controller->setGains(g, e.ramp);
      } else {
        a.controller->setBlend(e.blend, e.ramp);
      }
    }
  }
  // Targets, then the controllers.
  double us = 0.0;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    Arm& a = arms_[i];
    target(a, t, dt);
    a.first = false;
    const auto t0 = std::chrono::steady_clock::now();
    const ControlOutput& out = a.controller->update(states_[i], a.target, dt);
    const auto t1 = std::chrono::steady_clock::now();
    us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (isFault(out.status)) ++faults_;
    torques_[i] = out.tau;
  }
  controller_us_.push_back(static_cast<float>(us));
  plant_->write(torques_);
  // Disturbances.
  plant_->clearForces();
  rec.applied.setZero();
  const mjData* d = plant_->data();
  for (std::size_t k = 0; k < s_.disturbances.size(); ++k) {
    const DisturbanceSpec& ds = s_.disturbances[k];
    const int b = dist_body_[k];
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * b + 3 * r + c];
    const Eigen::Vector3d point = Eigen::Vector3d(d->xpos + 3 * b) + R * ds.offset;
    if (k == 0) rec.dist_point = point;
    if (t + 1e-9 >= ds.start && t < ds.end) {
      plant_->applyForce(b, ds.force, point);
      rec.applied += ds.force;
    }
  }
  // Record.
  rec.torque_step = 0.0;
  for (std::size_t i = 0; i < arms_.size() && i < 2; ++i) {
    Arm& a = arms_[i];
    ArmRecord& r = rec.arm[i];
    a.kin_des->compute(a.target.q, KinematicsData::kPose);
    r.p = a.tool.translation();
    r.p_des = (a.base * a.kin_des->tipPose()).translation();
    r.q = states_[i].q;
    r.q_des = a.target.q;
    r.tau = torques_[i];
    r.tau_J = states_[i].tau_J;
    if (samples_.size() > 1) rec.torque_step = std::max(rec.torque_step, (torques_[i] - prev_torques_[i]).cwiseAbs().maxCoeff());
    prev_torques_[i] = torques_[i];
  }
  if (s_.has_pin_insertion) {
    rec.phase = pin_.phase;
    rec.contact = plant_->contactForceOn(pin_.pin_body);
    rec.tip_depth = pin_.real_hole_z - plant_->sitePosition(pin_.tip_site).z();
    pin_.max_depth = std::max(pin_.max_depth, rec.tip_depth);
    pin_.max_force = std::max(pin_.max_force, rec.contact.norm());
  }
  const auto p0 = std::chrono::steady_clock::now();
  plant_->advance(dt);
  physics_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
}

double rmse(double sum_sq, double n) { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; }

void Runner::evaluateRun(int run, const VariantSpec* variant) {
  auto pool = [&](const std::string& k, double e2) {
    auto& p = pooled_[k];
    p.first += e2;
    p.second += 1.0;
  };
  const double settle = s_.settle_time;
  // Generic tracking metrics, both arms, after settle_time.
  double sum_tool = 0, n_tool = 0, sum_joint = 0, n_joint = 0;
  for (const Sample& r : samples_) {
    if (r.t < settle) continue;
    for (std::size_t i = 0; i < arms_.size() && i < 2; ++i) {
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
    const int ai = armIndex(s_.pin.arm);
    const double w0 = s_.rmse_window_start, w1 = w0 + s_.rmse_window_length;
    for (const Sample& r : samples_) {
      if (r.t < w0 || r.t > w1) continue;
      const Eigen::Vector3d e = (r.arm[ai].p - r.arm[ai].p_des) * 100.0;  // cm
      pool("rmse_cm_x", e.x() * e.x());
      pool("rmse_cm_y", e.y() * e.y());
      pool("rmse_cm_z", e.z() * e.z());
    }
    const double depth = samples_.empty() ? 0.0 : samples_.back().tip_depth;
    const bool success = depth > s_.pin.success_depth_mm * 1e-3;
    per_run_["success_rate"].push_back(success ? 1.0 : 0.0);
    per_run_["insertion_depth_mm"].push_back(std::max(0.0, depth) * 1e3);
    per_run_["max_contact_force_n"].push_back(pin_.max_force);
    per_run_["searches"].push_back(pin_.searched ? 1.0 : 0.0);
    std::ostringstream note;
    note << "run " << run << ": " << (success ? "inserted" : "NOT inserted") << ", depth "
         << std::setprecision(3) << depth * 1e3 << " mm, phase " << pin_.phase
         << (pin_.searched ? ", spiral search used" : ", no search needed") << ", contact at "
         << (pin_.real_hole_z - pin_.z_contact) * 1e3 << " mm below the hole top";
    notes_.push_back(note.str());
  }

  if (!s_.disturbances.empty()) {
    const DisturbanceSpec& ds = s_.disturbances.front();
    const int ai = armIndex(prefixOf(ds.body));
    if (ai >= 0) {
      const double t_ret = ds.end + s_.return_delay;
      double peak = 0, dev_peak = 0, body_peak = 0, ret_err = 0, joint_ret = 0;
      bool have_start = false;
      Eigen::Vector3d body0 = Eigen::Vector3d::Zero();
      Vec7 q_start = Vec7::Zero();
      const Sample* ret = nullptr;
      for (const Sample& r : samples_) {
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
      const std::string arm = arms_[ai].name;
      per_run_[arm + "_peak_deflection_mm"].push_back(peak * 1e3);
      per_run_[arm + "_return_error_mm"].push_back(ret_err * 1e3);
      per_run_["tool_peak_deviation_mm"].push_back(dev_peak * 1e3);
      per_run_["elbow_peak_displacement_mm"].push_back(body_peak * 1e3);
      per_run_["joint_return_error_rad"].push_back(joint_ret);
      // Expected spring deflection |F| / (dᵀ K_x d), with the arm's task stiffness (position block).
      const Eigen::Matrix3d K = arms_[ai].controller->activeGains().task_stiffness.topLeftCorner<3, 3>();
      const double f = ds.force.norm();
      if (f > 0) {
        const Eigen::Vector3d dir = arms_[ai].base.linear().transpose() * (ds.force / f);
        const double k = dir.dot(K * dir);
        per_run_["expected_deflection_mm"].push_back(k > 0 ? f / k * 1e3 : std::numeric_limits<double>::infinity());
      }
      // Follow error of a mirroring arm: its tool vs its own commanded (mirrored) tool.
      for (std::size_t j = 0; j < arms_.size(); ++j) {
        if (arms_[j].spec.kind != TargetKind::kMirror) continue;
        double s2 = 0, n = 0;
        for (const Sample& r : samples_) {
          if (r.t < settle) continue;
          s2 += (r.arm[j].p - r.arm[j].p_des).squaredNorm();
          n += 1;
        }
        per_run_[arms_[j].name + "_follow_rmse_mm"].push_back(rmse(s2, n) * 1e3);
      }
    }
  }

  if (!s_.schedule.empty()) {
    double max_step = 0.0, max_jump = 0.0, max_step_all = 0.0;
    for (std::size_t k = 0; k < s_.schedule.size(); ++k) {
      const ScheduleEvent& e = s_.schedule[k];
      const double ramp = e.ramp >= 0 ? e.ramp : setup_.arms.front().options.ramp_time;
      const double w_end = e.t + ramp + 0.2;
      const double seg_end = (k + 1 < s_.schedule.size()) ? s_.schedule[k + 1].t : s_.duration;
      Eigen::Vector3d e0[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      bool have0 = false;
      double s2 = 0, n = 0;
      for (const Sample& r : samples_) {
        if (r.t >= e.t && r.t <= w_end) {
          if (!have0) {
            for (int i = 0; i < 2; ++i) e0[i] = r.arm[i].p - r.arm[i].p_des;
            have0 = true;
          }
          max_step = std::max(max_step, r.torque_step);
          for (int i = 0; i < 2; ++i) max_jump = std::max(max_jump, ((r.arm[i].p - r.arm[i].p_des) - e0[i]).norm());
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
    for (const Sample& r : samples_) max_step_all = std::max(max_step_all, r.torque_step);
    per_run_["max_torque_step_nm"].push_back(max_step);
    per_run_["max_torque_step_nm_whole_run"].push_back(max_step_all);
    per_run_["max_tool_jump_mm"].push_back(max_jump * 1e3);
  }
}

void Runner::writeRun(int run, std::ofstream& csv, bool header) {
  const std::size_t na = std::min<std::size_t>(arms_.size(), 2);
  if (header) {
    csv << "run,t,phase";
    for (std::size_t i = 0; i < na; ++i) {
      const std::string& a = arms_[i].name;
      for (const char* f : {"q_d", "q", "tau", "tau_J"})
        for (int j = 0; j < kN; ++j) csv << "," << a << "." << f << "." << j;
      for (const char* f : {"tool_x", "tool_y", "tool_z", "tool_d_x", "tool_d_y", "tool_d_z"}) csv << "," << a << "." << f;
    }
    csv << ",contact_fx,contact_fy,contact_fz,f_est_z,applied_fx,applied_fy,applied_fz,dist_x,dist_y,dist_z,tip_depth\n";
  }
  csv << std::setprecision(7);
  for (std::size_t k = 0; k < samples_.size(); k += static_cast<std::size_t>(s_.log_decimation)) {
    const Sample& r = samples_[k];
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
    setupRun(static_cast<int>(run), runs[run]);
    const std::size_t cycles = static_cast<std::size_t>(std::llround(s_.duration / s_.plant.control_period));
    controller_us_.reserve(controller_us_.size() + cycles);
    auto last_print = std::chrono::steady_clock::now();
    const auto w0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < cycles; ++k) {
      samples_.emplace_back();
      cycle(samples_.back());
      if (tty && (k % 200 == 0)) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_print).count() > 0.1) {
          last_print = now;
          const double done = (run * s_.duration + k * s_.plant.control_period) / total_sim;
          const int width = 40, fill = static_cast<int>(done * width);
          std::fprintf(stderr, "\r%s [%s%s] %3d%%  run %zu/%zu", s_.name.c_str(), std::string(fill, '#').c_str(),
                       std::string(width - fill, '.').c_str(), static_cast<int>(done * 100), run + 1, runs.size());
          std::fflush(stderr);
        }
      }
    }
    wall_total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    sim_time_total_ += cycles * s_.plant.control_period;
    plant_warnings_ += plant_->warnings();
    evaluateRun(static_cast<int>(run), runs[run]);
    if (csv.is_open()) writeRun(static_cast<int>(run), csv, run == 0);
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
        k == "expected_deflection_mm" || k.find("follow_rmse") != std::string::npos) {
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
