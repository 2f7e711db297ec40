#include "compliant_control_ros/arm_interface.hpp"

#include <algorithm>
#include <cmath>

namespace compliant::ros_bridge {

namespace {

bool isRejection(CommandStatus s) {
  return s == CommandStatus::kRejectedNotValidated || s == CommandStatus::kRejectedShape ||
         s == CommandStatus::kRejectedAllInPast || s == CommandStatus::kRejectedInvalid;
}

void toVector(const Eigen::VectorXd& v, std::vector<double>& out) { out.assign(v.data(), v.data() + v.size()); }

void toPoseMsg(const Eigen::Isometry3d& x, geometry_msgs::Pose& m) {
  m.position.x = x.translation().x();
  m.position.y = x.translation().y();
  m.position.z = x.translation().z();
  const Eigen::Quaterniond q(x.linear());
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
}

void toGainMsg(const GainSet& g, compliant_control_ros::GainSet& m) {
  toVector(g.joint_stiffness, m.joint_stiffness);
  toVector(g.joint_damping, m.joint_damping);
  m.task_stiffness.resize(36);
  m.task_damping.resize(36);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      m.task_stiffness[6 * r + c] = g.task_stiffness(r, c);
      m.task_damping[6 * r + c] = g.task_damping(r, c);
    }
  toVector(g.observer_gain, m.observer_gain);
  toVector(g.observer_proportional, m.observer_proportional);
  toVector(g.observer_integral, m.observer_integral);
}

}  // namespace

ArmInterface::ArmInterface(const ros::NodeHandle& node, ArmContext context, const LoopClock& clock,
                           ArmInterfaceOptions options)
    : ctx_(std::move(context)),
      clock_(&clock),
      options_(std::move(options)),
      joints_(ctx_.runtime->jointNames()),
      nh_(node, (ctx_.ns.empty() ? ctx_.name : ctx_.ns) + "/compliant_controller"),
      setpoint_() {
  nh_.setCallbackQueue(&queue_);
  const std::size_t n = joints_.size();
  const FollowerConfig& fc = ctx_.follower_config;
  limits_.lower = fc.lower_limits;
  limits_.upper = fc.upper_limits;
  limits_.continuous = fc.continuous.empty() ? std::vector<bool>(n, false) : fc.continuous;
  limits_.max_velocity = fc.max_velocity;
  setpoint_.positions = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  setpoint_.velocities = setpoint_.positions;

  const GainSet& initial = ctx_.setup->profile(ctx_.initial_profile);
  commanded_gains_ = initial;
  profile_name_ = ctx_.initial_profile;
  latest_ = ArmSnapshot(initial);
  if (ctx_.initial_profile == ctx_.setup->blend_joint_profile) blend_value_ = 0.0;
  if (ctx_.initial_profile == ctx_.setup->blend_task_profile) blend_value_ = 1.0;

  cartesian_ = std::make_unique<CartesianPoseSource>(*ctx_.model, options_.cartesian, options_.loop_period);

  command_sub_ = nh_.subscribe("command", 10, &ArmInterface::onCommand, this);
  setpoint_sub_ = nh_.subscribe("setpoint", 10, &ArmInterface::onSetpoint, this, ros::TransportHints().tcpNoDelay());
  pose_sub_ = nh_.subscribe("target_pose", 10, &ArmInterface::onTargetPose, this, ros::TransportHints().tcpNoDelay());
  state_pub_ = nh_.advertise<ControllerState>("state", 10);
  profile_srv_ = nh_.advertiseService("switch_profile", &ArmInterface::onSwitchProfile, this);
  action_server_ = std::make_unique<ActionServer>(
      nh_, "follow_joint_trajectory", [this](GoalHandle gh) { onGoal(gh); }, [this](GoalHandle gh) { onCancel(gh); },
      false);

  const double blend_shown = std::isnan(blend_value_) ? 0.0 : blend_value_;
  TuningLayout layout = makeTuningLayout(joints_, initial, blend_shown, ctx_.setup->options.ramp_time, limits_);
  reconfigure_ =
      std::make_unique<ReconfigureServer>(nh_, layout.groups, layout.params,
                                          [this](const std::vector<std::string>& changed, ParamValues& values,
                                                 std::string& why) { return applyTuning(changed, values, why); });

  state_msg_.joint_names = joints_;
  state_msg_.base_frame = ctx_.model->baseLink();
  kinematics_ = std::make_unique<KinematicsData>(*ctx_.model);
}

