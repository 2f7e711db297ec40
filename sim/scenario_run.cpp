// Run assembly: the plant, one controller and ArmRuntime per arm, the loop, the reference sources and the
// schedule of one run, and the cycle hook that drives the schedule and disturbances and records the cycle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "scenario_run_state.hpp"

namespace compliant {

std::string armOfBody(const std::string& body) {
  for (const char* arm : {"left", "right"})
    if (body.rfind(arm, 0) == 0) return arm;
  return "";
}

int ScenarioRun::Impl::armIndex(const std::string& name) const {
  for (std::size_t i = 0; i < arms.size(); ++i)
    if (arms[i].name == name) return static_cast<int>(i);
  return -1;
}

ScenarioRun::Impl::Impl(const Scenario& scenario, int run, const VariantSpec* v, const ScenarioRunOptions& o)
    : s(scenario), index(run), variant(v), options(o), setup(loadScenarioControllerSetup(scenario, v)) {
  for (const auto& a : setup.arms) {
    if (a.model.dof() != kSimArmJoints) throw ScenarioError("arm '" + a.name + "': the simulator expects 7 joints");
    setup.arm(a.name).profile(s.profile);  // validates the profile name
  }
  for (const auto& t : s.targets) setup.arm(t.first);
  for (const auto& e : s.schedule)
    if (!e.profile.empty()) setup.arms.front().profile(e.profile);

  PlantOptions po = s.plant;
  if (variant && variant->friction_scale >= 0.0) po.friction_scale = variant->friction_scale;
  // Each repetition gets fresh noise but the same robot: draw_seed 0 means the scenario's seed, not the run's.
  if (po.draw_seed == 0) po.draw_seed = s.plant.seed;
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
  // Joint waypoints beyond a position limit of the arm's model are refused before the first cycle
  // (relative ones against the configuration the plant starts from).
  {
    std::vector<JointState> start(setup.arms.size(), JointState(kSimArmJoints));
    plant->read(start);
    for (std::size_t i = 0; i < setup.arms.size(); ++i) {
      const auto it = s.targets.find(setup.arms[i].name);
      if (options.targets && it != s.targets.end())
        checkJointWaypoints(s.source, setup.arms[i].name, it->second, setup.arms[i].model, start[i].q);
    }
    plant->reset(s.keyframe, q0);  // reseeds the sensor noise the read above drew from
  }

  mode = (variant && variant->observer != ObserverMode::kDefault) ? variant->observer : s.observer;
  if (setup.as_published) {
    mode = ObserverMode::kDefault;
    notes.push_back(
        setup.source + " runs as published: the scenario's controller overrides do not apply" +
        std::string(s.controller.collision.IsMap() ? " (its collision detector watches, reaction ignore)" : ""));
  }
  buildArms();

  // The loop, on the plant's simulated clock. No telemetry ring (the hook records every cycle).
  LoopOptions lo;
  lo.period = s.plant.control_period;
  lo.telemetry_decimation = 0;
  lo.telemetry_capacity = 1;
  std::vector<ArmRuntime*> runtimes;
  for (Arm& a : arms) runtimes.push_back(a.runtime.get());
  loop = std::make_unique<ControlLoop>(*plant, runtimes, lo);
  loop->setCycleHook(&Impl::hook, this);

  buildSources();  // after the loop: a mirror reads the leader's measured state from it
  buildSchedule();
  for (const auto& d : s.disturbances) dist_body.push_back(plant->bodyId(d.body));
  if (s.has_obstacle) {
    obstacle_body = plant->bodyId(s.obstacle.body);
    plant->offsetBody(obstacle_body, s.obstacle.hidden_offset);  // parked until it appears
  }
  if (!s.disturbances.empty()) predictStaticResponse();

  total = static_cast<std::size_t>(std::llround(s.duration / s.plant.control_period));
  if (options.record) {
    samples.reserve(total + 2);
    controller_us.reserve(total + 2);
    cycle_us.reserve(total + 2);
  }
  for (auto& p : prev_tau) p.setZero();
}

GainSet ScenarioRun::Impl::forObserverMode(GainSet g) const {
  if (mode == ObserverMode::kPd) g.observer_integral.setZero();
  return g;
}

// The scenario's own switches on the controller (observer ablation, rate limit, null space, motor angle, a
// variant's reaction); a baseline run as published gets none of them.
void ScenarioRun::Impl::applyScenarioOptions(ControllerOptions& opt) const {
  if (mode == ObserverMode::kOff) opt.observer_enabled = false;
  if (mode == ObserverMode::kPd || mode == ObserverMode::kPid) opt.observer_enabled = true;
  if (s.torque_rate_limit > 0.0) opt.torque_rate_limit = s.torque_rate_limit;
  if (s.null_space_set) opt.null_space_projection = s.null_space_projection;
  if (s.motor_angle_from_torque >= 0) opt.motor_angle_from_torque = s.motor_angle_from_torque == 1;
  if (s.motor_angle_from_torque == 1) opt.flexible_joint_offset = true;  // the option needs the K_s⁻¹·g offset
  if (variant && !variant->collision_reaction.empty()) {
    const std::string& r = variant->collision_reaction;
    opt.collision.reaction = r == "ignore"    ? CollisionReaction::kIgnore
                             : r == "float"   ? CollisionReaction::kFloat
                             : r == "retract" ? CollisionReaction::kRetract
                                              : CollisionReaction::kStop;
  }
}

// One controller and one ArmRuntime per arm, with the scenario's option overrides (its gain and options
// overrides are in the set-up already).
void ScenarioRun::Impl::buildArms() {
  arms.resize(setup.arms.size());
  for (std::size_t i = 0; i < setup.arms.size(); ++i) {
    Arm& a = arms[i];
    a.setup = &setup.arms[i];
    a.name = a.setup->name;
    ControllerOptions opt = a.setup->options;
    if (!setup.as_published) applyScenarioOptions(opt);
    GainSet g = forObserverMode(a.setup->profile(s.profile));
    a.controller = std::make_unique<CompliantController>(a.setup->model, opt, g);
    a.controller->setBlendProfiles(forObserverMode(a.setup->profile(a.setup->blend_joint_profile)),
                                   forObserverMode(a.setup->profile(a.setup->blend_task_profile)));
    a.runtime = std::make_unique<ArmRuntime>(a.name, *a.controller, followerConfigFor(a.setup->model));
    a.kin_meas = std::make_unique<KinematicsData>(a.setup->model);
    a.kin_des = std::make_unique<KinematicsData>(a.setup->model);
    a.base = a.setup->model.basePoseInRoot();
    auto it = s.targets.find(a.name);
    if (options.targets && it != s.targets.end()) a.spec = it->second;  // else kHold: the follower holds
  }
}

// The scenario's targets as reference sources.
void ScenarioRun::Impl::buildSources() {
  const double period = s.plant.control_period;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    Arm& a = arms[i];
    const RobotModel& model = a.setup->model;
    switch (a.spec.kind) {
      case TargetKind::kHold: break;  // the follower holds the measured start position
      case TargetKind::kJointWaypoints:
        a.source = std::make_unique<JointWaypointSource>(a.spec.joint_waypoints, kSimArmJoints);
        break;
      case TargetKind::kSine:
        a.source = std::make_unique<SineSource>(a.spec.sine_amplitude, a.spec.sine_frequency, a.spec.sine_fade_in,
                                                a.spec.sine_start);
        break;
      case TargetKind::kCartesianWaypoints:
        a.source = std::make_unique<CartesianWaypointSource>(model, period, a.spec.cartesian_waypoints,
                                                             a.spec.max_linear_speed);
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
        std::mt19937 rng(p.hole_seed + 1000u * static_cast<unsigned>(index));
        std::uniform_real_distribution<double> u(-p.hole_error_mm * 1e-3, p.hole_error_mm * 1e-3);
        const Eigen::Vector3d err(u(rng), u(rng), 0.0);
        plant->offsetBody(p.hole_body, err);
        real_hole_z = plant->sitePosition(hole_site).z();
        std::ostringstream note;
        note << "run " << index << ": hole moved by (" << err.x() * 1e3 << ", " << err.y() * 1e3 << ") mm";
        notes.push_back(note.str());
        auto src = std::make_unique<PinInsertionSource>(model, period, p, a.setup->options.torque_sensor_sign, est_hole,
                                                        tip_in_tool);
        pin = src.get();
        pin_arm = static_cast<int>(i);
        a.source = std::move(src);
        break;
      }
      case TargetKind::kPinPickInsert: buildPickSource(i); break;
    }
    if (a.source) a.runtime->setReferenceSource(a.source.get());
  }
}

