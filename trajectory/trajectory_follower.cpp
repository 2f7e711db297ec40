#include "compliant/trajectory/trajectory_follower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iterator>
#include <utility>

namespace compliant {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
// Points closer than this to the time a trajectory takes effect count as "in the past" [s]: a join
// segment shorter than this would be a step.
constexpr double kTimeEpsilon = 1e-9;

bool finite(double x) { return std::isfinite(x); }

KnotState knotOf(const TrajectoryBuffer& b, std::size_t j, std::size_t k) {
  const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
  KnotState s;
  s.p = b.positions(jj, kk);
  if (b.kind != SplineKind::kLinear) s.v = b.velocities(jj, kk);
  if (b.kind == SplineKind::kQuintic) s.a = b.accelerations(jj, kk);
  return s;
}

// The first point of `b` (points at start + time_from_start) after t_eff: where the join segment ends.
std::size_t firstRemaining(const TrajectoryBuffer& b, double start, double t_eff) {
  std::size_t k = 0;
  while (k + 1 < b.num_points && start + b.time_from_start[static_cast<Eigen::Index>(k)] <= t_eff + kTimeEpsilon) ++k;
  return k;
}

// End state of the join of joint j: point k, with (for linear trajectories, which carry no velocity) the
// slope of the segment that follows it, so the join is C1 there.
KnotState joinTarget(const TrajectoryBuffer& b, std::size_t j, std::size_t k) {
  KnotState s = knotOf(b, j, k);
  if (b.kind == SplineKind::kLinear && k + 1 < b.num_points) {
    const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
    s.v = (b.positions(jj, kk + 1) - b.positions(jj, kk)) / (b.time_from_start[kk + 1] - b.time_from_start[kk]);
  }
  return s;
}

// The multiple of 2π that brings position p of a continuous joint within π of `from` (the short way).
double shortWayShift(double from, double p) { return kTwoPi * std::round((from - p) / kTwoPi); }

}  // namespace

