#include "compliant_control_ros/compliant_node.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace compliant::ros_bridge {

namespace {

struct ArmParams {
  std::string name, ns, base_link, tip_link, profile, config_arm;
  std::vector<std::string> joints;  // expected joint names (optional)
};

std::string member(XmlRpc::XmlRpcValue& v, const char* key, const std::string& where, const std::string& fallback) {
  if (!v.hasMember(key)) return fallback;
  if (v[key].getType() != XmlRpc::XmlRpcValue::TypeString)
    throw NodeSetupError(where + "." + key + ": expected a string");
  return static_cast<std::string>(v[key]);
}

// ~arms: a list whose entries are an arm name, or {name, namespace, base_link, tip_link, joints, profile,
// config_arm}. Missing links / profile come from the controller configuration's arm `config_arm` (= name).
std::vector<ArmParams> readArms(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue list;
  const std::string key = pnh.resolveName("arms");
  if (!pnh.getParam("arms", list)) throw NodeSetupError(key + ": not set (the list of arms to control)");
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0)
    throw NodeSetupError(key + ": expected a non-empty list of arms");
  std::vector<ArmParams> arms;
  for (int i = 0; i < list.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    ArmParams a;
    XmlRpc::XmlRpcValue& e = list[i];
    if (e.getType() == XmlRpc::XmlRpcValue::TypeString) {
      a.name = static_cast<std::string>(e);
    } else if (e.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
      a.name = member(e, "name", where, "");
      a.ns = member(e, "namespace", where, "");
      a.base_link = member(e, "base_link", where, "");
      a.tip_link = member(e, "tip_link", where, "");
      a.profile = member(e, "profile", where, "");
      a.config_arm = member(e, "config_arm", where, "");
      if (e.hasMember("joints")) {
        XmlRpc::XmlRpcValue& j = e["joints"];
        if (j.getType() != XmlRpc::XmlRpcValue::TypeArray) throw NodeSetupError(where + ".joints: expected a list");
        for (int k = 0; k < j.size(); ++k) {
          if (j[k].getType() != XmlRpc::XmlRpcValue::TypeString)
            throw NodeSetupError(where + ".joints[" + std::to_string(k) + "]: expected a string");
          a.joints.push_back(static_cast<std::string>(j[k]));
        }
      }
    } else {
      throw NodeSetupError(where + ": expected an arm name or a mapping with 'name'");
    }
    if (a.name.empty()) throw NodeSetupError(where + ".name: missing");
    for (const auto& other : arms)
      if (other.name == a.name) throw NodeSetupError(where + ": arm '" + a.name + "' listed twice");
    if (a.ns.empty()) a.ns = a.name;
    if (a.config_arm.empty()) a.config_arm = a.name;
    arms.push_back(a);
  }
  return arms;
}

// ~<backend>/initial_positions/<arm> (the sim backend's start configuration, [rad]): n finite values within
// the joint limits, or the node does not start (beyond a limit the plant would fling the joint into its
// stop; NaN would seed the follower with NaN).
void checkInitialPositions(const ros::NodeHandle& backend_nh, const std::string& arm, const RobotModel& model) {
  const std::string name = "initial_positions/" + arm;
  std::vector<double> q;
  if (!numberListParam(backend_nh, name, q)) return;
  const std::string key = backend_nh.resolveName(name);
  if (q.size() != model.dof())
    throw NodeSetupError(key + ": expected " + std::to_string(model.dof()) + " values (" +
                         joinNames(model.jointNames()) + "), got " + std::to_string(q.size()));
  for (std::size_t j = 0; j < q.size(); ++j) {
    const std::string who = key + "[" + std::to_string(j) + "] (" + model.jointNames()[j] + ")";
    if (!std::isfinite(q[j])) throw NodeSetupError(who + ": not finite");
    if (model.isContinuous(j)) continue;
    const double lo = model.lowerLimits()[static_cast<Eigen::Index>(j)];
    const double hi = model.upperLimits()[static_cast<Eigen::Index>(j)];
    if (q[j] < lo || q[j] > hi) {
      std::ostringstream s;
      s << who << ": " << q[j] << " rad outside the joint limits [" << lo << ", " << hi << "]";
      throw NodeSetupError(s.str());
    }
  }
}

double positiveParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  const double v = param(nh, name, fallback);
  if (!(v > 0.0) || !std::isfinite(v))
    throw NodeSetupError(nh.resolveName(name) + ": expected a finite value > 0, got " + std::to_string(v));
  return v;
}

double nonNegativeParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  const double v = param(nh, name, fallback);
  if (!(v >= 0.0) || !std::isfinite(v))
    throw NodeSetupError(nh.resolveName(name) + ": expected a finite value >= 0, got " + std::to_string(v));
  return v;
}