// The pin's and the hole's poses as the robot's tags give them: the plant's, plus an error drawn per
// repetition (PinPickSpec::tag_sigma_mm, per axis). The plant stays as the MJCF has it.
void ScenarioRun::Impl::buildPickSource(std::size_t i) {
  const PinInsertionSpec& p = s.pin;
  const PinPickSpec& k = s.pick;
  tip_site = plant->siteId(p.tip_site);
  const int hole_site = plant->siteId(p.hole_site);
  pin_body = plant->bodyId(k.pin_body);
  hole_body = plant->bodyId(p.hole_body);
  fixture_top_z = plant->bodyPosition(plant->bodyId(k.fixture_body)).z();
  const Eigen::Vector3d pin_frame = plant->bodyPosition(pin_body), hole = plant->sitePosition(hole_site);
  const double tip_in_pin = (plant->sitePosition(tip_site) - pin_frame).norm();  // the pin's drawing
  std::mt19937 rng(k.tag_seed + 1000u * static_cast<unsigned>(index));
  std::normal_distribution<double> tag(0.0, k.tag_sigma_mm * 1e-3);
  const Eigen::Vector3d pin_err(tag(rng), tag(rng), tag(rng));
  const Eigen::Vector3d hole_err(tag(rng), tag(rng), tag(rng));
  real_hole = hole;
  real_hole_z = hole.z();
  std::ostringstream note;
  note << "run " << index << ": tag errors pin (" << pin_err.x() * 1e3 << ", " << pin_err.y() * 1e3 << ", "
       << pin_err.z() * 1e3 << ") mm, hole (" << hole_err.x() * 1e3 << ", " << hole_err.y() * 1e3 << ", "
       << hole_err.z() * 1e3 << ") mm";
  notes.push_back(note.str());
  Arm& a = arms[i];
  auto src = std::make_unique<PinPickInsertSource>(a.setup->model, s.plant.control_period, p, k,
                                                   a.setup->options.torque_sensor_sign, pin_frame + pin_err,
                                                   hole + hole_err, tip_in_pin);
  pick = src.get();
  pin_arm = static_cast<int>(i);
  a.source = std::move(src);
}

