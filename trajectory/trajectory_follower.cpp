#include "compliant/trajectory/trajectory_follower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <utility>

namespace compliant {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
// Points closer than this to the time a trajectory takes effect count as "in the past" [s]: a join
// segment shorter than this would be a step.
constexpr double kTimeEpsilon = 1e-9;

bool finite(double x) { return std::isfinite(x); }

std::string fieldsOf(const JointTrajectoryPoint& p) {
  std::string s = "positions";
  if (!p.velocities.empty()) s += "+velocities";
  if (!p.accelerations.empty()) s += "+accelerations";
  return s;
}

}  // namespace

const char* toString(CommandStatus s) {
  switch (s) {
    case CommandStatus::kAccepted: return "accepted";
    case CommandStatus::kQueued: return "queued";
    case CommandStatus::kStopping: return "stopping";
    case CommandStatus::kRejectedNotValidated: return "rejected: buffer not validated by prepare()";
    case CommandStatus::kRejectedShape: return "rejected: shape mismatch";
    case CommandStatus::kRejectedAllInPast: return "rejected: all points in the past";
    case CommandStatus::kRejectedInvalid: return "rejected: invalid values";
  }
  return "unknown";
}

const char* toString(FollowerMode m) {
  switch (m) {
    case FollowerMode::kHold: return "hold";
    case FollowerMode::kTrajectory: return "trajectory";
    case FollowerMode::kStreaming: return "streaming";
    case FollowerMode::kStopping: return "stopping";
  }
  return "unknown";
}

const char* toString(GoalState s) {
  switch (s) {
    case GoalState::kIdle: return "idle";
    case GoalState::kActive: return "active";
    case GoalState::kSucceeded: return "succeeded";
    case GoalState::kAborted: return "aborted";
    case GoalState::kPreempted: return "preempted";
  }
  return "unknown";
}


// ---------------------------------------------------------------------------------------------------
// Set-up

namespace {

FollowerConfig checked(FollowerConfig c) {
  const std::size_t n = c.joint_names.size();
  if (n == 0) throw TrajectoryError("FollowerConfig.joint_names: expected at least one joint, got none");
  for (std::size_t i = 0; i < n; ++i) {
    if (c.joint_names[i].empty()) throw TrajectoryError("FollowerConfig.joint_names: empty name");
    for (std::size_t k = 0; k < i; ++k)
      if (c.joint_names[i] == c.joint_names[k])
        throw TrajectoryError("FollowerConfig.joint_names: duplicate name '" + c.joint_names[i] + "'");
  }
  auto need = [n](const Eigen::VectorXd& v, const char* field) {
    if (static_cast<std::size_t>(v.size()) != n)
      throw TrajectoryError(std::string("FollowerConfig.") + field + ": expected size " + std::to_string(n) +
                            ", got " + std::to_string(v.size()));
  };
  need(c.lower_limits, "lower_limits");
  need(c.upper_limits, "upper_limits");
  need(c.max_velocity, "max_velocity");
  need(c.max_acceleration, "max_acceleration");
  if (c.continuous.empty()) c.continuous.assign(n, false);
  if (c.continuous.size() != n)
    throw TrajectoryError("FollowerConfig.continuous: expected size " + std::to_string(n) + " or 0, got " +
                          std::to_string(c.continuous.size()));
  for (std::size_t j = 0; j < n; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const std::string who = " of joint '" + c.joint_names[j] + "'";
    if (!c.continuous[j] && !(c.lower_limits[i] <= c.upper_limits[i]))
      throw TrajectoryError("FollowerConfig.lower_limits/upper_limits" + who + ": expected lower ≤ upper");
    if (!(c.max_velocity[i] > 0.0) || !finite(c.max_velocity[i]))
      throw TrajectoryError("FollowerConfig.max_velocity" + who + ": expected finite > 0");
    if (!(c.max_acceleration[i] > 0.0) || !finite(c.max_acceleration[i]))
      throw TrajectoryError("FollowerConfig.max_acceleration" + who + ": expected finite > 0");
  }
  if (c.max_points < 1) throw TrajectoryError("FollowerConfig.max_points: expected ≥ 1, got 0");
  if (!(c.stop_min_duration > 0.0) || !finite(c.stop_min_duration))
    throw TrajectoryError("FollowerConfig.stop_min_duration: expected finite > 0");
  if (!(c.stream_min_horizon > 0.0) || !finite(c.stream_min_horizon))
    throw TrajectoryError("FollowerConfig.stream_min_horizon: expected finite > 0");
  if (!(c.stream_timeout > 0.0)) throw TrajectoryError("FollowerConfig.stream_timeout: expected > 0");

  Tolerances& t = c.default_tolerances;
  auto tol = [n](Eigen::VectorXd& v, const char* field) {
    if (v.size() == 0) v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    if (static_cast<std::size_t>(v.size()) != n)
      throw TrajectoryError(std::string("FollowerConfig.default_tolerances.") + field + ": expected size " +
                            std::to_string(n) + " or 0, got " + std::to_string(v.size()));
    if (!((v.array() >= 0.0).all()) || !v.allFinite())
      throw TrajectoryError(std::string("FollowerConfig.default_tolerances.") + field +
                            ": expected finite values ≥ 0");
  };
  tol(t.path_position, "path_position");
  tol(t.path_velocity, "path_velocity");
  tol(t.goal_position, "goal_position");
  tol(t.goal_velocity, "goal_velocity");
  if (!(t.goal_time >= 0.0)) throw TrajectoryError("FollowerConfig.default_tolerances.goal_time: expected ≥ 0");
  return c;
}

}  // namespace

