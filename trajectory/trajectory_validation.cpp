#include "compliant/trajectory/trajectory_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace compliant {
namespace {

bool finite(double x) { return std::isfinite(x); }

std::string fieldsOf(const JointTrajectoryPoint& p) {
  std::string s = "positions";
  if (!p.velocities.empty()) s += "+velocities";
  if (!p.accelerations.empty()) s += "+accelerations";
  return s;
}

constexpr int kLimitSamples = 64;  // per segment, for the peak velocity and acceleration of its spline

// The time scale s ≥ 1 a segment needs for its peak |v| and |a| (joint j) to fit the limits, with the
// figure that decides it. A uniform time scale maps v → v/s and a → a/s², so s = max(v/v_max, √(a/a_max)).
struct SegmentNeed {
  double scale = 1.0;
  double figure = 0.0;  // the peak that sets `scale`
  bool acceleration = false;
};

SegmentNeed segmentNeed(const Polynomial& poly, bool check_acceleration, double v_max, double a_max) {
  const SplinePeaks peaks = splinePeaks(poly, kLimitSamples);
  const double v_peak = peaks.velocity, a_peak = peaks.acceleration;
  SegmentNeed need;
  need.scale = v_peak / v_max;
  need.figure = v_peak;
  if (check_acceleration && std::sqrt(a_peak / a_max) > need.scale) {
    need.scale = std::sqrt(a_peak / a_max);
    need.figure = a_peak;
    need.acceleration = true;
  }
  need.scale = std::max(need.scale, 1.0);
  return need;
}

// Checks every segment of the filled buffer against the limits; scales the buffer when allowed. Returns the
// reason on rejection. (The join from the arm's desired state to the first point is the follower's: only it
// knows that state, when the trajectory takes effect.)
std::string applyLimits(const FollowerConfig& cfg, TrajectoryBuffer& out, double& time_scale) {
  constexpr double kSlack = 1e-9;  // relative: a trajectory planned exactly at the limit passes
  const std::size_t np = out.num_points;
  const std::size_t n = out.numJoints();
  const bool acc = out.kind != SplineKind::kLinear;
  SegmentNeed worst;
  std::size_t worst_joint = 0, worst_segment = 0;  // segment k ends at point k
  auto consider = [&](const SegmentNeed& need, std::size_t j, std::size_t k) {
    if (need.scale > worst.scale) {
      worst = need;
      worst_joint = j;
      worst_segment = k;
    }
  };
  auto knot = [&](Eigen::Index j, Eigen::Index k) {
    KnotState s;
    s.p = out.positions(j, k);
    if (out.kind != SplineKind::kLinear) s.v = out.velocities(j, k);
    if (out.kind == SplineKind::kQuintic) s.a = out.accelerations(j, k);
    return s;
  };
  for (std::size_t j = 0; j < n; ++j) {
    if (!out.commanded[j]) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    const double v_max = cfg.max_velocity[jj], a_max = cfg.max_acceleration[jj];
    for (std::size_t k = 1; k < np; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const double T = out.time_from_start[kk] - out.time_from_start[kk - 1];
      consider(segmentNeed(fitSegment(out.kind, knot(jj, kk - 1), knot(jj, kk), T), acc, v_max, a_max), j, k);
    }
  }
  time_scale = 1.0;
  if (worst.scale <= 1.0 + kSlack) return {};
  if (cfg.segment_limits != SegmentLimitPolicy::kTimeScale) {
    const auto jj = static_cast<Eigen::Index>(worst_joint);
    std::ostringstream s;
    s << "points[" << worst_segment - 1 << "]->points[" << worst_segment << "] of joint '"
      << cfg.joint_names[worst_joint] << "': ";
    if (worst.acceleration) {
      s << "acceleration " << worst.figure << " rad/s^2 exceeds the limit " << cfg.max_acceleration[jj] << " rad/s^2";
    } else {
      s << "velocity " << worst.figure << " rad/s exceeds the limit " << cfg.max_velocity[jj] << " rad/s";
    }
    s << " (" << worst.scale << " times slower would fit)";
    return s.str();
  }
  // Uniform time scaling: p_s(t) = p(t/s) is the same spline with times × s, v / s, a / s².
  const double sc = worst.scale * (1.0 + kSlack);
  const auto m = static_cast<Eigen::Index>(np);
  out.time_from_start.head(m) *= sc;
  out.velocities.leftCols(m) /= sc;
  out.accelerations.leftCols(m) /= sc * sc;
  time_scale = sc;
  return {};
}

}  // namespace

