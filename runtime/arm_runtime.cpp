// ArmRuntime: construction and the cycle (begin, step, finishCycle). The channels, the reference source's
// hand-back, collision ownership and the initial-state rule each live in a file of their own (arm_*.cpp).
#include "compliant/runtime/arm_runtime.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "compliant/runtime/realtime.hpp"

namespace compliant {

FollowerConfig followerConfigFor(const RobotModel& model, std::size_t max_points, double max_acceleration,
                                 double default_velocity) {
  const auto n = static_cast<Eigen::Index>(model.dof());
  FollowerConfig c;
  c.joint_names = model.jointNames();
  c.lower_limits = model.lowerLimits();
  c.upper_limits = model.upperLimits();
  c.max_velocity = model.velocityLimits();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(c.max_velocity[j] > 0.0) || !std::isfinite(c.max_velocity[j])) c.max_velocity[j] = default_velocity;
  }
  c.max_acceleration = Eigen::VectorXd::Constant(n, max_acceleration);
  c.continuous.resize(model.dof());
  for (std::size_t j = 0; j < model.dof(); ++j) {
    c.continuous[j] = model.isContinuous(j);
    if (c.continuous[j]) {  // the follower ignores their limits; keep them finite and harmless
      c.lower_limits[static_cast<Eigen::Index>(j)] = -std::numeric_limits<double>::infinity();
      c.upper_limits[static_cast<Eigen::Index>(j)] = std::numeric_limits<double>::infinity();
    }
  }
  c.max_points = max_points;
  // A robot's trajectories are checked against its limits (the JTC rejects; kTimeScale is the MoveIt-like
  // alternative a caller may choose).
  c.segment_limits = SegmentLimitPolicy::kReject;
  return c;
}

namespace {
FollowerConfig checkedConfig(FollowerConfig config, const CompliantController& controller, const std::string& name) {
  const auto& joints = controller.model().jointNames();
  if (config.joint_names != joints) {
    std::string expected, got;
    for (const auto& j : joints) expected += (expected.empty() ? "" : ", ") + j;
    for (const auto& j : config.joint_names) got += (got.empty() ? "" : ", ") + j;
    throw RuntimeError("ArmRuntime '" + name + "': follower joints must be the controller's: expected [" + expected +
                       "], got [" + got + "]");
  }
  return config;
}

// The feedback's shape: external_torque sized once, so that the loop's copies never allocate.
ArmFeedback sizedFeedback(const CompliantController& controller) {
  ArmFeedback f;
  f.collision_monitoring = controller.collisionMonitor() != nullptr;
  f.external_torque = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(controller.model().dof()));
  return f;
}
}  // namespace

ArmRuntime::ArmRuntime(std::string name, CompliantController& controller, FollowerConfig follower_config,
                       ArmRuntimeOptions options)
    : name_(std::move(name)),
      initial_tolerance_(options.initial_position_tolerance >= 0.0 && std::isfinite(options.initial_position_tolerance)
                             ? options.initial_position_tolerance
                             : throw RuntimeError("ArmRuntime '" + name_ +
                                                  "': initial_position_tolerance: expected a finite value >= 0, got " +
                                                  std::to_string(options.initial_position_tolerance))),
      controller_(&controller),
      follower_(checkedConfig(std::move(follower_config), controller, name_)),
      pool_(options.trajectory_buffers < 2
                ? throw RuntimeError("ArmRuntime '" + name_ + "': trajectory_buffers: expected >= 2, got " +
                                     std::to_string(options.trajectory_buffers))
                : options.trajectory_buffers,
            follower_.makeBuffer()),
      setpoint_(SetpointCommand{0, follower_.makeSetpoint()}),
      gains_(GainCommand{0, controller.activeGains(), -1.0}),
      blend_(BlendCommand{}),
      feedback_(sizedFeedback(controller)),
      source_cmd_(ReferenceSourceCommand{}),
      collision_reset_(CollisionResetCommand{}),
      contact_scale_(ContactScaleCommand{}),
      desired_(follower_.makeDesired()),
      status_(sizedFeedback(controller)),
      hand_back_(follower_.numJoints()),
      collision_takes_arm_(options.collision_takes_arm) {}

// ---- Real-time side: the cycle ----

bool ArmRuntime::begin(const JointState& state, double t) {
  if (!initialPositionAcceptable(state.q, refusal_, sizeof refusal_)) return false;
  follower_.reset(state.q, t);
  follower_.sample(t, desired_);
  handing_back_ = false;
  if (source_ != nullptr) {  // a source adopted in an earlier run starts again from the held position
    source_->begin(t, state, desired_);
    source_t_ = t;
  }
  controller_->start(state);
  return true;
}

GoalResult ArmFeedback::resultOf(std::uint64_t id) const {
  if (id != 0 && goal.trajectory_id == id) return goal;
  if (const GoalResult* e = ended_goals.find(id)) return *e;
  GoalResult r;
  r.trajectory_id = id;
  if (id != 0 && id == queued_trajectory_id) {
    r.state = GoalState::kActive;
    std::snprintf(r.reason, sizeof r.reason, "queued behind trajectory %llu",
                  static_cast<unsigned long long>(goal.trajectory_id));
  }
  return r;
}