TrajectoryFollower::TrajectoryFollower(FollowerConfig config)
    : cfg_(checked(std::move(config))),
      n_(cfg_.joint_names.size()),
      continuous_(cfg_.continuous.begin(), cfg_.continuous.end()),
      active_(n_, cfg_.max_points),
      pending_(n_, cfg_.max_points),
      abs_time_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cfg_.max_points))),
      follow_(n_, 0),
      join_(n_),
      stop_(n_),
      tail_(n_),
      scratch_(n_) {
  reset(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_)), 0.0);
}

TrajectoryBuffer TrajectoryFollower::makeBuffer() const { return TrajectoryBuffer(n_, cfg_.max_points); }

StreamSetpoint TrajectoryFollower::makeSetpoint() const {
  StreamSetpoint s;
  s.positions = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_));
  s.velocities = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_));
  return s;
}

DesiredJointState TrajectoryFollower::makeDesired() const { return DesiredJointState(static_cast<Eigen::Index>(n_)); }

Validation TrajectoryFollower::prepare(const JointTrajectory& in, TrajectoryBuffer& out) const {
  out.clear();
  auto fail = [&out](const std::string& why) {
    out.clear();
    return Validation{false, why};
  };
  if (out.numJoints() != n_ || out.capacity() != cfg_.max_points) {
    std::ostringstream s;
    s << "buffer shape: expected " << n_ << " joints × " << cfg_.max_points << " points, got "
      << out.numJoints() << " × " << out.capacity() << " (use makeBuffer())";
    return fail(s.str());
  }
  const std::size_t m = in.joint_names.size();
  const std::size_t np = in.points.size();
  if (!finite(in.start_time) || in.start_time < 0.0)
    return fail("start_time: expected finite ≥ 0 (0 = now), got " + std::to_string(in.start_time));

  // Joint names → follower index.
  std::vector<std::size_t> index(m);
  if (m == 0 && np > 0) return fail("joint_names: empty, but the trajectory has points");
  for (std::size_t i = 0; i < m; ++i) {
    const auto it = std::find(cfg_.joint_names.begin(), cfg_.joint_names.end(), in.joint_names[i]);
    if (it == cfg_.joint_names.end()) return fail("joint_names[" + std::to_string(i) + "]: unknown joint '" +
                                                  in.joint_names[i] + "'");
    for (std::size_t k = 0; k < i; ++k)
      if (in.joint_names[k] == in.joint_names[i])
        return fail("joint_names: duplicate joint '" + in.joint_names[i] + "'");
    index[i] = static_cast<std::size_t>(it - cfg_.joint_names.begin());
  }
  if (np > cfg_.max_points)
    return fail("points: " + std::to_string(np) + " exceed the capacity of " + std::to_string(cfg_.max_points));

  // Points: sizes, fields, times, values, limits.
  const bool has_v = np > 0 && !in.points[0].velocities.empty();
  const bool has_a = np > 0 && !in.points[0].accelerations.empty();
  if (has_a && !has_v) return fail("points[0]: accelerations given without velocities");
  double prev_t = -1.0;
  for (std::size_t k = 0; k < np; ++k) {
    const JointTrajectoryPoint& p = in.points[k];
    const std::string at = "points[" + std::to_string(k) + "]";
    if (p.positions.size() != m)
      return fail(at + ".positions: expected " + std::to_string(m) + " values, got " +
                  std::to_string(p.positions.size()));
    if (p.velocities.empty() == has_v || p.accelerations.empty() == has_a)
      return fail(at + ": carries " + fieldsOf(p) + " but points[0] carries " + fieldsOf(in.points[0]) +
                  " (all points must carry the same fields)");
    if (has_v && p.velocities.size() != m)
      return fail(at + ".velocities: expected " + std::to_string(m) + " values, got " +
                  std::to_string(p.velocities.size()));
    if (has_a && p.accelerations.size() != m)
      return fail(at + ".accelerations: expected " + std::to_string(m) + " values, got " +
                  std::to_string(p.accelerations.size()));
    if (!finite(p.time_from_start) || p.time_from_start < 0.0)
      return fail(at + ".time_from_start: expected finite ≥ 0, got " + std::to_string(p.time_from_start));
    if (!(p.time_from_start > prev_t))
      return fail(at + ".time_from_start: " + std::to_string(p.time_from_start) +
                  " s does not increase (previous point at " + std::to_string(prev_t) + " s)");
    prev_t = p.time_from_start;
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = index[i];
      const auto ji = static_cast<Eigen::Index>(j);
      const std::string who = " of joint '" + in.joint_names[i] + "'";
      if (!finite(p.positions[i])) return fail(at + ".positions" + who + ": not finite");
      if (has_v && !finite(p.velocities[i])) return fail(at + ".velocities" + who + ": not finite");
      if (has_a && !finite(p.accelerations[i])) return fail(at + ".accelerations" + who + ": not finite");
      if (!continuous_[j] && (p.positions[i] < cfg_.lower_limits[ji] || p.positions[i] > cfg_.upper_limits[ji])) {
        std::ostringstream s;
        s << at << ".positions" << who << ": " << p.positions[i] << " outside the limits ["
          << cfg_.lower_limits[ji] << ", " << cfg_.upper_limits[ji] << "]";
        return fail(s.str());
      }
      if (has_v && std::abs(p.velocities[i]) > cfg_.max_velocity[ji]) {
        std::ostringstream s;
        s << at << ".velocities" << who << ": |" << p.velocities[i] << "| exceeds the limit "
          << cfg_.max_velocity[ji];
        return fail(s.str());
      }
    }
  }

  // Tolerances: defaults, then per-joint overrides.
  out.tolerances.path_position = cfg_.default_tolerances.path_position;
  out.tolerances.path_velocity = cfg_.default_tolerances.path_velocity;
  out.tolerances.goal_position = cfg_.default_tolerances.goal_position;
  out.tolerances.goal_velocity = cfg_.default_tolerances.goal_velocity;
  out.tolerances.goal_time = cfg_.default_tolerances.goal_time;
  auto overrides = [&](const std::vector<JointTolerance>& list, Eigen::VectorXd& pos, Eigen::VectorXd& vel,
                       const char* field) -> std::string {
    for (const JointTolerance& t : list) {
      const auto it = std::find(cfg_.joint_names.begin(), cfg_.joint_names.end(), t.name);
      if (it == cfg_.joint_names.end()) return std::string(field) + ": unknown joint '" + t.name + "'";
      if (!finite(t.position) || !finite(t.velocity) || t.position < 0.0 || t.velocity < 0.0)
        return std::string(field) + " of joint '" + t.name + "': expected finite values ≥ 0";
      const auto j = it - cfg_.joint_names.begin();
      pos[j] = t.position;
      vel[j] = t.velocity;
    }
    return {};
  };
  std::string why = overrides(in.path_tolerance, out.tolerances.path_position, out.tolerances.path_velocity,
                              "path_tolerance");
  if (!why.empty()) return fail(why);
  why = overrides(in.goal_tolerance, out.tolerances.goal_position, out.tolerances.goal_velocity,
                  "goal_tolerance");
  if (!why.empty()) return fail(why);
  if (std::isnan(in.goal_time_tolerance)) return fail("goal_time_tolerance: NaN");
  if (in.goal_time_tolerance >= 0.0) out.tolerances.goal_time = in.goal_time_tolerance;

  // Fill, follower order.
  out.kind = has_a ? SplineKind::kQuintic : has_v ? SplineKind::kCubic : SplineKind::kLinear;
  out.start_time = in.start_time;
  out.num_points = np;
  std::fill(out.commanded.begin(), out.commanded.end(), 0);
  for (std::size_t i = 0; i < m; ++i) out.commanded[index[i]] = 1;
  for (std::size_t k = 0; k < np; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    const JointTrajectoryPoint& p = in.points[k];
    out.time_from_start[kk] = p.time_from_start;
    out.positions.col(kk).setZero();
    out.velocities.col(kk).setZero();
    out.accelerations.col(kk).setZero();
    for (std::size_t i = 0; i < m; ++i) {
      const auto j = static_cast<Eigen::Index>(index[i]);
      out.positions(j, kk) = p.positions[i];
      if (has_v) out.velocities(j, kk) = p.velocities[i];
      if (has_a) out.accelerations(j, kk) = p.accelerations[i];
    }
  }
  out.validated = true;
  return {};
}