// The pick's gripper command to the gripper's driver, its declared contact, and the outcome from the plant's
// truth (whether the lift took the pin out of the fixture, the depth when the gripper opened).
void ScenarioRun::Impl::drivePick() {
  const auto ai = static_cast<std::size_t>(pin_arm);
  plant->setGripper(ai, pick->gripperCommand());
  const bool expect = pick->contactExpected();
  const int phase = pick->phase();
  const bool holding = phase >= PinPickInsertSource::kLift && phase < PinPickInsertSource::kRetract;
  const double scale = expect ? s.pin.contact_scale : holding ? s.pick.holding_contact_scale : 1.0;
  if (s.pin.contact_scale > 0.0 && scale != pick_contact_scale) {
    arms[ai].controller->setContactScale(scale);
    pin_contact_declared = expect;
    pick_contact_scale = scale;
  }
  const double tip_z = plant->sitePosition(tip_site).z();
  if (grasped < 0 && pick->phase() == PinPickInsertSource::kCarry) {
    grasped = tip_z > fixture_top_z + 0.005 ? 1 : 0;
    grasp_offset = plant->sitePosition(tip_site) - pick->believedTip();
  }
  // In the hole means on its axis too: a pin lying on the table is below the hole's top as well.
  if (depth_at_release < 0.0 && pick->phase() >= PinPickInsertSource::kRelease) {
    const Eigen::Vector2d off = (plant->sitePosition(tip_site) - real_hole).head<2>();
    depth_at_release = off.norm() < 1e-3 ? std::max(0.0, real_hole_z - tip_z) : 0.0;
  }
}