void ArmRuntime::holdWithFollower(const Eigen::VectorXd& q, double t) {
  follower_.reset(q, t);
  handing_back_ = false;
}

const ControlOutput& ArmRuntime::step(const JointState& state, double t, double dt) {
  adoptSource(state, t);
  applyCommands(state, t);
  updateDesired(state, t);
  const std::int64_t t0 = monotonicNanos();
  const ControlOutput& out = controller_->update(state, desired_, dt);
  controller_seconds_ = static_cast<double>(monotonicNanos() - t0) * 1e-9;
  trackCollision(state, t, out);
  return out;
}

void ArmRuntime::applyCommands(const JointState& state, double t) {
  // While a reference source drives the arm or the hand-back stop runs, trajectories and setpoints wait
  // in their channels (not taken).
  const bool motion_waits = source_ != nullptr || handing_back_;
  PendingCommand pending[kCommandKinds];
  const int count = takePending(motion_waits, pending);
  for (int i = 0; i < count; ++i) {
    switch (pending[i].kind) {
      case CommandKind::kTrajectory:
        if (!refuseMotionWhileCollided("trajectory")) noteMotion(follower_.setTrajectory(pool_.ready(held_), t));
        status_.trajectory_seq = pending[i].seq;
        break;
      case CommandKind::kSetpoint:
        if (!refuseMotionWhileCollided("setpoint")) noteMotion(follower_.setSetpoint(setpoint_.current().setpoint, t));
        status_.setpoint_seq = pending[i].seq;
        break;
      case CommandKind::kStop:
        if (source_ != nullptr) {
          handBack(state, t);  // a stop ends the source's control
        } else if (!handing_back_) {
          follower_.stop(t);
        }
        status_.stop_seq = pending[i].seq;
        break;
      case CommandKind::kGains:
        if (!controller_->setGains(gains_.current().gains, gains_.current().ramp_time)) {
          ++status_.commands_rejected;  // the gains in force stay; lastRejection() says why (never "")
          runtime_refused_ = true;
          std::snprintf(motion_refusal_, sizeof motion_refusal_, "gains refused: %.*s",
                        static_cast<int>(sizeof motion_refusal_ - 16), controller_->lastGainRefusal().reason);
        }
        status_.gains_seq = pending[i].seq;
        break;
      case CommandKind::kBlend:
        if (!controller_->setBlend(blend_.current().blend, blend_.current().ramp_time)) ++status_.commands_rejected;
        status_.blend_seq = pending[i].seq;
        break;
      case CommandKind::kCollisionReset:
        applyCollisionReset(state, t, collision_reset_.current().ramp_time);
        status_.collision_reset_seq = pending[i].seq;
        break;
      case CommandKind::kContactScale:
        if (controller_->setContactScale(contact_scale_.current().scale)) {
          status_.contact_scale = contact_scale_.current().scale;
        } else {
          ++status_.commands_rejected;
        }
        status_.contact_scale_seq = pending[i].seq;
        break;
    }
  }
}

void ArmRuntime::updateDesired(const JointState& state, double t) {
  if (source_ != nullptr) {
    source_->reference(t, state, desired_);
    source_t_ = t;
  } else if (handing_back_) {
    if (sampleHandBack(t)) {  // at rest: the follower holds here; waiting commands apply from the next cycle
      holdWithFollower(desired_.q, t);
      follower_.sample(t, desired_);
    }
  } else {
    follower_.sample(t, desired_);
    follower_.check(state.q, state.dq, t);
  }
}

void ArmRuntime::noteMotion(CommandStatus s) {
  status_.last_motion_status = s;
  runtime_refused_ = false;
  if (isRejection(s)) ++status_.commands_rejected;
}

void ArmRuntime::finishCycle(std::uint64_t cycle, double t) {
  status_.cycle = cycle;
  status_.t = t;
  status_.mode = handing_back_ ? FollowerMode::kStopping : follower_.mode();
  status_.reference_source_active = source_ != nullptr;
  status_.handing_back = handing_back_;
  status_.goal = goalResult();
  status_.ended_goals = follower_.endedGoals();
  status_.ended_goals.amendFrom(collision_ends_);
  status_.queued_trajectory_id = follower_.queuedTrajectoryId();
  status_.stream_stale = follower_.streamStale();
  const ControlOutput& out = controller_->lastOutput();
  status_.control_status = out.status;
  status_.controller_faults = controller_->faultCount();
  if (status_.collision_monitoring) {
    status_.collision = out.collision;
    status_.collision_reacting = out.collision_reacting;
    status_.collision_event = out.collision_event;
    if (out.external_torque.size() == status_.external_torque.size()) status_.external_torque = out.external_torque;
    status_.external_wrench = out.external_wrench;
  }
  feedback_.publish(status_);
}

}  // namespace compliant
