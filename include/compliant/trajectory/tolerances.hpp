// Tolerances of a trajectory and the checks against them, as the JTC's tolerances.h: the per-joint
// bounds, the goal state / result a follower reports, the path and goal checks, and the formatting of
// the result's reason. TrajectoryFollower::check() decides when each applies (path while the points
// run, goal after the last) and what follows (a stop on a path violation).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace compliant {

// Path and goal tolerances for one trajectory, per joint in follower order. A value of 0 means "not
// checked" for that joint and quantity.
struct Tolerances {
  Eigen::VectorXd path_position;  // (n) [rad or m]   |q − q*| allowed while the trajectory runs
  Eigen::VectorXd path_velocity;  // (n) [rad/s or m/s] |q̇ − q̇*| allowed while the trajectory runs
  Eigen::VectorXd goal_position;  // (n) [rad or m]   |q − q_last| to count as arrived
  Eigen::VectorXd goal_velocity;  // (n) [rad/s or m/s] |q̇| to count as arrived
  double goal_time = 0.0;         // [s] after the last point's time to arrive; +inf = wait forever

  Tolerances() = default;
  explicit Tolerances(std::size_t n);  // non-real-time: all zero (nothing checked)
};

enum class GoalState { kIdle, kActive, kSucceeded, kAborted, kPreempted };
const char* toString(GoalState s);

enum class GoalFault { kNone, kPathPosition, kPathVelocity, kGoalTolerance, kGoalTimeExceeded, kStopped };

// State of the trajectory currently (or last) executed. Plain data, no allocation to read or copy.
struct GoalResult {
  GoalState state = GoalState::kIdle;
  GoalFault fault = GoalFault::kNone;
  std::uint64_t trajectory_id = 0;
  int joint = -1;          // joint index of the fault, or −1
  double error = 0.0;      // |error| that caused the fault [rad, m, rad/s or m/s]
  double tolerance = 0.0;  // the bound it exceeded
  char reason[192] = {0};  // human-readable, NUL-terminated
};

// The verdicts of the last kCapacity goals that ended (succeeded, aborted, preempted), each under its own
// trajectory id: what lets a client read how every trajectory it sent ended, also one that ended without
// ever running (a queued trajectory discarded by a stop, an abort or a newer command) and one replaced before
// its verdict was read. Fixed storage, plain data: recording, finding and copying allocate nothing.
class GoalHistory {
 public:
  static constexpr std::size_t kCapacity = 8;

  // Keeps r (an ended goal with an id ≠ 0; others are ignored) as the newest entry; an entry with the same
  // id is overwritten in place. The oldest entry goes once kCapacity are kept.
  void record(const GoalResult& r);
  // Overwrites the entry of r.trajectory_id with r; false (nothing changed) when there is none.
  bool amend(const GoalResult& r);
  // Every entry of `other` that this history holds too, overwritten with other's (see amend).
  void amendFrom(const GoalHistory& other);
  // The entry of trajectory `id`, or nullptr (never ended, or so long ago that it was overwritten).
  const GoalResult* find(std::uint64_t id) const;
  // Entries recorded since construction (a reader that lags by more than kCapacity has missed some).
  std::uint64_t recorded() const { return recorded_; }

 private:
  std::array<GoalResult, kCapacity> entries_{};
  std::uint64_t recorded_ = 0;
};

// The first joint (in follower order) outside a tolerance.
struct ToleranceViolation {
  std::size_t joint = 0;
  bool velocity = false;  // which quantity: false = position [rad or m], true = velocity [rad/s or m/s]
  double error = 0.0;     // |error|, in the quantity's unit
  double bound = 0.0;     // the tolerance it exceeds
};

// ---- Real-time safe (no allocation, no exceptions, no I/O) ----
// Vectors are (n), follower order; `checked` (n) selects the joints to look at (1 = check); `continuous`
// (n) joints compare positions modulo 2π. A joint's position is looked at before its velocity.

// Path: |q − q*| against path_position, |q̇ − q̇*| against path_velocity. True and `out` on a violation.
bool findPathViolation(const Tolerances& tol, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& dq, const Eigen::Ref<const Eigen::VectorXd>& q_d,
                       const Eigen::Ref<const Eigen::VectorXd>& dq_d, const std::vector<char>& checked,
                       const std::vector<char>& continuous, ToleranceViolation& out);

// Goal: |q − q_goal| against goal_position, |q̇| against goal_velocity. True and `out` for the first
// joint that has not arrived (whether that aborts depends on goal_time, the caller's call).
bool findGoalMiss(const Tolerances& tol, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& dq, const Eigen::Ref<const Eigen::VectorXd>& q_goal,
                  const std::vector<char>& checked, const std::vector<char>& continuous, ToleranceViolation& out);

// Result transitions, reason printed into the fixed GoalResult::reason.
// Aborted by `v` of the joint named `joint_name`; fault kPathPosition / kPathVelocity / kGoalTimeExceeded.
void abortGoal(GoalResult& r, GoalFault fault, const ToleranceViolation& v, const char* joint_name);
// Succeeded, `late` [s] after the last point's time.
void succeedGoal(GoalResult& r, double late);
// Preempted by a newer command or a stop (only an active goal; others are left as they are).
void preemptGoal(GoalResult& r, GoalFault fault, const char* why);

}  // namespace compliant