// Every event's gain set built now; the ones due at the start go out before the first cycle.
void ScenarioRun::Impl::buildSchedule() {
  for (const ScheduleEvent& e : s.schedule) {
    for (std::size_t i = 0; i < arms.size(); ++i) {
      if (e.arm != "both" && e.arm != arms[i].name) continue;
      Event ev;
      ev.t = e.t;
      ev.arm = i;
      ev.gains = !e.profile.empty();
      ev.blend_event = e.blend >= 0.0;
      ev.contact_scale = e.contact_scale;
      ev.g = ev.gains ? forObserverMode(arms[i].setup->profile(e.profile)) : arms[i].controller->activeGains();
      ev.blend = e.blend;
      ev.ramp = e.ramp;
      events.push_back(std::move(ev));
    }
  }
  sendDue(plant->time() + 1e-9);
}

// The static response to the first disturbance that the controller's gains predict at the initial
// configuration (the arm's linearised spring; gravity is compensated and friction observed, so neither
// enters):  (K_q' + J_tᵀ K_x J_t) δq = J_pᵀ F,  δx_tool = J_t,pos δq,  δp = J_p δq,
// with J_t the tool Jacobian (controller model, base-aligned), J_p the point Jacobian of the push point
// (MuJoCo, rotated into the base frame), K_q' = (I − J_t⁺J_t) K_q with null-space projection, else K_q.
void ScenarioRun::Impl::predictStaticResponse() {
  const DisturbanceSpec& ds = s.disturbances.front();
  const int ai = armIndex(armOfBody(ds.body));
  if (ai < 0) return;
  constexpr int kN = kSimArmJoints;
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
    for (int j = 0; j < kN; ++j)
      Jp_world(r, j) = jp[static_cast<std::size_t>(r * m->nv + pa.dof_adr[static_cast<std::size_t>(j)])];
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

// Sends every schedule event due at or before t [s] (the hook sends those of the next cycle).
void ScenarioRun::Impl::sendDue(double t) {
  while (next_event < events.size() && events[next_event].t <= t) {
    const Event& e = events[next_event++];
    ArmRuntime& rt = *arms[e.arm].runtime;
    if (e.gains) {
      rt.sendGains(e.g, e.ramp);  // same shape as the controller's: copied, no allocation
    } else if (e.blend_event) {
      rt.sendBlend(e.blend, e.ramp);
    }
    // Called between two update()s of the same thread (the hook, or before the first cycle): it applies
    // from the next cycle, like the channels above.
    if (e.contact_scale > 0.0) arms[e.arm].controller->setContactScale(e.contact_scale);
  }
}

namespace {
// World position [m] of the point at `offset` [m] in the frame of body b.
Eigen::Vector3d pointOnBody(const mjData* d, int b, const Eigen::Vector3d& offset) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->xmat[9 * b + 3 * r + c];
  return Eigen::Vector3d(d->xpos + 3 * b) + R * offset;
}
}  // namespace