// Tables in enum order (the static_asserts catch a new enumerator without a name).
const char* toString(CommandStatus s) {
  static constexpr const char* kNames[] = {"accepted",
                                           "queued",
                                           "stopping",
                                           "rejected: buffer not validated by prepare()",
                                           "rejected: shape mismatch",
                                           "rejected: all points in the past",
                                           "rejected: invalid values",
                                           "rejected: the join to the first point exceeds the limits"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(CommandStatus::kRejectedLimits) + 1);
  const auto i = static_cast<std::size_t>(s);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

bool isRejection(CommandStatus s) {
  switch (s) {
    case CommandStatus::kAccepted:
    case CommandStatus::kQueued:
    case CommandStatus::kStopping: return false;
    case CommandStatus::kRejectedNotValidated:
    case CommandStatus::kRejectedShape:
    case CommandStatus::kRejectedAllInPast:
    case CommandStatus::kRejectedInvalid:
    case CommandStatus::kRejectedLimits: return true;
  }
  return true;
}

const char* toString(FollowerMode m) {
  static constexpr const char* kNames[] = {"hold", "trajectory", "streaming", "stopping"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(FollowerMode::kStopping) + 1);
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

// ---------------------------------------------------------------------------------------------------
// Set-up (non-real-time)

TrajectoryFollower::TrajectoryFollower(FollowerConfig config)
    : cfg_(checkedConfig(std::move(config))),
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
  return prepareTrajectory(cfg_, in, out);  // its reasons are ASCII at the source (they reach /rosout)
}

bool TrajectoryFollower::copyPlanFrom(const TrajectoryFollower& o) {
  if (o.n_ != n_ || !o.active_.sameShape(active_)) return false;
  // Same shapes: element-wise copies into the storage sized at construction (no allocation).
  mode_ = o.mode_;
  active_.copyFrom(o.active_);
  pending_.copyFrom(o.pending_);
  has_pending_ = o.has_pending_;
  pending_delay_ = o.pending_delay_;
  abs_time_ = o.abs_time_;
  first_ = o.first_;
  t0_ = o.t0_;
  t_first_ = o.t_first_;
  t_end_ = o.t_end_;
  stop_end_ = o.stop_end_;
  std::copy(o.follow_.begin(), o.follow_.end(), follow_.begin());
  std::copy(o.join_.begin(), o.join_.end(), join_.begin());
  std::copy(o.stop_.begin(), o.stop_.end(), stop_.begin());
  std::copy(o.tail_.begin(), o.tail_.end(), tail_.begin());
  stale_ = o.stale_;
  last_setpoint_t_ = o.last_setpoint_t_;
  result_ = o.result_;
  ended_ = o.ended_;
  std::copy(std::begin(o.rejection_), std::end(o.rejection_), std::begin(rejection_));
  return true;
}

// ---------------------------------------------------------------------------------------------------
// Real-time safe (no allocation, no exceptions, no I/O)

void TrajectoryFollower::reject(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(rejection_, sizeof(rejection_), fmt, args);
  va_end(args);
}

void TrajectoryFollower::reset(const Eigen::Ref<const Eigen::VectorXd>& q, double t) {
  discardQueued("preempted before its start: the follower was reset to hold the arm");
  preemptActive("preempted: the follower was reset to hold the arm");
  for (std::size_t j = 0; j < n_; ++j) {
    stop_[j] = holdProfile(j < static_cast<std::size_t>(q.size()) ? q[static_cast<Eigen::Index>(j)] : 0.0);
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
      const Polynomial poly = fitSegment(active_.kind, knotOf(active_, j, seg), knotOf(active_, j, seg + 1),
                                         abs_time_[k + 1] - abs_time_[k]);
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

StopProfile TrajectoryFollower::stopOf(std::size_t j, const KnotState& from) const {
  const auto jj = static_cast<Eigen::Index>(j);
  const double a_max = cfg_.max_acceleration[jj];
  return planStopToRest(from, cfg_.max_velocity[jj], a_max, a_max / (0.25 * cfg_.stop_min_duration));
}

void TrajectoryFollower::planStop(double t, const DesiredJointState& from) {
  double T = cfg_.stop_min_duration;
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    stop_[j] = stopOf(j, {from.q[jj], from.dq[jj], from.ddq[jj]});
    T = std::max(T, stop_[j].duration());
    follow_[j] = 0;
  }
  t0_ = t;
  stop_end_ = t + T;
  mode_ = FollowerMode::kStopping;
  discardQueued("preempted before its start: the arm stopped");  // callers end it with their own reason first
}

// The join's limits check (see the header): per commanded joint the quintic from `from` to the first
// remaining point, as activate() will build it, sampled at kJoinSamples; limits relaxed to the boundary values.
// kTimeScale: the join duration grows geometrically from the rest-to-rest estimate (quintic peaks
// 15/8·|Δ|/T and 10/√3·|Δ|/T²) until every joint fits.
double TrajectoryFollower::joinDelay(const TrajectoryBuffer& traj, double start, double t_eff,
                                     const DesiredJointState& from) {
  constexpr int kJoinSamples = 32;
  constexpr double kSlack = 1e-9;  // relative: a join exactly at the limit passes
  constexpr double kGrowth = 1.15;
  constexpr int kMaxIterations = 80;
  if (cfg_.segment_limits == SegmentLimitPolicy::kUnchecked) return 0.0;
  const std::size_t first = firstRemaining(traj, start, t_eff);
  const double T0 = start + traj.time_from_start[static_cast<Eigen::Index>(first)] - t_eff;
  // Worst excess over all commanded joints for a join of duration T: max(v/v_lim, √(a/a_lim)) ≤ 1 fits.
  std::size_t worst_joint = 0;
  double worst_figure = 0.0, worst_limit = 0.0;
  bool worst_acc = false;
  auto excess = [&](double T) {
    double worst = 0.0;
    for (std::size_t j = 0; j < n_; ++j) {
      if (!traj.commanded[j]) continue;
      const auto jj = static_cast<Eigen::Index>(j);
      const KnotState s0{from.q[jj], from.dq[jj], from.ddq[jj]};
      KnotState s1 = joinTarget(traj, j, first);
      if (continuous_[j]) s1.p += shortWayShift(s0.p, s1.p);
      const double v_lim = std::max({cfg_.max_velocity[jj], std::abs(s0.v), std::abs(s1.v)});
      const double a_lim = std::max({cfg_.max_acceleration[jj], std::abs(s0.a), std::abs(s1.a)});
      const SplinePeaks peaks = splinePeaks(fitSegment(SplineKind::kQuintic, s0, s1, T), kJoinSamples);
      const double ev = peaks.velocity / v_lim, ea = std::sqrt(peaks.acceleration / a_lim);
      if (std::max(ev, ea) > worst) {
        worst = std::max(ev, ea);
        worst_joint = j;
        worst_acc = ea > ev;
        worst_figure = worst_acc ? peaks.acceleration : peaks.velocity;
        worst_limit = worst_acc ? a_lim : v_lim;
      }
    }
    return worst;
  };
  if (excess(T0) <= 1.0 + kSlack) return 0.0;
  if (cfg_.segment_limits == SegmentLimitPolicy::kReject) {
    reject(
        "the join from the current desired state to points[%zu] of joint '%s' (%.4g s): %s %.4g %s exceeds the "
        "limit %.4g %s",
        first, cfg_.joint_names[worst_joint].c_str(), T0, worst_acc ? "acceleration" : "velocity", worst_figure,
        worst_acc ? "rad/s^2" : "rad/s", worst_limit, worst_acc ? "rad/s^2" : "rad/s");
    return -1.0;
  }
  double T = T0;
  for (std::size_t j = 0; j < n_; ++j) {
    if (!traj.commanded[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    double d = joinTarget(traj, j, first).p - from.q[jj];
    if (continuous_[j]) d = std::remainder(d, kTwoPi);
    T = std::max(
        {T, 1.875 * std::abs(d) / cfg_.max_velocity[jj], std::sqrt(5.7735 * std::abs(d) / cfg_.max_acceleration[jj])});
  }
  for (int it = 0; it < kMaxIterations && excess(T) > 1.0 + kSlack; ++it) T *= kGrowth;
  return T - T0;
}

void TrajectoryFollower::activate(const DesiredJointState& from, double t_eff, double start, double delay) {
  const std::size_t m = active_.num_points;
  first_ = firstRemaining(active_, start, t_eff);  // points in the past are dropped before any delay
  for (std::size_t k = 0; k < m; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    abs_time_[kk] = start + delay + active_.time_from_start[kk];
  }
  t0_ = t_eff;
  t_first_ = abs_time_[static_cast<Eigen::Index>(first_)];
  t_end_ = abs_time_[static_cast<Eigen::Index>(m - 1)];

  // Continuous joints: shift the joint's whole trajectory by 2πk so the join takes the short way.
  for (std::size_t j = 0; j < n_; ++j) {
    if (!active_.commanded[j] || !continuous_[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    const double shift = shortWayShift(from.q[jj], active_.positions(jj, static_cast<Eigen::Index>(first_)));
    if (shift != 0.0) active_.positions.row(jj).head(static_cast<Eigen::Index>(m)).array() += shift;
  }

  // Joints the trajectory does not name: stop smoothly and hold.
  double T_stop = cfg_.stop_min_duration;
  for (std::size_t j = 0; j < n_; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const KnotState s0{from.q[jj], from.dq[jj], from.ddq[jj]};
    follow_[j] = active_.commanded[j];
    if (!follow_[j]) {
      stop_[j] = stopOf(j, s0);
      T_stop = std::max(T_stop, stop_[j].duration());
      continue;
    }
    join_[j] = fitSegment(SplineKind::kQuintic, s0, joinTarget(active_, j, first_), t_first_ - t0_);
    const KnotState last = knotOf(active_, j, m - 1);
    tail_[j] = active_.kind == SplineKind::kLinear ? holdProfile(last.p) : stopOf(j, last);
  }
  stop_end_ = t0_ + T_stop;
  mode_ = FollowerMode::kTrajectory;
}

void TrajectoryFollower::advance(double t) {
  if (has_pending_ && t >= pending_.start_time) {
    const double start = pending_.start_time;
    preemptActive("preempted: trajectory %llu started", static_cast<unsigned long long>(pending_.id));
    evaluate(start, scratch_);  // the current plan, spliced at the start time
    active_.swap(pending_);
    has_pending_ = false;
    activate(scratch_, start, start, pending_delay_);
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
    case FollowerMode::kStreaming: return std::max(t_end_, stop_end_);
    case FollowerMode::kStopping:
    case FollowerMode::kHold: return stop_end_;
  }
  return stop_end_;
}

void TrajectoryFollower::stop(double t) {
  advance(t);
  discardQueued("preempted before its start: stop requested");
  evaluate(t, scratch_);
  planStop(t, scratch_);
  stale_ = false;
  preemptActive("preempted: stop requested");
}

CommandStatus TrajectoryFollower::setTrajectory(const TrajectoryBuffer& traj, double t) {
  advance(t);
  if (!traj.sameShape(active_)) {
    reject("trajectory buffer shape %zu joints x %zu points, expected %zu x %zu", traj.numJoints(), traj.capacity(), n_,
           cfg_.max_points);
    return CommandStatus::kRejectedShape;
  }
  if (!traj.validated) {
    reject("trajectory buffer was not validated by prepare()");
    return CommandStatus::kRejectedNotValidated;
  }
  const std::size_t m = traj.num_points;
  if (m == 0) {
    discardQueued("preempted before its start: empty trajectory (stop)");
    evaluate(t, scratch_);
    planStop(t, scratch_);
    stale_ = false;
    preemptActive("preempted: empty trajectory (stop)");
    return CommandStatus::kStopping;
  }
  const double start = traj.start_time > 0.0 ? traj.start_time : t;
  const double t_eff = std::max(start, t);
  const double last = start + traj.time_from_start[static_cast<Eigen::Index>(m - 1)];
  if (last <= t_eff + kTimeEpsilon) {
    reject("all %zu points lie in the past: the last is %.6f s before the time it would take effect", m, t_eff - last);
    return CommandStatus::kRejectedAllInPast;
  }
  // The join starts from the current plan's desired state at t_eff (for a queued trajectory: at its start,
  // which nothing but a newer command, a stop or an abort — each of which discards it — can change).
  evaluate(t_eff, scratch_);
  const double delay = joinDelay(traj, start, t_eff, scratch_);
  if (delay < 0.0) return CommandStatus::kRejectedLimits;
  if (t_eff > t) {
    discardQueued("preempted before its start: replaced by trajectory %llu", static_cast<unsigned long long>(traj.id));
    pending_.copyFrom(traj);
    pending_.start_time = start;
    pending_delay_ = delay;
    has_pending_ = true;
    if (mode_ == FollowerMode::kStreaming) mode_ = FollowerMode::kTrajectory;  // watchdog off
    stale_ = false;
    return CommandStatus::kQueued;
  }
  discardQueued("preempted before its start: replaced by trajectory %llu", static_cast<unsigned long long>(traj.id));
  preemptActive("preempted: replaced by trajectory %llu", static_cast<unsigned long long>(traj.id));
  active_.copyFrom(traj);
  activate(scratch_, t, start, delay);
  stale_ = false;
  result_ = GoalResult{};
  result_.state = GoalState::kActive;
  result_.trajectory_id = active_.id;
  return CommandStatus::kAccepted;
}

// Horizon of a streamed setpoint: the shortest T on a geometric grid (factor kHorizonGrowth) from
// max(time_from_start, stream_min_horizon, max_j |Δq_j| / v_max_j) whose quintic join (from the current
// desired state to the setpoint, end velocity the setpoint's when `with_velocity`, else 0, end acceleration 0)
// keeps every joint within its velocity and acceleration limits, checked at kHorizonSamples points against
// limits kMargin below the configured ones, so that what the samples miss stays within them. A start state
// already beyond a limit relaxes that limit to it, never more: each replan is at most as fast as the last,
// so the stream cannot ratchet itself above the limits. Unlike a rest-to-rest estimate, this does not slow
// down a joint that is already moving towards the target, so re-sending the same target does not stretch the
// motion. Returns −T (the longest tried) when no T on the grid fits (a setpoint velocity that cannot be met
// from here, e.g. a target behind the arm that it must pass at full speed).
double TrajectoryFollower::streamHorizon(const StreamSetpoint& sp, const DesiredJointState& from,
                                         bool with_velocity) const {
  constexpr double kHorizonGrowth = 1.15;
  constexpr int kHorizonSamples = 32;
  constexpr int kMaxIterations = 60;
  constexpr double kMargin = 0.01;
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
      const KnotState s1{target, with_velocity ? sp.velocities[jj] : 0.0, 0.0};
      const double v_lim = std::max((1.0 - kMargin) * cfg_.max_velocity[jj], std::abs(s0.v)) * (1.0 + 1e-9);
      const double a_lim = std::max((1.0 - kMargin) * cfg_.max_acceleration[jj], std::abs(s0.a)) * (1.0 + 1e-9);
      const SplinePeaks peaks = splinePeaks(fitSegment(SplineKind::kQuintic, s0, s1, T), kHorizonSamples);
      feasible = peaks.velocity <= v_lim && peaks.acceleration <= a_lim;
    }
    if (feasible) return T;
  }
  return -T / kHorizonGrowth;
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
      reject("setpoint joint '%s': velocity %g exceeds the limit %g", cfg_.joint_names[j].c_str(), sp.velocities[jj],
             cfg_.max_velocity[jj]);
      return CommandStatus::kRejectedInvalid;
    }
  }

  evaluate(t, scratch_);
  // A setpoint velocity that no horizon can meet within the limits is dropped: the plan comes to rest at the
  // setpoint instead (the next setpoint replans from there), rather than running past the limits.
  bool with_velocity = sp.has_velocities;
  double T = streamHorizon(sp, scratch_, with_velocity);
  if (T < 0.0 && with_velocity) {
    with_velocity = false;
    T = streamHorizon(sp, scratch_, false);
  }
  T = std::abs(T);
  // A one-point trajectory starting now (the join segment does all the work).
  active_.id = 0;
  active_.validated = true;
  active_.start_time = t;
  active_.kind = with_velocity ? SplineKind::kCubic : SplineKind::kLinear;
  active_.num_points = 1;
  active_.time_from_start[0] = T;
  active_.positions.col(0) = sp.positions;
  if (with_velocity) {
    active_.velocities.col(0) = sp.velocities;
  } else {
    active_.velocities.col(0).setZero();
  }
  active_.accelerations.col(0).setZero();
  std::fill(active_.commanded.begin(), active_.commanded.end(), 1);
  discardQueued("preempted before its start: streaming started");
  preemptActive("preempted: streaming started");
  activate(scratch_, t, t, 0.0);  // streamHorizon already fits the join to the limits
  mode_ = FollowerMode::kStreaming;
  last_setpoint_t_ = t;
  stale_ = false;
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
  ToleranceViolation v;
  if (t <= t_end_) {  // path tolerances
    if (findPathViolation(tol, q, dq, scratch_.q, scratch_.dq, follow_, continuous_, v)) {
      abortGoal(result_, v.velocity ? GoalFault::kPathVelocity : GoalFault::kPathPosition, v,
                cfg_.joint_names[v.joint].c_str());
      ended_.record(result_);
      abortQueued();          // the stop discards a queued trajectory: it ends aborted too, under its own id
      planStop(t, scratch_);  // decelerate from the current desired state
    }
    return result_.state;
  }
  // Goal: within tolerance of the last point, at rest; a joint not there yet aborts after goal_time.
  const auto last = static_cast<Eigen::Index>(active_.num_points - 1);
  if (findGoalMiss(tol, q, dq, active_.positions.col(last), follow_, continuous_, v)) {
    if (t > t_end_ + tol.goal_time) {
      abortGoal(result_, GoalFault::kGoalTimeExceeded, v, cfg_.joint_names[v.joint].c_str());
      ended_.record(result_);
    }
    return result_.state;  // still active (within the goal time) or aborted
  }
  succeedGoal(result_, t - t_end_);
  ended_.record(result_);
  return result_.state;
}

}  // namespace compliant
