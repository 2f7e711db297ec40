#include "compliant/trajectory/tolerances.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

#include "compliant/core/angles.hpp"

namespace compliant {
namespace {

// |a − b| [rad or m], the short way round for a continuous joint.
double positionError(bool continuous, double a, double b) {
  const double e = a - b;
  return std::abs(continuous ? wrapToPi(e) : e);
}

// A tolerance of 0 is not checked.
bool exceeds(double error, double bound) { return bound > 0.0 && error > bound; }

}  // namespace

Tolerances::Tolerances(std::size_t n)
    : path_position(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))),
      path_velocity(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))),
      goal_position(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))),
      goal_velocity(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))) {}

// A table in enum order (the static_assert catches a new state without a name).
const char* toString(GoalState s) {
  static constexpr const char* kNames[] = {"idle", "active", "succeeded", "aborted", "preempted"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(GoalState::kPreempted) + 1);
  const auto i = static_cast<std::size_t>(s);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

namespace {

// First checked joint with |q − q_ref| > pos_bound or |q̇ − q̇_ref| > vel_bound (position first);
// dq_ref null = at rest.
bool firstViolation(const Eigen::VectorXd& pos_bound, const Eigen::VectorXd& vel_bound,
                    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                    const Eigen::Ref<const Eigen::VectorXd>& q_ref, const double* dq_ref,
                    const std::vector<char>& checked, const std::vector<char>& continuous, ToleranceViolation& out) {
  for (std::size_t j = 0; j < checked.size(); ++j) {
    if (!checked[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    const double ep = positionError(continuous[j], q[jj], q_ref[jj]);
    const double ev = std::abs(dq_ref ? dq[jj] - dq_ref[jj] : dq[jj]);
    if (exceeds(ep, pos_bound[jj])) {
      out = {j, false, ep, pos_bound[jj]};
      return true;
    }
    if (exceeds(ev, vel_bound[jj])) {
      out = {j, true, ev, vel_bound[jj]};
      return true;
    }
  }
  return false;
}

}  // namespace

bool findPathViolation(const Tolerances& tol, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& dq, const Eigen::Ref<const Eigen::VectorXd>& q_d,
                       const Eigen::Ref<const Eigen::VectorXd>& dq_d, const std::vector<char>& checked,
                       const std::vector<char>& continuous, ToleranceViolation& out) {
  return firstViolation(tol.path_position, tol.path_velocity, q, dq, q_d, dq_d.data(), checked, continuous, out);
}

bool findGoalMiss(const Tolerances& tol, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& dq, const Eigen::Ref<const Eigen::VectorXd>& q_goal,
                  const std::vector<char>& checked, const std::vector<char>& continuous, ToleranceViolation& out) {
  return firstViolation(tol.goal_position, tol.goal_velocity, q, dq, q_goal, nullptr, checked, continuous, out);
}

void abortGoal(GoalResult& r, GoalFault fault, const ToleranceViolation& v, const char* joint_name) {
  const char* what = fault == GoalFault::kGoalTimeExceeded
                         ? (v.velocity ? "goal time tolerance exceeded, goal velocity tolerance"
                                       : "goal time tolerance exceeded, goal position tolerance")
                         : (v.velocity ? "path tolerance (velocity) violated" : "path tolerance (position) violated");
  const char* unit = v.velocity ? "rad/s" : "rad";
  r.state = GoalState::kAborted;
  r.fault = fault;
  r.joint = static_cast<int>(v.joint);
  r.error = v.error;
  r.tolerance = v.bound;
  std::snprintf(r.reason, sizeof(r.reason), "%s: joint %zu '%s' error %.6g %s exceeds %.6g %s", what, v.joint,
                joint_name, v.error, unit, v.bound, unit);
}

void succeedGoal(GoalResult& r, double late) {
  r.state = GoalState::kSucceeded;
  std::snprintf(r.reason, sizeof(r.reason), "succeeded: within goal tolerances %.6g s after the last point", late);
}

void preemptGoal(GoalResult& r, GoalFault fault, const char* why) {
  if (r.state != GoalState::kActive) return;
  r.state = GoalState::kPreempted;
  r.fault = fault;
  std::snprintf(r.reason, sizeof(r.reason), "%s", why);
}

void GoalHistory::record(const GoalResult& r) {
  if (r.trajectory_id == 0 || r.state == GoalState::kIdle || r.state == GoalState::kActive) return;
  if (amend(r)) return;
  entries_[recorded_ % kCapacity] = r;
  ++recorded_;
}

bool GoalHistory::amend(const GoalResult& r) {
  for (GoalResult& e : entries_) {
    if (e.trajectory_id != 0 && e.trajectory_id == r.trajectory_id) {
      e = r;
      return true;
    }
  }
  return false;
}

void GoalHistory::amendFrom(const GoalHistory& other) {
  for (const GoalResult& e : other.entries_)
    if (e.trajectory_id != 0) amend(e);
}

const GoalResult* GoalHistory::find(std::uint64_t id) const {
  if (id == 0) return nullptr;
  for (const GoalResult& e : entries_)
    if (e.trajectory_id == id) return &e;
  return nullptr;
}

}  // namespace compliant
