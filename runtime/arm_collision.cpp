// ArmRuntime's collision ownership: while the controller has an event latched with reaction stop or float,
// the reaction owns the arm — the running goal is aborted, the follower stops, a reference source is
// detached and motion commands are refused — until a collision reset hands the arm back. Semantics in
// arm_runtime.hpp, "Collision". Loop thread only: reasons go into fixed buffers (snprintf, no allocation).
#include <cstdio>

#include "compliant/runtime/arm_runtime.hpp"

namespace compliant {

void ArmRuntime::trackCollision(const JointState& state, double t, const ControlOutput& out) {
  // The collision's abort is reported until the follower runs a goal of its own again.
  const std::uint64_t id = follower_.result().trajectory_id;
  if (collision_goal_.trajectory_id != 0 && id != 0 && id != collision_goal_.trajectory_id)
    collision_goal_ = GoalResult{};
  if (out.collision && !collision_latched_) {
    collision_latched_ = true;
    ++status_.collisions;
    status_.collision_loop_time = t;
    if (collision_takes_arm_ && controller_->options().collision.reaction != CollisionReaction::kIgnore)
      onCollision(state, t, out.collision_event);
  }
}

void ArmRuntime::onCollision(const JointState& state, double t, const CollisionEvent& e) {
  collision_held_ = true;
  if (source_ != nullptr || handing_back_) {
    source_ = nullptr;  // the source is no longer called; what it drove stops where the arm is
    holdWithFollower(state.q, t);
    return;
  }
  const GoalResult& r = follower_.result();
  const bool active = r.state == GoalState::kActive;
  const std::uint64_t queued = follower_.queuedTrajectoryId();
  // The stop discards a queued trajectory and preempts the running goal; both are reported as the aborts
  // they are (under their own ids), with a reason that names the event.
  if (follower_.mode() != FollowerMode::kHold || active) follower_.stop(t);
  char joint[32] = "";
  if (e.joint >= 0) std::snprintf(joint, sizeof joint, " %d", e.joint);
  char event[128];
  std::snprintf(event, sizeof event, "collision detected (%s%s, magnitude %.3g > threshold %.3g at t = %.3f s)",
                toString(e.kind), joint, e.magnitude, e.threshold, t);
  const char* reaction = toString(controller_->options().collision.reaction);
  if (queued != 0) {
    GoalResult q;
    q.state = GoalState::kAborted;
    q.fault = GoalFault::kStopped;
    q.trajectory_id = queued;
    q.joint = e.joint;
    q.error = e.magnitude;
    q.tolerance = e.threshold;
    std::snprintf(q.reason, sizeof q.reason, "aborted before its start: %s; reaction %s", event, reaction);
    collision_ends_.record(q);
  }
  if (!active) return;
  collision_goal_ = follower_.result();  // preempted by the stop: reported as the abort it is
  collision_goal_.state = GoalState::kAborted;
  collision_goal_.fault = GoalFault::kStopped;
  collision_goal_.joint = e.joint;
  collision_goal_.error = e.magnitude;
  collision_goal_.tolerance = e.threshold;
  std::snprintf(collision_goal_.reason, sizeof collision_goal_.reason, "aborted: %s; reaction %s", event, reaction);
  collision_ends_.record(collision_goal_);
  status_.collision_aborted_id = collision_goal_.trajectory_id;
}

bool ArmRuntime::refuseMotionWhileCollided(const char* what) {
  if (!collision_held_) return false;
  status_.last_motion_status = CommandStatus::kRejectedInvalid;
  ++status_.commands_rejected;
  runtime_refused_ = true;
  const CollisionEvent& e = controller_->lastOutput().collision_event;
  std::snprintf(motion_refusal_, sizeof motion_refusal_,
                "%s refused: a collision is latched (%s, magnitude %.3g > threshold %.3g at t = %.3f s); reset the "
                "collision first",
                what, toString(e.kind), e.magnitude, e.threshold, status_.collision_loop_time);
  return true;
}

void ArmRuntime::applyCollisionReset(const JointState& state, double t, double ramp_time) {
  if (!controller_->resetCollision(ramp_time)) {
    ++status_.commands_rejected;  // monitoring off: refused when sent, so this does not happen
    return;
  }
  // The law fades back in towards the arm's position (the reaction held or let it move), not towards
  // wherever the stop left the desired state.
  if (collision_held_ && source_ == nullptr && !handing_back_) holdWithFollower(state.q, t);
  collision_latched_ = collision_held_ = false;
}

const GoalResult& ArmRuntime::goalResult() const {
  const GoalResult& r = follower_.result();
  // Until the follower reports a later goal (step() then drops the override); also while it holds with an
  // idle result (after the reset).
  if (collision_goal_.trajectory_id != 0 &&
      (r.trajectory_id == collision_goal_.trajectory_id || r.state == GoalState::kIdle))
    return collision_goal_;
  return r;
}

}  // namespace compliant