// Default tolerances, JointTrajectoryController style: ~constraints/goal_time,
// ~constraints/stopped_velocity_tolerance, ~constraints/<joint>/{trajectory, goal}.
Tolerances readTolerances(const ros::NodeHandle& pnh, const std::vector<std::string>& joints) {
  const std::size_t n = joints.size();
  Tolerances t(n);
  const ros::NodeHandle c(pnh, "constraints");
  t.goal_time = nonNegativeParam(c, "goal_time", 1.0);
  const double stopped = nonNegativeParam(c, "stopped_velocity_tolerance", 0.01);  // [rad/s] the JTC's default
  for (std::size_t j = 0; j < n; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    t.path_position[jj] = nonNegativeParam(c, joints[j] + "/trajectory", 0.0);
    t.goal_position[jj] = nonNegativeParam(c, joints[j] + "/goal", 0.0);
    t.goal_velocity[jj] = stopped;
  }
  return t;
}

// ~collision/enabled, ~collision/reaction: overrides of every arm's collision.enabled / collision.reaction
// from the controller configuration (its thresholds, observer gain and reaction gains stay the file's). The
// reaction is fixed for the node's life: the controller builds it at construction.
void applyCollisionParams(const ros::NodeHandle& pnh, ControllerOptions& o) {
  o.collision.enabled = param(pnh, "collision/enabled", o.collision.enabled);
  const std::string reaction = param<std::string>(pnh, "collision/reaction", "");
  if (reaction.empty()) return;
  if (reaction == "ignore") {
    o.collision.reaction = CollisionReaction::kIgnore;
  } else if (reaction == "stop") {
    o.collision.reaction = CollisionReaction::kStop;
  } else if (reaction == "float") {
    o.collision.reaction = CollisionReaction::kFloat;
  } else {
    throw NodeSetupError(pnh.resolveName("collision/reaction") + ": expected ignore, stop or float, got '" + reaction +
                         "'");
  }
}

}  // namespace

