// ArmRuntime's command channels: the non-real-time senders and, on the loop side, taking what arrived in
// sequence order. The channels and their semantics are listed in arm_runtime.hpp.
#include <cmath>
#include <string>
#include <utility>

#include "compliant/runtime/arm_runtime.hpp"

namespace compliant {

namespace {
// The one idiom of every latest-value channel: fill the producer's draft, stamp it with the arm's next
// sequence number, publish it. The number is read before publish(): afterwards the slot may be the loop's.
template <typename Command, typename Fill>
std::uint64_t publishStamped(LatestValue<Command>& channel, std::atomic<std::uint64_t>& next_seq, Fill&& fill) {
  Command& draft = channel.draft();
  std::forward<Fill>(fill)(draft);
  draft.seq = next_seq.fetch_add(1, std::memory_order_relaxed);
  const std::uint64_t seq = draft.seq;
  channel.publish();
  return seq;
}

// A validated command that was sent: `seq_out` receives its number.
Validation sent(std::uint64_t seq, std::uint64_t* seq_out) {
  if (seq_out != nullptr) *seq_out = seq;
  return {};
}

// A command refused when sent: "arm 'NAME': WHAT refused: WHY".
Validation refused(const std::string& arm, const char* what, const std::string& why) {
  Validation v;
  v.ok = false;
  v.reason = "arm '" + arm + "': " + what + " refused: " + why;
  return v;
}
constexpr const char* kMonitoringOff = "collision monitoring is off (collision.enabled: false)";
}  // namespace

// ---- Non-real-time side ----

Validation ArmRuntime::sendTrajectory(const JointTrajectory& trajectory, std::uint64_t* seq_out) {
  // A queue of buffers, not a mailbox: acquire one, fill it, submit it under the next sequence number.
  int index = spare_ != TrajectoryPool::kNone ? spare_ : pool_.acquire();
  spare_ = TrajectoryPool::kNone;
  if (index == TrajectoryPool::kNone) {
    Validation v;
    v.ok = false;
    v.reason = "arm '" + name_ + "': all " + std::to_string(pool_.size()) +
               " trajectory buffers are in flight; the loop has not consumed the earlier trajectories";
    return v;
  }
  Validation v = follower_.prepare(trajectory, pool_.buffer(index));
  if (!v) {
    spare_ = index;  // keep it for the next attempt: only the loop may push to the free queue
    return v;
  }
  const std::uint64_t seq = next_seq_.fetch_add(1, std::memory_order_relaxed);
  pool_.buffer(index).id = seq;  // JointTrajectory carries no id: GoalResult::trajectory_id reports this one
  pool_.submit(index, seq);
  if (seq_out != nullptr) *seq_out = seq;
  return v;
}

std::uint64_t ArmRuntime::sendSetpoint(const StreamSetpoint& setpoint) {
  const auto n = static_cast<Eigen::Index>(dof());
  if (setpoint.positions.size() != n || (setpoint.has_velocities && setpoint.velocities.size() != n)) {
    throw RuntimeError("arm '" + name_ + "': setpoint: expected " + std::to_string(n) + " positions" +
                       (setpoint.has_velocities ? " and velocities" : "") + ", got " +
                       std::to_string(setpoint.positions.size()) + " and " +
                       std::to_string(setpoint.velocities.size()));
  }
  return publishStamped(setpoint_, next_seq_, [&](SetpointCommand& c) {
    c.setpoint.positions = setpoint.positions;  // same size as the slot's: no reallocation
    c.setpoint.has_velocities = setpoint.has_velocities;
    if (setpoint.has_velocities) c.setpoint.velocities = setpoint.velocities;
    c.setpoint.time_from_start = setpoint.time_from_start;
  });
}

Validation ArmRuntime::sendGains(const GainSet& gains, double ramp_time, std::uint64_t* seq_out) {
  // The controller's own rules (gains.hpp), here so that a client hears why at once and the loop never takes a
  // set it would refuse; the controller checks again when the set arrives (a set built in the loop, a blend).
  const GainCheck check = checkGains(gains, static_cast<Eigen::Index>(dof()));
  if (!check) return refused(name_, "gains", check.reason);
  if (!std::isfinite(ramp_time)) {
    return refused(
        name_, "gains",
        "ramp_time: expected a finite value [s] (< 0: the controller's default), got " + std::to_string(ramp_time));
  }
  return sent(publishStamped(gains_, next_seq_,
                             [&](GainCommand& c) {
                               c.gains = gains;  // the controller's shape, checked: no reallocation of the slot
                               c.ramp_time = ramp_time;
                             }),
              seq_out);
}

std::uint64_t ArmRuntime::sendGains(const GainSet& gains, double ramp_time) {
  const GainSet& shape = controller_->activeGains();
  if (gains.dof() != shape.dof() || !gains.sameShape(shape)) {
    throw RuntimeError("arm '" + name_ + "': gains: expected every per-joint gain with " + std::to_string(shape.dof()) +
                       " entries, got joint_stiffness with " + std::to_string(gains.dof()) +
                       " (or another field of a different size)");
  }
  std::uint64_t seq = 0;
  const Validation v = sendGains(gains, ramp_time, &seq);
  if (!v) throw RuntimeError(v.reason);
  return seq;
}

std::uint64_t ArmRuntime::sendBlend(double blend, double ramp_time) {
  return publishStamped(blend_, next_seq_, [&](BlendCommand& c) {
    c.blend = blend;
    c.ramp_time = ramp_time;
  });
}

std::uint64_t ArmRuntime::requestStop() {
  // A request, not a value: the latest number is all the loop needs.
  const std::uint64_t seq = next_seq_.fetch_add(1, std::memory_order_relaxed);
  stop_seq_.store(seq, std::memory_order_release);
  return seq;
}

std::uint64_t ArmRuntime::setReferenceSource(ReferenceSource* source) {
  return publishStamped(source_cmd_, next_seq_, [&](ReferenceSourceCommand& c) { c.source = source; });
}

Validation ArmRuntime::sendCollisionReset(double ramp_time, std::uint64_t* seq_out) {
  if (!collisionMonitoring()) return refused(name_, "collision reset", kMonitoringOff);
  if (!std::isfinite(ramp_time)) {
    return refused(
        name_, "collision reset",
        "ramp_time: expected a finite value [s] (< 0: the controller's default), got " + std::to_string(ramp_time));
  }
  return sent(publishStamped(collision_reset_, next_seq_, [&](CollisionResetCommand& c) { c.ramp_time = ramp_time; }),
              seq_out);
}

Validation ArmRuntime::sendContactScale(double scale, std::uint64_t* seq_out) {
  if (!collisionMonitoring()) return refused(name_, "contact scale", kMonitoringOff);
  if (!(scale > 0.0)) {  // NaN fails too; +inf is allowed (detection off)
    return refused(name_, "contact scale",
                   "expected a value in (0, inf] (inf: detection off), got " + std::to_string(scale));
  }
  return sent(publishStamped(contact_scale_, next_seq_, [&](ContactScaleCommand& c) { c.scale = scale; }), seq_out);
}

bool ArmRuntime::pollFeedback(ArmFeedback& out) {
  const bool fresh = feedback_.fetch();
  out = feedback_.current();
  return fresh;
}

// ---- Real-time side ----

int ArmRuntime::takePending(bool motion_waits, PendingCommand (&out)[kCommandKinds]) {
  if (held_ != TrajectoryPool::kNone) {  // last cycle's buffer: the follower holds its own copy
    pool_.release(held_);
    held_ = TrajectoryPool::kNone;
  }
  // Newest ready trajectory; older ones taken in the same cycle are superseded (a newer command discards
  // them in the follower anyway) and go straight back.
  for (int index = motion_waits ? TrajectoryPool::kNone : pool_.takeReady(); index != TrajectoryPool::kNone;
       index = pool_.takeReady()) {
    if (held_ != TrajectoryPool::kNone) {
      follower_.endUnrun(pool_.sequence(held_), "preempted: superseded by a newer trajectory in the same cycle");
      pool_.release(held_);
      ++status_.trajectories_superseded;
    }
    held_ = index;
  }
  int count = 0;
  if (held_ != TrajectoryPool::kNone) out[count++] = {pool_.sequence(held_), CommandKind::kTrajectory};
  if (!motion_waits && setpoint_.fetch()) out[count++] = {setpoint_.current().seq, CommandKind::kSetpoint};
  const std::uint64_t stop_seq = stop_seq_.load(std::memory_order_acquire);
  if (stop_seq != status_.stop_seq) out[count++] = {stop_seq, CommandKind::kStop};
  if (gains_.fetch()) out[count++] = {gains_.current().seq, CommandKind::kGains};
  if (blend_.fetch()) out[count++] = {blend_.current().seq, CommandKind::kBlend};
  if (collision_reset_.fetch()) out[count++] = {collision_reset_.current().seq, CommandKind::kCollisionReset};
  if (contact_scale_.fetch()) out[count++] = {contact_scale_.current().seq, CommandKind::kContactScale};
  for (int i = 1; i < count; ++i) {  // insertion sort by sequence number, at most kCommandKinds entries
    for (int j = i; j > 0 && out[j].seq < out[j - 1].seq; --j) std::swap(out[j], out[j - 1]);
  }
  return count;
}

}  // namespace compliant