ArmInterface::~ArmInterface() { shutdown(); }

void ArmInterface::start() {
  reconfigure_->start();
  action_server_->start();
  monitor_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / options_.monitor_rate), &ArmInterface::onMonitor, this);
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
  ROS_INFO("[%s] serving %s (%zu joints: %s), initial profile '%s'", ctx_.name.c_str(), nh_.getNamespace().c_str(),
           joints_.size(), joinNames(joints_).c_str(), ctx_.initial_profile.c_str());
}

void ArmInterface::shutdown() {
  if (spinner_) {
    spinner_->stop();
    spinner_.reset();
  }
  monitor_timer_.stop();
  if (has_goal_) {
    Result r;
    r.error_code = Result::INVALID_GOAL;
    r.error_string = "the controller shut down";
    goal_.setAborted(r, r.error_string);
    has_goal_ = false;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Trajectories

double ArmInterface::loopStartTime(const ros::Time& stamp) const {
  if (stamp.isZero() || !clock_->valid()) return 0.0;  // now
  return std::max(clock_->toLoop(stamp), 1e-9);
}

Check ArmInterface::prepareTrajectory(const trajectory_msgs::JointTrajectory& msg, JointTrajectory& out) const {
  Check c = toJointTrajectory(msg, joints_, loopStartTime(msg.header.stamp), options_.allow_partial_joints_goal, out);
  if (!c) return c;
  c = checkLimits(out, joints_, limits_);
  if (!c) return c;
  if (!out.points.empty() && !msg.header.stamp.isZero() && clock_->valid()) {
    const double end = clock_->toLoop(msg.header.stamp) + out.points.back().time_from_start;
    const double now = clock_->latestLoopTime();
    if (end <= now) {
      return Check::fail(Check::kOldTimestamp, "header.stamp " + std::to_string(msg.header.stamp.toSec()) +
                                                   " plus the last point's time lies " + std::to_string(now - end) +
                                                   " s in the past: nothing left to execute");
    }
  }
  return {};
}

void ArmInterface::onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
  JointTrajectory traj;
  const Check c = prepareTrajectory(*msg, traj);
  if (!c) {
    ROS_ERROR("[%s] command rejected: %s; the arm keeps its current motion", ctx_.name.c_str(), c.reason.c_str());
    return;
  }
  stopCartesian(false, "a trajectory on command");  // the trajectory runs once the hand-back is over
  std::uint64_t seq = 0;
  const Validation v = ctx_.runtime->sendTrajectory(traj, &seq);
  if (!v) {
    ROS_ERROR("[%s] command rejected: %s; the arm keeps its current motion", ctx_.name.c_str(), v.reason.c_str());
    return;
  }
  if (has_goal_) cancelGoal("preempted by a trajectory on the command topic");
  ROS_DEBUG("[%s] trajectory %llu accepted (%zu points)", ctx_.name.c_str(), static_cast<unsigned long long>(seq),
            traj.points.size());
}

void ArmInterface::onSetpoint(const trajectory_msgs::JointTrajectoryPoint::ConstPtr& msg) {
  const Check c = toSetpoint(*msg, joints_, limits_, setpoint_);
  if (!c) {
    reportRefused("setpoint", c.reason);
    return;
  }
  stopCartesian(false, "a setpoint");
  if (has_goal_) cancelGoal("preempted by a streamed setpoint");
  ctx_.runtime->sendSetpoint(setpoint_);
}

// ---------------------------------------------------------------------------------------------------------
// Cartesian front-end (target_pose)

void ArmInterface::onTargetPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  Eigen::Isometry3d pose;
  const Check c = toBasePose(*msg, ctx_.model->baseLink(), ctx_.root_frame, ctx_.model->basePoseInRoot(), pose);
  if (!c) {
    reportRefused("target_pose", c.reason);
    return;
  }
  cartesian_->setTarget(pose);
  cartesian_last_msg_ = ros::WallTime::now();
  if (!cartesian_active_) {
    if (has_goal_) cancelGoal("preempted by target_pose");
    ctx_.runtime->setReferenceSource(cartesian_.get());
    cartesian_active_ = true;
    ROS_INFO("[%s] target_pose: Cartesian control started in the loop (poses in %s)", ctx_.name.c_str(),
             ctx_.model->baseLink().c_str());
  }
}