// ---------------------------------------------------------------------------------------------------
// Real-time

void TrajectoryFollower::reject(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(rejection_, sizeof(rejection_), fmt, args);
  va_end(args);
}

void TrajectoryFollower::reset(const Eigen::Ref<const Eigen::VectorXd>& q, double t) {
  for (std::size_t j = 0; j < n_; ++j) {
    stop_[j] = holdPolynomial(j < static_cast<std::size_t>(q.size()) ? q[static_cast<Eigen::Index>(j)] : 0.0);
    follow_[j] = 0;
  }
  active_.num_points = 0;
  mode_ = FollowerMode::kHold;
  has_pending_ = false;
  stale_ = false;
  t0_ = t_first_ = t_end_ = stop_end_ = t;
  result_ = GoalResult{};
  rejection_[0] = '\0';
}

KnotState TrajectoryFollower::knot(std::size_t j, std::size_t k) const {
  const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
  KnotState s;
  s.p = active_.positions(jj, kk);
  if (active_.kind != SplineKind::kLinear) s.v = active_.velocities(jj, kk);
  if (active_.kind == SplineKind::kQuintic) s.a = active_.accelerations(jj, kk);
  return s;
}

// End state of the join segment of joint j: the first remaining point, with (for linear trajectories,
// which carry no velocity) the slope of the segment that follows it, so the join is C1 there.
KnotState TrajectoryFollower::firstTarget(std::size_t j) const {
  KnotState s = knot(j, first_);
  if (active_.kind == SplineKind::kLinear) {
    const std::size_t k = first_;
    if (k + 1 < active_.num_points) {
      const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
      s.v = (active_.positions(jj, kk + 1) - active_.positions(jj, kk)) / (abs_time_[kk + 1] - abs_time_[kk]);
    }
  }
  return s;
}