CompliantNode::CompliantNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  // 1. Robot description and controller configuration.
  const std::string urdf_xml = param<std::string>(nh_, "robot_description", "");
  if (urdf_xml.empty()) throw NodeSetupError(nh_.resolveName("robot_description") + ": not set (the robot's URDF)");
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_xml);
  if (!urdf_model || !urdf_model->getRoot())
    throw NodeSetupError(nh_.resolveName("robot_description") + ": not a valid URDF");
  const std::string root_frame = urdf_model->getRoot()->name;
  const std::string config_path = param<std::string>(pnh_, "controller_config", "");
  if (config_path.empty())
    throw NodeSetupError(pnh_.resolveName("controller_config") +
                         ": not set (a compliant_control YAML file, e.g. config/frank.yaml)");
  setup_ = loadControllerSetup(config_path);
  const std::vector<ArmParams> arm_params = readArms(pnh_);

  // 2. Loop and follower settings.
  const double loop_rate = positiveParam(pnh_, "loop_rate", 1000.0);
  const double period = 1.0 / loop_rate;
  const int max_points = param(pnh_, "trajectory/max_points", 100);
  if (max_points < 1) throw NodeSetupError(pnh_.resolveName("trajectory/max_points") + ": expected >= 1");
  const double max_acceleration = positiveParam(pnh_, "trajectory/max_acceleration", 10.0);
  const double default_velocity = positiveParam(pnh_, "trajectory/default_velocity_limit", 1.0);
  const double stream_timeout = positiveParam(pnh_, "trajectory/stream_timeout", 0.1);
  const double stream_min_horizon = positiveParam(pnh_, "trajectory/stream_min_horizon", 0.01);
  const double stop_min_duration = positiveParam(pnh_, "trajectory/stop_min_duration", 0.05);
  // What a too-fast trajectory gets (its segments, or the join to its first point, beyond the velocity or
  // acceleration limits): reject (INVALID_GOAL, the JTC's answer) or time_scale (slowed down to fit).
  const std::string limits = param<std::string>(pnh_, "trajectory/limits", "reject");
  if (limits != "reject" && limits != "time_scale")
    throw NodeSetupError(pnh_.resolveName("trajectory/limits") + ": expected reject or time_scale, got '" + limits +
                         "'");
  const int buffers = param(pnh_, "trajectory/buffers", 4);
  if (buffers < 2) throw NodeSetupError(pnh_.resolveName("trajectory/buffers") + ": expected >= 2");

  ArmInterfaceOptions iface;
  iface.allow_partial_joints_goal = param(pnh_, "allow_partial_joints_goal", false);
  iface.monitor_rate = positiveParam(pnh_, "monitor_rate", 100.0);
  iface.loop_period = period;
  iface.cartesian_timeout = positiveParam(pnh_, "cartesian/timeout", 0.5);
  iface.cartesian.pose_gain = positiveParam(pnh_, "cartesian/pose_gain", iface.cartesian.pose_gain);
  iface.cartesian.max_linear_speed =
      positiveParam(pnh_, "cartesian/max_linear_speed", iface.cartesian.max_linear_speed);
  iface.cartesian.max_angular_speed =
      positiveParam(pnh_, "cartesian/max_angular_speed", iface.cartesian.max_angular_speed);
  iface.cartesian.posture_gain = nonNegativeParam(pnh_, "cartesian/posture_gain", iface.cartesian.posture_gain);

  // 3. Per arm: model from robot_description, controller from the configuration, runtime.
  backend_name_ = param<std::string>(pnh_, "backend", "sim");
  std::vector<ArmDescription> descriptions;
  std::vector<double> torque_sign;  // per arm: link-side torque = sign · tau_J
  std::vector<ArmContext> contexts;
  for (const ArmParams& p : arm_params) {
    const ArmSetup& s = setup_.arm(p.config_arm);
    const std::string base = p.base_link.empty() ? s.model.baseLink() : p.base_link;
    const std::string tip = p.tip_link.empty() ? s.model.tipLink() : p.tip_link;
    models_.push_back(std::make_unique<RobotModel>(RobotModel::fromUrdfString(urdf_xml, base, tip)));
    const RobotModel& model = *models_.back();
    if (!p.joints.empty() && p.joints != model.jointNames())
      throw NodeSetupError("arm '" + p.name + "': ~arms joints [" + joinNames(p.joints) + "] differ from the chain " +
                           base + " -> " + tip + " in robot_description: [" + joinNames(model.jointNames()) + "]");
    if (model.dof() != s.model.dof())
      throw NodeSetupError("arm '" + p.name + "': robot_description's chain " + base + " -> " + tip + " has " +
                           std::to_string(model.dof()) + " joints, the controller configuration's arm '" +
                           p.config_arm + "' " + std::to_string(s.model.dof()));
    const std::string profile = p.profile.empty() ? s.initial_profile : p.profile;
    s.profile(profile);  // throws naming the known profiles
    ControllerOptions o = s.options;
    o.nominal_period = period;
    applyCollisionParams(pnh_, o);
    if (o.collision.enabled)
      ROS_INFO("arm '%s': collision monitoring on, reaction %s", p.name.c_str(), toString(o.collision.reaction));
    controllers_.push_back(std::make_unique<CompliantController>(model, o, s.profile(profile)));
    controllers_.back()->setBlendProfiles(s.profile(s.blend_joint_profile), s.profile(s.blend_task_profile));
    FollowerConfig fc =
        followerConfigFor(model, static_cast<std::size_t>(max_points), max_acceleration, default_velocity);
    fc.stream_timeout = stream_timeout;
    fc.stream_min_horizon = stream_min_horizon;
    fc.stop_min_duration = stop_min_duration;
    fc.segment_limits = limits == "time_scale" ? SegmentLimitPolicy::kTimeScale : SegmentLimitPolicy::kReject;
    fc.default_tolerances = readTolerances(pnh_, model.jointNames());
    ArmRuntimeOptions ro;
    ro.trajectory_buffers = static_cast<std::size_t>(buffers);
    runtimes_.push_back(std::make_unique<ArmRuntime>(p.name, *controllers_.back(), fc, ro));
    descriptions.push_back({p.name, model.jointNames()});
    torque_sign.push_back(o.torque_sensor_sign);

    ArmContext ctx;
    ctx.name = p.name;
    ctx.ns = p.ns;
    ctx.model = &model;
    ctx.setup = &s;
    ctx.runtime = runtimes_.back().get();
    ctx.follower_config = fc;
    ctx.initial_profile = profile;
    ctx.root_frame = root_frame;
    contexts.push_back(ctx);
  }

  // 4. Backend and loop.
  for (std::size_t i = 0; i < arm_params.size(); ++i)
    checkInitialPositions(ros::NodeHandle(pnh_, backend_name_), arm_params[i].name, *models_[i]);
  hardware_ = makeBackend(backend_name_, ros::NodeHandle(pnh_, backend_name_), descriptions);
  LoopOptions lo;
  lo.period = period;
  lo.realtime.lock_memory = param(pnh_, "realtime/lock_memory", true);
  lo.realtime.fifo_scheduling = param(pnh_, "realtime/fifo_scheduling", true);
  lo.realtime.priority = param(pnh_, "realtime/priority", 80);
  lo.stop_on_fault = param(pnh_, "stop_on_fault", false);
  const std::string telemetry_csv = param<std::string>(pnh_, "telemetry/csv", "");
  const int telemetry_decimation = param(pnh_, "telemetry/decimation", 1);
  lo.telemetry_decimation = telemetry_csv.empty() ? 0 : static_cast<std::size_t>(std::max(1, telemetry_decimation));
  std::vector<ArmRuntime*> runtimes;
  for (auto& r : runtimes_) runtimes.push_back(r.get());
  loop_ = std::make_unique<ControlLoop>(*hardware_, runtimes, lo);
  if (!telemetry_csv.empty())
    telemetry_ = std::make_unique<TelemetryLogger>(*loop_, telemetry_csv, telemetry_csv + ".fault");

  const int js_decimation = param(pnh_, "joint_states_decimation", 1);
  const int state_decimation = param(pnh_, "state_decimation", 10);
  if (js_decimation < 0 || state_decimation < 0)
    throw NodeSetupError(pnh_.resolveName("joint_states_decimation") + " / state_decimation: expected >= 0 (0 = off)");
  recorder_ = std::make_unique<SnapshotRecorder>(*loop_, static_cast<std::size_t>(js_decimation),
                                                 static_cast<std::size_t>(state_decimation));
  std::vector<PlanQuery*> queries;
  for (auto& r : runtimes_) {
    plan_queries_.push_back(std::make_unique<PlanQuery>(r->follower()));
    queries.push_back(plan_queries_.back().get());
  }
  recorder_->setPlanQueries(queries);
  recorder_->attach(*loop_);

  // 5. ROS interfaces.
  joint_states_ = std::make_unique<JointStatesPublisher>(nh_, descriptions, std::move(torque_sign));
  for (std::size_t i = 0; i < contexts.size(); ++i) contexts[i].plan_query = plan_queries_[i].get();
  for (auto& ctx : contexts) arms_.push_back(std::make_unique<ArmInterface>(nh_, ctx, clock_, iface));

  std::ostringstream s;
  s << "compliant_control_node: " << arms_.size() << " arm(s) (";
  for (std::size_t i = 0; i < arms_.size(); ++i)
    s << (i ? ", " : "") << arms_[i]->name() << ": " << arms_[i]->jointNames().size() << " joints";
  s << "), backend '" << backend_name_ << "', loop " << loop_rate << " Hz, controller configuration " << config_path;
  ROS_INFO("%s", s.str().c_str());
}