void ArmInterface::reportRefused(const char* input, const std::string& reason) {
  const std::string key = std::string(input) + ": " + reason;
  const ros::WallTime now = ros::WallTime::now();
  if (key == last_refusal_ && (now - last_refusal_time_).toSec() < 1.0) return;
  last_refusal_ = key;
  last_refusal_time_ = now;
  ROS_ERROR("[%s] %s rejected: %s; the arm keeps its current motion", ctx_.name.c_str(), input, reason.c_str());
}

void ArmInterface::stopCartesian(bool timed_out, const char* why) {
  if (!cartesian_active_) return;
  cartesian_active_ = false;
  // Hand back to the follower: a smooth stop from the source's last output, then hold. Commands sent after
  // this wait in their channels until the follower holds (ArmRuntime's reference-source semantics).
  ctx_.runtime->setReferenceSource(nullptr);
  if (timed_out) {
    ROS_INFO("[%s] target_pose: %s for %.2f s; stopping smoothly and holding", ctx_.name.c_str(), why,
             options_.cartesian_timeout);
  } else {
    ROS_INFO("[%s] target_pose: Cartesian control ended by %s", ctx_.name.c_str(), why);
  }
}

// ---------------------------------------------------------------------------------------------------------
// FollowJointTrajectory

void ArmInterface::onGoal(GoalHandle gh) {
  const auto goal = gh.getGoal();
  Result r;
  auto reject = [&](int code, const std::string& why) {
    r.error_code = code;
    r.error_string = why;
    ROS_ERROR("[%s] follow_joint_trajectory goal rejected: %s", ctx_.name.c_str(), why.c_str());
    gh.setRejected(r, why);
  };
  JointTrajectory traj;
  Check c = prepareTrajectory(goal->trajectory, traj);
  if (c) {
    const FollowerConfig& fc = ctx_.follower_config;
    const Eigen::VectorXd none;
    const Tolerances& d = fc.default_tolerances;
    c = toTolerances(goal->path_tolerance, joints_, d.path_position.size() ? d.path_position : none,
                     d.path_velocity.size() ? d.path_velocity : none, "path_tolerance", traj.path_tolerance);
    if (c)
      c = toTolerances(goal->goal_tolerance, joints_, d.goal_position.size() ? d.goal_position : none,
                       d.goal_velocity.size() ? d.goal_velocity : none, "goal_tolerance", traj.goal_tolerance);
    const double gtt = goal->goal_time_tolerance.toSec();
    traj.goal_time_tolerance = gtt > 0.0 ? gtt : -1.0;
  }
  if (!c) {
    reject(c.kind == Check::kInvalidJoints  ? Result::INVALID_JOINTS
           : c.kind == Check::kOldTimestamp ? Result::OLD_HEADER_TIMESTAMP
                                            : Result::INVALID_GOAL,
           c.reason);
    return;
  }
  if (traj.points.empty()) {  // JointTrajectoryController semantics: an empty goal stops the arm
    if (has_goal_) cancelGoal("preempted by an empty goal (stop)");
    stopCartesian(false, "an empty goal");
    ctx_.runtime->requestStop();
    gh.setAccepted();
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "empty trajectory: stopping where the arm is";
    gh.setSucceeded(r, r.error_string);
    return;
  }
  stopCartesian(false, "a follow_joint_trajectory goal");
  std::uint64_t seq = 0;
  const Validation v = ctx_.runtime->sendTrajectory(traj, &seq);
  if (!v) {
    reject(Result::INVALID_GOAL, v.reason);
    return;
  }
  if (has_goal_) cancelGoal("preempted by a newer goal");
  gh.setAccepted();
  goal_ = gh;
  goal_seq_ = seq;
  has_goal_ = true;
  ROS_INFO("[%s] follow_joint_trajectory goal accepted: %zu points over %.3f s (trajectory %llu)", ctx_.name.c_str(),
           traj.points.size(), traj.points.back().time_from_start, static_cast<unsigned long long>(seq));
}

