// Splines: boundary conditions of each segment kind, finite-difference consistency of the derivatives,
// the stop-to-rest curve, and continuity (C0 / C1 / C2 as promised) at the knots of sampled trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compliant/trajectory/spline.hpp"
#include "follower_fixture.hpp"

namespace compliant {
namespace {

KnotState randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  return {u(rng), u(rng), 3.0 * u(rng)};
}

class SplineKinds : public ::testing::TestWithParam<SplineKind> {};

TEST_P(SplineKinds, BoundaryConditionsAtRandomSegments) {
  const SplineKind kind = GetParam();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> dur(0.01, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const KnotState s0 = randomState(rng), s1 = randomState(rng);
    const double T = dur(rng);
    const Polynomial p = fitSegment(kind, s0, s1, T);
    const KnotState a = p.evaluate(0.0), b = p.evaluate(T);
    const double tol = 1e-9 * (1.0 + 1.0 / (T * T));
    EXPECT_NEAR(a.p, s0.p, tol);
    EXPECT_NEAR(b.p, s1.p, tol);
    if (kind == SplineKind::kLinear) {
      EXPECT_NEAR(a.v, (s1.p - s0.p) / T, tol);
      EXPECT_NEAR(b.a, 0.0, tol);
    } else {
      EXPECT_NEAR(a.v, s0.v, tol);
      EXPECT_NEAR(b.v, s1.v, tol);
    }
    if (kind == SplineKind::kQuintic) {
      EXPECT_NEAR(a.a, s0.a, tol);
      EXPECT_NEAR(b.a, s1.a, tol);
    }
  }
}

TEST_P(SplineKinds, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dur(0.2, 2.0), frac(0.05, 0.95);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const double T = dur(rng);
    const Polynomial p = fitSegment(GetParam(), randomState(rng), randomState(rng), T);
    const double t = frac(rng) * T;
    const KnotState m = p.evaluate(t - h), c = p.evaluate(t), q = p.evaluate(t + h);
    EXPECT_NEAR(c.v, (q.p - m.p) / (2 * h), 1e-5 * (1 + std::abs(c.v)));
    EXPECT_NEAR(c.a, (q.v - m.v) / (2 * h), 1e-4 * (1 + std::abs(c.a)));
  }
}

INSTANTIATE_TEST_SUITE_P(All, SplineKinds,
                         ::testing::Values(SplineKind::kLinear, SplineKind::kCubic, SplineKind::kQuintic),
                         [](const auto& param_info) { return std::string(toString(param_info.param)); });

TEST(Spline, DegenerateDurationHoldsEnd) {
  const Polynomial p = fitSegment(SplineKind::kQuintic, {0, 1, 1}, {2, 0, 0}, 0.0);
  const KnotState s = p.evaluate(0.5);
  EXPECT_EQ(s.p, 2.0);
  EXPECT_EQ(s.v, 0.0);
  EXPECT_EQ(s.a, 0.0);
}

TEST(Spline, StopToRestStartsAtStateEndsAtRestWithinAccelerationBound) {
  std::mt19937 rng(3);
  const double a_max = 10.0, t_min = 0.05;
  for (int i = 0; i < 1000; ++i) {
    const KnotState s0 = randomState(rng);
    const double T = stopDuration(s0, a_max, t_min);
    ASSERT_GE(T, t_min);
    const Polynomial p = fitStopToRest(s0, T);
    const KnotState a = p.evaluate(0.0), b = p.evaluate(T);
    EXPECT_NEAR(a.p, s0.p, 1e-12);
    EXPECT_NEAR(a.v, s0.v, 1e-12);
    EXPECT_NEAR(a.a, s0.a, 1e-12);
    EXPECT_NEAR(b.v, 0.0, 1e-9);
    EXPECT_NEAR(b.a, 0.0, 1e-8);
    EXPECT_NEAR(b.p, s0.p + s0.v * T / 2 + s0.a * T * T / 12, 1e-9);
    double peak = 0.0;
    for (int k = 0; k <= 200; ++k) peak = std::max(peak, std::abs(p.evaluate(T * k / 200.0).a));
    EXPECT_LE(peak, std::max(a_max, std::abs(s0.a) + a_max / 2) + 1e-9);
    const KnotState held = p.evaluateHeld(T + 1.0);
    EXPECT_EQ(held.v, 0.0);
    EXPECT_NEAR(held.p, b.p, 1e-12);
  }
}