void TrajectoryFollower::evaluate(double t, DesiredJointState& out) const {
  // Segment of the given points containing t (only meaningful for t_first_ ≤ t < t_end_).
  std::size_t seg = first_;
  const bool in_points = active_.num_points > 0 && t >= t_first_ && t < t_end_;
  if (in_points) {
    const double* begin = abs_time_.data() + first_;
    const double* end = abs_time_.data() + active_.num_points;
    seg = static_cast<std::size_t>(std::upper_bound(begin, end, t) - abs_time_.data()) - 1;
  }
  for (std::size_t j = 0; j < n_; ++j) {
    KnotState s;
    if (!follow_[j]) {
      s = stop_[j].evaluateHeld(t - t0_);
    } else if (t < t_first_) {
      s = join_[j].evaluate(t - t0_);
    } else if (in_points) {
      const auto k = static_cast<Eigen::Index>(seg);
      const Polynomial poly =
          fitSegment(active_.kind, knot(j, seg), knot(j, seg + 1), abs_time_[k + 1] - abs_time_[k]);
      s = poly.evaluate(t - abs_time_[k]);
    } else {
      s = tail_[j].evaluateHeld(t - t_end_);
    }
    const auto jj = static_cast<Eigen::Index>(j);
    out.q[jj] = s.p;
    out.dq[jj] = s.v;
    out.ddq[jj] = s.a;
  }
}