void ArmInterface::onCancel(GoalHandle gh) {
  if (has_goal_ && gh == goal_) {
    ctx_.runtime->requestStop();
    Result r;
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "canceled: stopping where the arm is";
    goal_.setCanceled(r, r.error_string);
    has_goal_ = false;
    ROS_INFO("[%s] follow_joint_trajectory goal canceled; stopping smoothly", ctx_.name.c_str());
  } else {
    gh.setCanceled();
  }
}

void ArmInterface::cancelGoal(const std::string& text) {
  if (!has_goal_) return;
  Result r;
  r.error_code = Result::SUCCESSFUL;
  r.error_string = text;
  goal_.setCanceled(r, text);
  has_goal_ = false;
  ROS_INFO("[%s] follow_joint_trajectory goal %s", ctx_.name.c_str(), text.c_str());
}

void ArmInterface::endGoal(int error_code, const std::string& text, bool succeeded) {
  if (!has_goal_) return;
  Result r;
  r.error_code = error_code;
  r.error_string = text;
  if (succeeded) {
    goal_.setSucceeded(r, text);
    ROS_INFO("[%s] follow_joint_trajectory goal succeeded", ctx_.name.c_str());
  } else {
    goal_.setAborted(r, text);
    ROS_WARN("[%s] follow_joint_trajectory goal aborted (error_code %d): %s", ctx_.name.c_str(), error_code,
             text.c_str());
  }
  has_goal_ = false;
}

// ---------------------------------------------------------------------------------------------------------
// Feedback from the loop

void ArmInterface::onMonitor(const ros::WallTimerEvent&) {
  if (cartesian_active_ && (ros::WallTime::now() - cartesian_last_msg_).toSec() > options_.cartesian_timeout)
    stopCartesian(true, "no target_pose");
  if (ctx_.runtime->pollFeedback(feedback_)) have_feedback_ = true;
  if (!have_feedback_) return;
  const ArmFeedback& fb = feedback_;
  std::string rejection;
  {
    std::lock_guard<std::mutex> lock(shared_mutex_);
    rejection = latest_.last_rejection;
  }

  if (fb.stream_stale && !reported_stale_) {
    ROS_WARN("[%s] setpoint stream stopped (no setpoint for more than %.3f s): the arm stops smoothly and holds",
             ctx_.name.c_str(), ctx_.follower_config.stream_timeout);
  }
  reported_stale_ = fb.stream_stale;
  if (fb.commands_rejected > reported_rejections_) {
    ROS_ERROR("[%s] the loop refused a command (%s%s%s); the arm keeps its current motion", ctx_.name.c_str(),
              toString(fb.last_motion_status), rejection.empty() ? "" : ": ", rejection.c_str());
    reported_rejections_ = fb.commands_rejected;
  }
  if (fb.controller_faults > reported_faults_) {
    ROS_ERROR("[%s] controller fault (%s): safe command g(q) - D*dq this cycle, %llu faults so far", ctx_.name.c_str(),
              toString(fb.control_status), static_cast<unsigned long long>(fb.controller_faults));
    reported_faults_ = fb.controller_faults;
  }

  if (!has_goal_) return;
  if (fb.goal.trajectory_id == goal_seq_) {
    switch (fb.goal.state) {
      case GoalState::kSucceeded:
        endGoal(Result::SUCCESSFUL, "", true);
        return;
      case GoalState::kAborted: {
        const bool path = fb.goal.fault == GoalFault::kPathPosition || fb.goal.fault == GoalFault::kPathVelocity;
        const bool goal = fb.goal.fault == GoalFault::kGoalTolerance || fb.goal.fault == GoalFault::kGoalTimeExceeded;
        endGoal(path   ? Result::PATH_TOLERANCE_VIOLATED
                : goal ? Result::GOAL_TOLERANCE_VIOLATED
                       : Result::INVALID_GOAL,
                fb.goal.reason, false);
        return;
      }
      case GoalState::kPreempted:
        cancelGoal(std::string("preempted in the loop") + (fb.goal.reason[0] ? ": " : "") + fb.goal.reason);
        return;
      default:
        break;
    }
  } else if (fb.trajectory_seq == goal_seq_ && isRejection(fb.last_motion_status)) {
    endGoal(fb.last_motion_status == CommandStatus::kRejectedAllInPast ? Result::OLD_HEADER_TIMESTAMP
                                                                       : Result::INVALID_GOAL,
            std::string("refused by the follower (") + toString(fb.last_motion_status) + ")" +
                (rejection.empty() ? "" : ": " + rejection),
            false);
    return;
  } else if (fb.trajectory_seq > goal_seq_ || fb.stop_seq > goal_seq_) {
    cancelGoal("replaced by a newer command");
    return;
  }

  // Action feedback from the latest snapshot.
  control_msgs::FollowJointTrajectoryFeedback f;
  {
    std::lock_guard<std::mutex> lock(shared_mutex_);
    if (!have_snapshot_) return;
    f.header.stamp = latest_stamp_;
    f.joint_names = joints_;
    toVector(latest_.q_d, f.desired.positions);
    toVector(latest_.dq_d, f.desired.velocities);
    toVector(latest_.ddq_d, f.desired.accelerations);
    toVector(latest_.q, f.actual.positions);
    toVector(latest_.dq, f.actual.velocities);
    toVector(latest_.q_d - latest_.q, f.error.positions);
    toVector(latest_.dq_d - latest_.dq, f.error.velocities);
  }
  goal_.publishFeedback(f);
}