// The cycle hook: after the torques are written, before the physics advances. Real-time safe.
void ScenarioRun::Impl::record(const ControlLoop& l) {
  const auto h0 = std::chrono::steady_clock::now();
  const CycleSample& cs = l.lastSample();
  const double t = cs.t;
  sendDue(t + s.plant.control_period + 1e-9);  // applied in the next cycle's step, at its time

  Sample scratch;                                                   // the record's stand-in when not recording
  Sample& rec = options.record ? samples.emplace_back() : scratch;  // reserved: no allocation
  rec.t = t;
  // Disturbances and external forces over the coming physics step.
  plant->clearForces();
  const mjData* d = plant->data();
  for (std::size_t k = 0; k < s.disturbances.size(); ++k) {
    const DisturbanceSpec& ds = s.disturbances[k];
    const int b = dist_body[k];
    const Eigen::Vector3d point = pointOnBody(d, b, ds.offset);
    if (k == 0) rec.dist_point = point;
    if (t + 1e-9 >= ds.start && t < ds.end) {
      plant->applyForce(b, ds.force, point);
      rec.applied += ds.force;
    }
  }
  for (const ExternalForce& e : external) plant->applyForce(e.body, e.force, pointOnBody(d, e.body, e.offset));
  // The obstacle moves in for the coming step; the pin insertion declares its contact from the descent on.
  if (obstacle_body >= 0 && !obstacle_in && t + s.plant.control_period + 1e-9 >= s.obstacle.appear) {
    plant->offsetBody(obstacle_body, Eigen::Vector3d::Zero());
    obstacle_in = true;
  }
  if (pin != nullptr && s.pin.contact_scale > 0.0 && !pin_contact_declared &&
      pin->phase() >= PinInsertionSource::kDescend) {
    arms[static_cast<std::size_t>(pin_arm)].controller->setContactScale(s.pin.contact_scale);
    pin_contact_declared = true;
  }
  if (pick != nullptr) drivePick();
  if (!options.record) {
    hook_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - h0).count();
    return;
  }
  // Both arms: measured and commanded tool positions, joints, torques.
  double us = 0.0;
  for (std::size_t i = 0; i < recordedArms(); ++i) {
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
    const ControlOutput& out = a.controller->lastOutput();
    rec.collision[i] = out.collision;
    rec.rate_limited += out.rate_limited ? 1 : 0;
    if (const CollisionMonitor* m = a.controller->collisionMonitor())
      rec.contact_scale[i] = m->detector().contactScale();
    if (out.external_torque.size() > 0) rec.residual[i] = out.external_torque.cwiseAbs().maxCoeff();
    rec.wrench[i] = out.external_wrench.head<3>().norm();
  }
  controller_us.push_back(static_cast<float>(us));
  cycle_us.push_back(static_cast<float>(cs.compute_time * 1e6));
  if (obstacle_body >= 0) rec.obstacle = plant->contactForceOn(obstacle_body);
  if (pin != nullptr) {
    rec.phase = pin->phase();
    rec.fz_est = pin->forceEstimateZ();
    rec.contact = plant->contactForceOn(pin_body);
    rec.tip_depth = real_hole_z - plant->sitePosition(tip_site).z();
    max_depth = std::max(max_depth, rec.tip_depth);
    max_force = std::max(max_force, rec.contact.norm());
  } else if (pick != nullptr) {
    rec.phase = pick->phase();
    rec.fz_est = pick->forceEstimateZ();
    rec.contact = plant->contactForceBetween(pin_body, hole_body);
    rec.tip_depth = real_hole_z - plant->sitePosition(tip_site).z();
    if (rec.phase < PinPickInsertSource::kRelease) {  // the arm's insertion, not the released pin landing
      max_depth = std::max(max_depth, rec.tip_depth);
      max_force = std::max(max_force, rec.contact.norm());
    }
  }
  hook_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - h0).count();
}

ScenarioRun::ScenarioRun(const Scenario& scenario, int run, const VariantSpec* variant,
                         const ScenarioRunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, run, variant, options)) {}
ScenarioRun::~ScenarioRun() = default;
std::size_t ScenarioRun::totalCycles() const { return impl_->total; }
std::size_t ScenarioRun::cyclesDone() const { return impl_->done; }
const ControlLoop& ScenarioRun::loop() const { return *impl_->loop; }
ControlLoop& ScenarioRun::loop() { return *impl_->loop; }
MujocoPlant& ScenarioRun::plant() { return *impl_->plant; }
const MujocoPlant& ScenarioRun::plant() const { return *impl_->plant; }

void ScenarioRun::setExternalForce(const std::string& body, const Eigen::Vector3d& force,
                                   const Eigen::Vector3d& offset) {
  const int b = impl_->plant->bodyId(body);  // throws SimError naming the body
  for (Impl::ExternalForce& e : impl_->external) {
    if (e.body == b) {
      e.force = force;
      e.offset = offset;
      return;
    }
  }
  impl_->external.push_back({b, force, offset});
}

void ScenarioRun::clearExternalForces() { impl_->external.clear(); }
int ScenarioRun::pinPhase() const { return impl_->pin != nullptr ? impl_->pin->phase() : -1; }

std::size_t ScenarioRun::advance(std::size_t n) {
  Impl& r = *impl_;
  if (r.options.record) n = std::min(n, r.total - r.done);  // the record is sized for the duration
  if (n == 0) return 0;
  const std::uint64_t before = r.loop->cycles();
  const auto w0 = std::chrono::steady_clock::now();
  r.loop->run(n);
  r.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const std::size_t ran = static_cast<std::size_t>(r.loop->cycles() - before);
  r.done += ran;
  return ran;
}

}  // namespace compliant