FollowerConfig checkedConfig(FollowerConfig c) {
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
      throw TrajectoryError(std::string("FollowerConfig.") + field + ": expected size " + std::to_string(n) + ", got " +
                            std::to_string(v.size()));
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
      throw TrajectoryError("FollowerConfig.lower_limits/upper_limits" + who + ": expected lower <= upper");
    if (!(c.max_velocity[i] > 0.0) || !finite(c.max_velocity[i]))
      throw TrajectoryError("FollowerConfig.max_velocity" + who + ": expected finite > 0");
    if (!(c.max_acceleration[i] > 0.0) || !finite(c.max_acceleration[i]))
      throw TrajectoryError("FollowerConfig.max_acceleration" + who + ": expected finite > 0");
  }
  if (c.max_points < 1) throw TrajectoryError("FollowerConfig.max_points: expected >= 1, got 0");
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
                            ": expected finite values >= 0");
  };
  tol(t.path_position, "path_position");
  tol(t.path_velocity, "path_velocity");
  tol(t.goal_position, "goal_position");
  tol(t.goal_velocity, "goal_velocity");
  if (!(t.goal_time >= 0.0)) throw TrajectoryError("FollowerConfig.default_tolerances.goal_time: expected >= 0");
  return c;
}

Validation prepareTrajectory(const FollowerConfig& cfg, const JointTrajectory& in, TrajectoryBuffer& out) {
  const std::size_t n = cfg.joint_names.size();
  out.clear();
  auto fail = [&out](const std::string& why) {
    out.clear();
    return Validation{false, why};
  };
  if (out.numJoints() != n || out.capacity() != cfg.max_points) {
    std::ostringstream s;
    s << "buffer shape: expected " << n << " joints x " << cfg.max_points << " points, got " << out.numJoints() << " x "
      << out.capacity() << " (use makeBuffer())";
    return fail(s.str());
  }
  const std::size_t m = in.joint_names.size();
  const std::size_t np = in.points.size();
  if (!finite(in.start_time) || in.start_time < 0.0)
    return fail("start_time: expected finite >= 0 (0 = now), got " + std::to_string(in.start_time));

  // Joint names → follower index.
  std::vector<std::size_t> index(m);
  if (m == 0 && np > 0) return fail("joint_names: empty, but the trajectory has points");
  for (std::size_t i = 0; i < m; ++i) {
    const auto it = std::find(cfg.joint_names.begin(), cfg.joint_names.end(), in.joint_names[i]);
    if (it == cfg.joint_names.end())
      return fail("joint_names[" + std::to_string(i) + "]: unknown joint '" + in.joint_names[i] + "'");
    for (std::size_t k = 0; k < i; ++k)
      if (in.joint_names[k] == in.joint_names[i])
        return fail("joint_names: duplicate joint '" + in.joint_names[i] + "'");
    index[i] = static_cast<std::size_t>(it - cfg.joint_names.begin());
  }
  if (np > cfg.max_points)
    return fail("points: " + std::to_string(np) + " exceed the capacity of " + std::to_string(cfg.max_points));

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
      return fail(at + ".time_from_start: expected finite >= 0, got " + std::to_string(p.time_from_start));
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
      if (!cfg.continuous[j] && (p.positions[i] < cfg.lower_limits[ji] || p.positions[i] > cfg.upper_limits[ji])) {
        std::ostringstream s;
        s << at << ".positions" << who << ": " << p.positions[i] << " outside the limits [" << cfg.lower_limits[ji]
          << ", " << cfg.upper_limits[ji] << "]";
        return fail(s.str());
      }
      if (has_v && std::abs(p.velocities[i]) > cfg.max_velocity[ji]) {
        std::ostringstream s;
        s << at << ".velocities" << who << ": |" << p.velocities[i] << "| exceeds the limit " << cfg.max_velocity[ji];
        return fail(s.str());
      }
    }
  }

  // Tolerances: defaults, then per-joint overrides.
  out.tolerances.path_position = cfg.default_tolerances.path_position;
  out.tolerances.path_velocity = cfg.default_tolerances.path_velocity;
  out.tolerances.goal_position = cfg.default_tolerances.goal_position;
  out.tolerances.goal_velocity = cfg.default_tolerances.goal_velocity;
  out.tolerances.goal_time = cfg.default_tolerances.goal_time;
  auto overrides = [&](const std::vector<JointTolerance>& list, Eigen::VectorXd& pos, Eigen::VectorXd& vel,
                       const char* field) -> std::string {
    for (const JointTolerance& t : list) {
      const auto it = std::find(cfg.joint_names.begin(), cfg.joint_names.end(), t.name);
      if (it == cfg.joint_names.end()) return std::string(field) + ": unknown joint '" + t.name + "'";
      if (!finite(t.position) || !finite(t.velocity) || t.position < 0.0 || t.velocity < 0.0)
        return std::string(field) + " of joint '" + t.name + "': expected finite values >= 0";
      const auto j = it - cfg.joint_names.begin();
      pos[j] = t.position;
      vel[j] = t.velocity;
    }
    return {};
  };
  std::string why =
      overrides(in.path_tolerance, out.tolerances.path_position, out.tolerances.path_velocity, "path_tolerance");
  if (!why.empty()) return fail(why);
  why = overrides(in.goal_tolerance, out.tolerances.goal_position, out.tolerances.goal_velocity, "goal_tolerance");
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
  Validation result;
  if (cfg.segment_limits != SegmentLimitPolicy::kUnchecked) why = applyLimits(cfg, out, result.time_scale);
  if (!why.empty()) return fail(why);
  out.validated = true;
  return result;
}

}  // namespace compliant