void ArmInterface::onSnapshot(const ArmSnapshot& a, const ros::Time& stamp, bool publish_state) {
  std::string profile;
  double blend = 0.0;
  {
    std::lock_guard<std::mutex> lock(shared_mutex_);
    latest_ = a;  // same shapes after the first time
    latest_stamp_ = stamp;
    have_snapshot_ = true;
    profile = profile_name_;
    blend = blend_value_;
  }
  if (!publish_state || state_pub_.getNumSubscribers() == 0) return;
  ControllerState& m = state_msg_;
  m.header.stamp = stamp;
  toVector(a.q_d, m.desired.positions);
  toVector(a.dq_d, m.desired.velocities);
  toVector(a.ddq_d, m.desired.accelerations);
  toVector(a.q, m.actual.positions);
  toVector(a.dq, m.actual.velocities);
  toVector(ctx_.setup->options.torque_sensor_sign * a.tau_J, m.actual.effort);
  toVector(a.q_d - a.q, m.error.positions);
  toVector(a.dq_d - a.dq, m.error.velocities);
  toVector(a.tau, m.effort_command);
  toVector(a.tau_q, m.effort_joint);
  toVector(a.tau_x, m.effort_task);
  toVector(a.tau_f, m.effort_friction);
  kinematics_->compute(a.q, KinematicsData::kPose);
  toPoseMsg(kinematics_->tipPose(), m.tool_pose);
  kinematics_->compute(a.q_d, KinematicsData::kPose);
  toPoseMsg(kinematics_->tipPose(), m.tool_pose_desired);
  m.cycle = a.status.cycle;
  m.loop_time = a.status.t;
  m.mode = a.status.reference_source_active ? "cartesian"
           : a.status.handing_back          ? "stopping"
                                            : toString(a.status.mode);
  m.goal_state = toString(a.status.goal.state);
  m.goal_reason = a.status.goal.reason;
  m.stream_stale = a.status.stream_stale;
  m.control_status = toString(a.control_status);
  m.controller_faults = a.status.controller_faults;
  m.commands_rejected = a.status.commands_rejected;
  m.last_rejection = a.last_rejection;
  m.profile = profile;
  m.blend = blend;
  m.gains_ramping = a.gains_ramping;
  toGainMsg(a.gains_target, m.gains_target);
  toGainMsg(a.gains_active, m.gains_active);
  state_pub_.publish(m);
}

