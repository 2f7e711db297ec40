// TrajectoryFollower's goal bookkeeping: how the running and the queued trajectory end when something
// replaces, stops or aborts them, each verdict kept under its own id (GoalHistory), and resultOf(id) that reads
// them. Real-time safe: fixed buffers, vsnprintf into them, no allocation.
#include <cstdarg>
#include <cstdio>

#include "compliant/trajectory/trajectory_follower.hpp"

namespace compliant {

void TrajectoryFollower::preemptActive(const char* fmt, ...) {
  if (result_.state != GoalState::kActive) return;
  char why[sizeof(result_.reason)];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(why, sizeof(why), fmt, args);
  va_end(args);
  preemptGoal(result_, GoalFault::kStopped, why);
  ended_.record(result_);
}

void TrajectoryFollower::discardQueued(const char* fmt, ...) {
  if (!has_pending_) return;
  has_pending_ = false;
  GoalResult r;
  r.state = GoalState::kPreempted;
  r.fault = GoalFault::kStopped;
  r.trajectory_id = pending_.id;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(r.reason, sizeof(r.reason), fmt, args);
  va_end(args);
  ended_.record(r);
}

// The running trajectory's path abort stops the arm, so the queued one will never run: it ends aborted with
// the same fault (joint, error, bound), its reason naming the trajectory whose abort stopped it.
void TrajectoryFollower::abortQueued() {
  if (!has_pending_) return;
  has_pending_ = false;
  GoalResult r = result_;
  r.trajectory_id = pending_.id;
  const int n = std::snprintf(r.reason, sizeof(r.reason),
                              "aborted before its start (the running trajectory %llu aborted, the arm stopped): ",
                              static_cast<unsigned long long>(result_.trajectory_id));
  // Then the running one's reason, cut to what fits.
  for (std::size_t i = n > 0 ? static_cast<std::size_t>(n) : 0, k = 0; i + 1 < sizeof(r.reason); ++i, ++k) {
    r.reason[i] = result_.reason[k];
    if (r.reason[i] == '\0') break;
  }
  r.reason[sizeof(r.reason) - 1] = '\0';
  ended_.record(r);
}

void TrajectoryFollower::endUnrun(std::uint64_t id, const char* why) {
  GoalResult r;
  r.state = GoalState::kPreempted;
  r.fault = GoalFault::kStopped;
  r.trajectory_id = id;
  std::snprintf(r.reason, sizeof(r.reason), "%s", why);
  ended_.record(r);
}

GoalResult TrajectoryFollower::resultOf(std::uint64_t id) const {
  if (id != 0 && result_.trajectory_id == id) return result_;
  GoalResult r;
  r.trajectory_id = id;
  if (id != 0 && has_pending_ && pending_.id == id) {
    r.state = GoalState::kActive;
    std::snprintf(r.reason, sizeof(r.reason), "queued: starts at t = %.3f s", pending_.start_time);
    return r;
  }
  if (const GoalResult* e = ended_.find(id)) return *e;
  return r;  // kIdle: not known (never sent, or ended too long ago)
}

}  // namespace compliant