// Issue 19 item 4: the follower's stop. From any state within the limits it starts continuous, ends at rest,
// stays within the velocity and acceleration limits (or the start's, when beyond them) and stops within what
// bang-bang deceleration at a_max needs plus the jerk ramps' share.
TEST(Spline, JerkLimitedStopStaysWithinTheLimitsAndNearTheLeastDistance) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> vel(-1.4, 1.4), acc(-10.0, 10.0);
  const double v_max = 1.4, a_max = 10.0, jerk = 800.0;
  for (int i = 0; i < 2000; ++i) {
    const KnotState s0{0.3, i == 0 ? 0.0 : vel(rng), i == 1 ? 0.0 : acc(rng)};
    const StopProfile stop = planStopToRest(s0, v_max, a_max, jerk);
    const double T = stop.duration();
    const KnotState a = stop.evaluateHeld(0.0);
    EXPECT_NEAR(a.p, s0.p, 1e-12);
    EXPECT_NEAR(a.v, s0.v, 1e-12);
    EXPECT_NEAR(a.a, s0.a, 1e-12);
    double peak_v = 0.0, peak_a = 0.0, dv = 0.0, prev_v = s0.v;
    for (int k = 0; k <= 2000; ++k) {
      const KnotState s = stop.evaluateHeld(T * k / 2000.0);
      peak_v = std::max(peak_v, std::abs(s.v));
      peak_a = std::max(peak_a, std::abs(s.a));
      dv = std::max(dv, std::abs(s.v - prev_v));
      prev_v = s.v;
    }
    const KnotState end = stop.evaluateHeld(T * (1 - 1e-12));
    EXPECT_NEAR(end.v, 0.0, 1e-6);
    EXPECT_NEAR(end.a, 0.0, 1e-6);
    EXPECT_LE(peak_v, std::max(v_max, std::abs(s0.v)) + 1e-9);
    EXPECT_LE(peak_a, std::max(a_max, std::abs(s0.a)) + 1e-9);
    EXPECT_LE(dv, a_max * T / 2000.0 * 1.01 + 1e-12) << "continuous velocity";
    const KnotState held = stop.evaluateHeld(T + 1.0);
    EXPECT_EQ(held.v, 0.0);
    EXPECT_EQ(held.a, 0.0);
    EXPECT_NEAR(held.p, end.p, 1e-9);
    // Travel: an acceleration along the motion ramps out first (a0/jerk, adding a0²/(2·jerk) of velocity), then
    // the deceleration at a_max, entered and left along jerk ramps (a_max/jerk in all).
    const double a_along = s0.v * s0.a > 0.0 || s0.v == 0.0 ? std::abs(s0.a) : 0.0;
    const double v_peak = std::abs(s0.v) + a_along * a_along / (2 * jerk);
    const double bound = v_peak * a_along / jerk + v_peak * v_peak / (2 * a_max) + v_peak * a_max / (2 * jerk);
    EXPECT_LE(std::abs(held.p - s0.p), bound + 1e-9) << s0.v << " " << s0.a;
  }
}

// Continuity of sampled trajectories at the knots: left and right limits agree in p (all kinds),
// v (cubic, quintic) and a (quintic); and the knot values are those given.
class KnotContinuity : public ::testing::TestWithParam<SplineKind> {};

TEST_P(KnotContinuity, AtRandomKnots) {
  const SplineKind kind = GetParam();
  const FollowerConfig cfg = test::makeConfig(3, 20);
  std::mt19937 rng(11);
  const double eps = 1e-7;
  for (int trial = 0; trial < 20; ++trial) {
    TrajectoryFollower f(cfg);
    TrajectoryBuffer buf = f.makeBuffer();
    const JointTrajectory jt = test::randomTrajectory(cfg, 10, rng, kind);
    ASSERT_TRUE(f.prepare(jt, buf).ok);
    f.reset(Eigen::VectorXd::Zero(3), 0.0);
    ASSERT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted);
    DesiredJointState l = f.makeDesired(), r = f.makeDesired(), at = f.makeDesired();
    for (std::size_t k = 0; k + 1 < jt.points.size(); ++k) {  // the last knot is followed by the hold
      const double tk = jt.points[k].time_from_start;
      f.sample(tk - eps, l);
      f.sample(tk, at);
      f.sample(tk + eps, r);
      for (Eigen::Index j = 0; j < 3; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        EXPECT_NEAR(at.q[j], jt.points[k].positions[jj], 1e-9);
        EXPECT_NEAR(l.q[j], r.q[j], 1e-4) << "C0 at knot " << k;
        if (kind != SplineKind::kLinear) {
          EXPECT_NEAR(at.dq[j], jt.points[k].velocities[jj], 1e-9);
          EXPECT_NEAR(l.dq[j], r.dq[j], 1e-3) << "C1 at knot " << k;
        }
        if (kind == SplineKind::kQuintic) {
          EXPECT_NEAR(at.ddq[j], jt.points[k].accelerations[jj], 1e-7);
          EXPECT_NEAR(l.ddq[j], r.ddq[j], 1e-2) << "C2 at knot " << k;
        }
      }
    }
    // The follower is pure in t between commands: sampled times above went back and forth.
  }
}

INSTANTIATE_TEST_SUITE_P(All, KnotContinuity,
                         ::testing::Values(SplineKind::kLinear, SplineKind::kCubic, SplineKind::kQuintic),
                         [](const auto& param_info) { return std::string(toString(param_info.param)); });

}  // namespace
}  // namespace compliant