// ---------------------------------------------------------------------------------------------------------
// Gains: profiles and dynamic_reconfigure

bool ArmInterface::onSwitchProfile(SwitchProfile::Request& req, SwitchProfile::Response& res) {
  const auto it = ctx_.setup->profiles.find(req.profile);
  if (it == ctx_.setup->profiles.end()) {
    std::string known;
    for (const auto& kv : ctx_.setup->profiles) known += (known.empty() ? "" : ", ") + kv.first;
    res.success = false;
    res.message = "unknown profile '" + req.profile + "'; this arm's profiles are " + known;
    ROS_ERROR("[%s] switch_profile: %s", ctx_.name.c_str(), res.message.c_str());
    return true;
  }
  if (!std::isfinite(req.ramp_time)) {
    res.success = false;
    res.message = "ramp_time is not finite";
    ROS_ERROR("[%s] switch_profile: %s", ctx_.name.c_str(), res.message.c_str());
    return true;
  }
  const double ramp = req.ramp_time < 0.0 ? -1.0 : req.ramp_time;
  ctx_.runtime->sendGains(it->second, ramp);
  commanded_gains_ = it->second;
  double blend = std::numeric_limits<double>::quiet_NaN();
  if (req.profile == ctx_.setup->blend_joint_profile) blend = 0.0;
  if (req.profile == ctx_.setup->blend_task_profile) blend = 1.0;
  {
    std::lock_guard<std::mutex> lock(shared_mutex_);
    profile_name_ = req.profile;
    blend_value_ = blend;
  }
  ParamValues v;
  gainsToValues(it->second, joints_, v);
  if (!std::isnan(blend)) v["blend"] = blend;
  reconfigure_->setValues(v);
  const double shown = ramp < 0.0 ? ctx_.setup->options.ramp_time : ramp;
  res.success = true;
  res.message = "ramping to profile '" + req.profile + "' over " + std::to_string(shown) + " s";
  ROS_INFO("[%s] switch_profile: %s", ctx_.name.c_str(), res.message.c_str());
  return true;
}

bool ArmInterface::applyTuning(const std::vector<std::string>& changed, ParamValues& values, std::string& why) {
  (void)why;
  valuesToLimits(values, joints_, limits_);
  const double ramp = values["ramp_time"];
  const bool blend_changed = std::find(changed.begin(), changed.end(), "blend") != changed.end();
  const bool gains_changed = touchesGains(changed);
  const ParamValues requested = values;
  std::string profile;
  double blend = std::numeric_limits<double>::quiet_NaN();
  if (blend_changed) {
    blend = values["blend"];
    ctx_.runtime->sendBlend(blend, ramp);
    interpolate(ctx_.setup->profile(ctx_.setup->blend_joint_profile),
                ctx_.setup->profile(ctx_.setup->blend_task_profile), blend, commanded_gains_);
    gainsToValues(commanded_gains_, joints_, values);  // show the gains the blend leads to
    profile = "blend";
  }
  if (gains_changed) {
    GainSet g = commanded_gains_;
    ParamValues only_requested;
    for (const auto& name : changed) only_requested[name] = requested.at(name);
    valuesToGains(blend_changed ? only_requested : values, joints_, g);
    ctx_.runtime->sendGains(g, ramp);
    commanded_gains_ = g;
    gainsToValues(g, joints_, values);
    profile = "custom";
    blend = std::numeric_limits<double>::quiet_NaN();
  }
  if (blend_changed || gains_changed) {
    std::lock_guard<std::mutex> lock(shared_mutex_);
    profile_name_ = profile;
    blend_value_ = blend;
  }
  std::string list;
  for (const auto& c : changed) list += (list.empty() ? "" : ", ") + c + " = " + std::to_string(values[c]);
  ROS_INFO("[%s] dynamic_reconfigure: %s%s", ctx_.name.c_str(), list.c_str(),
           (blend_changed || gains_changed) ? (" (ramp " + std::to_string(ramp) + " s)").c_str() : "");
  return true;
}

}  // namespace compliant::ros_bridge