CompliantNode::~CompliantNode() { stop(); }

void CompliantNode::start() {
  if (started_) return;
  started_ = true;
  loop_->start();
  if (telemetry_) telemetry_->start();
  publisher_ = std::thread([this] { publisherThread(); });
  for (auto& a : arms_) a->start();
}

void CompliantNode::stop() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  stopping_ = true;
  for (auto& a : arms_) a->shutdown();
  loop_->requestStop();
  loop_->join();
  stop_publisher_ = true;
  if (publisher_.joinable()) publisher_.join();
  if (telemetry_) telemetry_->stop();
  const LoopStats st = loop_->stats();
  ROS_INFO(
      "compliant_control_node: loop ended (%s) after %llu cycles; overruns %llu, compute mean %.1f us / p99 %.1f us / "
      "max %.1f us, wake latency p99 %.1f us, controller faults %llu, snapshots dropped %llu%s%s",
      toString(st.stop_reason), static_cast<unsigned long long>(st.cycles),
      static_cast<unsigned long long>(st.overruns), st.compute.mean * 1e6, st.compute.p99 * 1e6, st.compute.max * 1e6,
      st.wake_latency.p99 * 1e6, static_cast<unsigned long long>(st.controller_faults),
      static_cast<unsigned long long>(recorder_->dropped()),
      st.realtime.notice.empty() ? "" : "; real-time: ", st.realtime.notice.c_str());
}

void CompliantNode::publisherThread() {
  auto& queue = recorder_->queue();
  bool seen_running = false, warned_stop = false;
  while (!stop_publisher_.load()) {
    bool any = false;
    while (LoopSnapshot* s = queue.front()) {
      any = true;
      const ros::Time now = ros::Time::now();
      clock_.observe(s->t, now);
      const ros::Time stamp = clock_.toRos(s->t);
      if (s->for_joint_states) joint_states_->publish(*s, stamp);
      for (std::size_t i = 0; i < arms_.size(); ++i) arms_[i]->onSnapshot(s->arms[i], stamp, s->for_state);
      queue.pop();
    }
    const bool running = loop_->running();
    seen_running = seen_running || running;
    if (seen_running && !running && !warned_stop && !stopping_.load()) {
      warned_stop = true;
      ROS_FATAL("compliant_control_node: the control loop ended (%s); shutting down",
                toString(loop_->stats().stop_reason));
      ros::requestShutdown();
    }
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

}  // namespace compliant::ros_bridge