void TrajectoryFollower::planStop(double t, const DesiredJointState& from) {
  double T = cfg_.stop_min_duration;
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    T = std::max(T, stopDuration({from.q[jj], from.dq[jj], from.ddq[jj]}, cfg_.max_acceleration[jj],
                                 cfg_.stop_min_duration));
  }
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    stop_[j] = fitStopToRest({from.q[jj], from.dq[jj], from.ddq[jj]}, T);
    follow_[j] = 0;
  }
  t0_ = t;
  stop_end_ = t + T;
  mode_ = FollowerMode::kStopping;
  has_pending_ = false;
}

void TrajectoryFollower::activate(const DesiredJointState& from, double t_eff, double start) {
  const std::size_t m = active_.num_points;
  for (std::size_t k = 0; k < m; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    abs_time_[kk] = start + active_.time_from_start[kk];
  }
  first_ = 0;
  while (first_ + 1 < m && abs_time_[static_cast<Eigen::Index>(first_)] <= t_eff + kTimeEpsilon) ++first_;
  t0_ = t_eff;
  t_first_ = abs_time_[static_cast<Eigen::Index>(first_)];
  t_end_ = abs_time_[static_cast<Eigen::Index>(m - 1)];

  // Continuous joints: shift the joint's whole trajectory by 2πk so the join takes the short way.
  for (std::size_t j = 0; j < n_; ++j) {
    if (!active_.commanded[j] || !continuous_[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    const double d = from.q[jj] - active_.positions(jj, static_cast<Eigen::Index>(first_));
    const double shift = kTwoPi * std::round(d / kTwoPi);
    if (shift != 0.0) active_.positions.row(jj).head(static_cast<Eigen::Index>(m)).array() += shift;
  }

  // Joints the trajectory does not name: stop smoothly (synchronised) and hold.
  double T_stop = cfg_.stop_min_duration;
  for (std::size_t j = 0; j < n_; ++j) {
    if (active_.commanded[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    T_stop = std::max(T_stop, stopDuration({from.q[jj], from.dq[jj], from.ddq[jj]}, cfg_.max_acceleration[jj],
                                           cfg_.stop_min_duration));
  }
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const KnotState s0{from.q[jj], from.dq[jj], from.ddq[jj]};
    follow_[j] = active_.commanded[j];
    if (!follow_[j]) {
      stop_[j] = fitStopToRest(s0, T_stop);
      continue;
    }
    join_[j] = fitSegment(SplineKind::kQuintic, s0, firstTarget(j), t_first_ - t0_);
    const KnotState last = knot(j, m - 1);
    if (active_.kind == SplineKind::kLinear || (last.v == 0.0 && last.a == 0.0)) {
      tail_[j] = holdPolynomial(last.p);
    } else {
      tail_[j] = fitStopToRest(last, stopDuration(last, cfg_.max_acceleration[jj], cfg_.stop_min_duration));
    }
  }
  stop_end_ = t0_ + T_stop;
  mode_ = FollowerMode::kTrajectory;
}

void TrajectoryFollower::advance(double t) {
  if (has_pending_ && t >= pending_.start_time) {
    const double start = pending_.start_time;
    evaluate(start, scratch_);  // the current plan, spliced at the start time
    active_.swap(pending_);
    has_pending_ = false;
    activate(scratch_, start, start);
    result_ = GoalResult{};
    result_.state = GoalState::kActive;
    result_.trajectory_id = active_.id;
  }
  if (mode_ == FollowerMode::kStreaming && !stale_ && t - last_setpoint_t_ > cfg_.stream_timeout) {
    evaluate(t, scratch_);
    planStop(t, scratch_);
    stale_ = true;
  }
  if (mode_ == FollowerMode::kStopping && t >= stop_end_) mode_ = FollowerMode::kHold;
}

void TrajectoryFollower::sample(double t, DesiredJointState& out) {
  advance(t);
  evaluate(t, out);
}

FollowerMode TrajectoryFollower::mode() const { return mode_; }

double TrajectoryFollower::endTime() const {
  switch (mode_) {
    case FollowerMode::kTrajectory:
    case FollowerMode::kStreaming:
      return std::max(t_end_, stop_end_);
    case FollowerMode::kStopping:
    case FollowerMode::kHold:
      return stop_end_;
  }
  return stop_end_;
}

namespace {
void preempt(GoalResult& r, GoalFault fault, const char* why) {
  if (r.state != GoalState::kActive) return;
  r.state = GoalState::kPreempted;
  r.fault = fault;
  std::snprintf(r.reason, sizeof(r.reason), "%s", why);
}
}  // namespace

void TrajectoryFollower::stop(double t) {
  advance(t);
  evaluate(t, scratch_);
  planStop(t, scratch_);
  stale_ = false;
  preempt(result_, GoalFault::kStopped, "preempted: stop requested");
}

CommandStatus TrajectoryFollower::setTrajectory(const TrajectoryBuffer& traj, double t) {
  advance(t);
  if (!traj.sameShape(active_)) {
    reject("trajectory buffer shape %zu joints x %zu points, expected %zu x %zu", traj.numJoints(),
           traj.capacity(), n_, cfg_.max_points);
    return CommandStatus::kRejectedShape;
  }
  if (!traj.validated) {
    reject("trajectory buffer was not validated by prepare()");
    return CommandStatus::kRejectedNotValidated;
  }
  const std::size_t m = traj.num_points;
  if (m == 0) {
    evaluate(t, scratch_);
    planStop(t, scratch_);
    stale_ = false;
    preempt(result_, GoalFault::kStopped, "preempted: empty trajectory (stop)");
    return CommandStatus::kStopping;
  }
  const double start = traj.start_time > 0.0 ? traj.start_time : t;
  const double t_eff = std::max(start, t);
  const double last = start + traj.time_from_start[static_cast<Eigen::Index>(m - 1)];
  if (last <= t_eff + kTimeEpsilon) {
    reject("all %zu points lie in the past: the last is %.6f s before the time it would take effect", m,
           t_eff - last);
    return CommandStatus::kRejectedAllInPast;
  }
  if (t_eff > t) {
    pending_.copyFrom(traj);
    pending_.start_time = start;
    has_pending_ = true;
    if (mode_ == FollowerMode::kStreaming) mode_ = FollowerMode::kTrajectory;  // watchdog off
    stale_ = false;
    return CommandStatus::kQueued;
  }
  evaluate(t, scratch_);
  active_.copyFrom(traj);
  has_pending_ = false;
  activate(scratch_, t, start);
  stale_ = false;
  result_ = GoalResult{};
  result_.state = GoalState::kActive;
  result_.trajectory_id = active_.id;
  return CommandStatus::kAccepted;
}

// Horizon of a streamed setpoint: the shortest T on a geometric grid (factor kHorizonGrowth) from
// max(time_from_start, stream_min_horizon, max_j |Δq_j| / v_max_j) whose quintic join (from the current
// desired state to the setpoint, end acceleration 0) keeps every joint within its velocity and
// acceleration limits (checked at kHorizonSamples points; limits are relaxed to the boundary values when
// those already exceed them). Unlike a rest-to-rest estimate, this does not slow down a joint that is
// already moving towards the target, so re-sending the same target does not stretch the motion.
double TrajectoryFollower::streamHorizon(const StreamSetpoint& sp, const DesiredJointState& from) const {
  constexpr double kHorizonGrowth = 1.15;
  constexpr int kHorizonSamples = 16;
  constexpr int kMaxIterations = 60;
  double T = std::max(sp.time_from_start, cfg_.stream_min_horizon);
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    double d = sp.positions[jj] - from.q[jj];
    if (continuous_[j]) d = std::remainder(d, kTwoPi);
    T = std::max(T, std::abs(d) / cfg_.max_velocity[jj]);
  }
  for (int it = 0; it < kMaxIterations; ++it, T *= kHorizonGrowth) {
    bool feasible = true;
    for (std::size_t j = 0; j < n_ && feasible; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      double target = sp.positions[jj];
      if (continuous_[j]) target = from.q[jj] + std::remainder(target - from.q[jj], kTwoPi);
      const KnotState s0{from.q[jj], from.dq[jj], from.ddq[jj]};
      const KnotState s1{target, sp.has_velocities ? sp.velocities[jj] : 0.0, 0.0};
      const double v_lim = std::max({cfg_.max_velocity[jj], std::abs(s0.v), std::abs(s1.v)}) * (1.0 + 1e-9);
      const double a_lim = std::max(cfg_.max_acceleration[jj], std::abs(s0.a)) * (1.0 + 1e-9);
      const Polynomial poly = fitSegment(SplineKind::kQuintic, s0, s1, T);
      for (int k = 1; k < kHorizonSamples && feasible; ++k) {
        const KnotState s = poly.evaluate(T * k / kHorizonSamples);
        feasible = std::abs(s.v) <= v_lim && std::abs(s.a) <= a_lim;
      }
    }
    if (feasible) break;
  }
  return T;
}

CommandStatus TrajectoryFollower::setSetpoint(const StreamSetpoint& sp, double t) {
  advance(t);
  if (static_cast<std::size_t>(sp.positions.size()) != n_ ||
      (sp.has_velocities && static_cast<std::size_t>(sp.velocities.size()) != n_)) {
    reject("setpoint has %ld positions / %ld velocities, expected %zu", static_cast<long>(sp.positions.size()),
           static_cast<long>(sp.velocities.size()), n_);
    return CommandStatus::kRejectedShape;
  }
  if (!finite(sp.time_from_start) || sp.time_from_start < 0.0) {
    reject("setpoint time_from_start %g s: expected finite >= 0", sp.time_from_start);
    return CommandStatus::kRejectedInvalid;
  }
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const double p = sp.positions[jj];
    if (!finite(p) || (sp.has_velocities && !finite(sp.velocities[jj]))) {
      reject("setpoint joint '%s': value not finite", cfg_.joint_names[j].c_str());
      return CommandStatus::kRejectedInvalid;
    }
    if (!continuous_[j] && (p < cfg_.lower_limits[jj] || p > cfg_.upper_limits[jj])) {
      reject("setpoint joint '%s': position %g outside the limits [%g, %g]", cfg_.joint_names[j].c_str(), p,
             cfg_.lower_limits[jj], cfg_.upper_limits[jj]);
      return CommandStatus::kRejectedInvalid;
    }
    if (sp.has_velocities && std::abs(sp.velocities[jj]) > cfg_.max_velocity[jj]) {
      reject("setpoint joint '%s': velocity %g exceeds the limit %g", cfg_.joint_names[j].c_str(),
             sp.velocities[jj], cfg_.max_velocity[jj]);
      return CommandStatus::kRejectedInvalid;
    }
  }

  evaluate(t, scratch_);
  const double T = streamHorizon(sp, scratch_);
  // A one-point trajectory starting now (the join segment does all the work).
  active_.id = 0;
  active_.validated = true;
  active_.start_time = t;
  active_.kind = sp.has_velocities ? SplineKind::kCubic : SplineKind::kLinear;
  active_.num_points = 1;
  active_.time_from_start[0] = T;
  active_.positions.col(0) = sp.positions;
  if (sp.has_velocities) {
    active_.velocities.col(0) = sp.velocities;
  } else {
    active_.velocities.col(0).setZero();
  }
  active_.accelerations.col(0).setZero();
  std::fill(active_.commanded.begin(), active_.commanded.end(), 1);
  has_pending_ = false;
  activate(scratch_, t, t);
  mode_ = FollowerMode::kStreaming;
  last_setpoint_t_ = t;
  stale_ = false;
  preempt(result_, GoalFault::kStopped, "preempted: streaming started");
  return CommandStatus::kAccepted;
}

GoalState TrajectoryFollower::check(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& dq, double t) {
  if (result_.state != GoalState::kActive) return result_.state;
  if (static_cast<std::size_t>(q.size()) != n_ || static_cast<std::size_t>(dq.size()) != n_) return result_.state;
  advance(t);
  if (result_.state != GoalState::kActive) return result_.state;
  evaluate(t, scratch_);
  const Tolerances& tol = active_.tolerances;
  auto posError = [this](std::size_t j, double a, double b) {
    const double e = a - b;
    return std::abs(continuous_[j] ? std::remainder(e, kTwoPi) : e);
  };
  auto abort = [this](GoalFault fault, std::size_t j, double err, double bound, const char* what,
                      const char* unit) {
    result_.state = GoalState::kAborted;
    result_.fault = fault;
    result_.joint = static_cast<int>(j);
    result_.error = err;
    result_.tolerance = bound;
    std::snprintf(result_.reason, sizeof(result_.reason), "%s: joint %zu '%s' error %.6g %s exceeds %.6g %s",
                  what, j, cfg_.joint_names[j].c_str(), err, unit, bound, unit);
  };

  if (t <= t_end_) {  // path tolerances
    for (std::size_t j = 0; j < n_; ++j) {
      if (!follow_[j]) continue;
      const auto jj = static_cast<Eigen::Index>(j);
      const double ep = posError(j, q[jj], scratch_.q[jj]);
      const double ev = std::abs(dq[jj] - scratch_.dq[jj]);
      if (tol.path_position[jj] > 0.0 && ep > tol.path_position[jj]) {
        abort(GoalFault::kPathPosition, j, ep, tol.path_position[jj], "path tolerance (position) violated",
              "rad");
      } else if (tol.path_velocity[jj] > 0.0 && ev > tol.path_velocity[jj]) {
        abort(GoalFault::kPathVelocity, j, ev, tol.path_velocity[jj], "path tolerance (velocity) violated",
              "rad/s");
      } else {
        continue;
      }
      planStop(t, scratch_);  // decelerate from the current desired state
      return result_.state;
    }
    return result_.state;
  }

  // Goal: within tolerance of the last point, at rest.
  const auto last = static_cast<Eigen::Index>(active_.num_points - 1);
  for (std::size_t j = 0; j < n_; ++j) {
    if (!follow_[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    const double ep = posError(j, q[jj], active_.positions(jj, last));
    const double ev = std::abs(dq[jj]);
    const bool bad_p = tol.goal_position[jj] > 0.0 && ep > tol.goal_position[jj];
    const bool bad_v = tol.goal_velocity[jj] > 0.0 && ev > tol.goal_velocity[jj];
    if (!bad_p && !bad_v) continue;
    if (t > t_end_ + tol.goal_time) {
      if (bad_p) {
        abort(GoalFault::kGoalTimeExceeded, j, ep, tol.goal_position[jj],
              "goal time tolerance exceeded, goal position tolerance", "rad");
      } else {
        abort(GoalFault::kGoalTimeExceeded, j, ev, tol.goal_velocity[jj],
              "goal time tolerance exceeded, goal velocity tolerance", "rad/s");
      }
    }
    return result_.state;  // still active (within the goal time) or aborted
  }
  result_.state = GoalState::kSucceeded;
  std::snprintf(result_.reason, sizeof(result_.reason), "succeeded: within goal tolerances %.6g s after the last point",
                t - t_end_);
  return result_.state;
}

}  // namespace compliant
