// Issue 19 item 4: the stop after a stream. A streamed sine, then silence: the watchdog's stop must keep
// q* within the velocity and acceleration limits and bring it to rest about the physically least distance
// v²/(2·a_max) from where q* was when the stream went stale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "follower_fixture.hpp"

namespace compliant {
namespace {

using test::kDt;

struct StopRun {
  double peak_v_ratio = 0.0, peak_a_ratio = 0.0;
  double q_stale = 0.0, v_stale = 0.0, a_stale = 0.0, q_rest = 0.0, t_stale = -1.0, t_rest = -1.0;
};

StopRun streamThenStop(double amplitude, double hz, double lookahead, double stop_at, double rate_hz, bool with_vel) {
  FollowerConfig cfg = test::makeConfig(1, 20);
  cfg.max_velocity[0] = 1.3963;
  cfg.max_acceleration[0] = 10.0;
  cfg.stream_timeout = 0.1;
  TrajectoryFollower f(cfg);
  DesiredJointState d = f.makeDesired();
  StreamSetpoint sp = f.makeSetpoint();
  sp.has_velocities = with_vel;
  sp.time_from_start = lookahead;
  const double w = 2 * M_PI * hz;
  const int every = static_cast<int>(std::lround(1.0 / (rate_hz * kDt)));
  StopRun r;
  for (int k = 0; k * kDt < stop_at + 1.5; ++k) {
    const double t = k * kDt;
    if (t < stop_at && k % every == 0) {
      sp.positions[0] = amplitude * std::sin(w * (t + lookahead));
      sp.velocities[0] = std::min(1.3963, std::max(-1.3963, amplitude * w * std::cos(w * (t + lookahead))));
      EXPECT_EQ(f.setSetpoint(sp, t), CommandStatus::kAccepted) << f.lastRejection();
    }
    f.sample(t, d);
    r.peak_v_ratio = std::max(r.peak_v_ratio, std::abs(d.dq[0]) / cfg.max_velocity[0]);
    r.peak_a_ratio = std::max(r.peak_a_ratio, std::abs(d.ddq[0]) / cfg.max_acceleration[0]);
    if (r.t_stale < 0 && f.streamStale()) {
      r.t_stale = t;
      r.q_stale = d.q[0];
      r.v_stale = d.dq[0];
      r.a_stale = d.ddq[0];
    }
    if (r.t_stale >= 0 && r.t_rest < 0 && d.dq[0] == 0.0) r.t_rest = t;
    r.q_rest = d.q[0];
  }
  return r;
}

// The least distance a joint at velocity v can stop in with deceleration a_max, v²/(2·a_max), with what the
// follower's jerk-limited ramps add (a_max reached in stop_min_duration / 4 = 12.5 ms: jerk 800 rad/s³): an
// acceleration a along the motion ramps out first, then the deceleration is entered and left along ramps.
double stoppingBound(double v, double a, double a_max) {
  const double jerk = a_max / 0.0125;
  const double a_along = v * a > 0.0 ? std::abs(a) : 0.0;
  const double v_peak = std::abs(v) + a_along * a_along / (2 * jerk);
  return v_peak * a_along / jerk + v_peak * v_peak / (2 * a_max) + v_peak * a_max / (2 * jerk) + 1e-6;
}

// 0.3 rad / 0.5 Hz, 500 Hz setpoints with velocities, each 0.2 s ahead (as examples/02_streaming.cpp); the
// stream stops with its last setpoint at the sine's fastest point. Before: the stop ran 0.066 rad past the
// stale point (bar 0.05; the quartic stop travels 0.75·v²/a_max).
TEST(StreamStop, SineStoppedAtItsFastestPointRestsNearWhereItWentStale) {
  const StopRun r = streamThenStop(0.3, 0.5, 0.2, 1.8, 500.0, true);
  ASSERT_GT(r.t_stale, 0.0);
  ASSERT_GT(r.t_rest, r.t_stale);
  EXPECT_GT(std::abs(r.v_stale), 0.8) << "stale at speed";
  EXPECT_LE(r.peak_v_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.peak_a_ratio, 1.0 + 1e-9);
  EXPECT_LE(std::abs(r.q_rest - r.q_stale), 0.05);
  EXPECT_LE(std::abs(r.q_rest - r.q_stale), stoppingBound(r.v_stale, r.a_stale, 10.0));
}

// Every mix of amplitude, frequency, lookahead, rate and velocities: never above a limit, and the stop is
// near-minimal. Before: a 0.3 rad / 1 Hz sine (1.9 rad/s asked of a 1.4 rad/s joint) with velocities ran q̇*
// up to 5.3x the velocity limit (each replan relaxed the limit to the velocity the last one reached), and the
// stop's distance was 0.75·v²/a_max.
TEST(StreamStop, EveryStreamStopsWithinTheLimitsNearTheLeastDistance) {
  for (double amplitude : {0.1, 0.3})
    for (double hz : {0.5, 0.8, 1.0})
      for (double lookahead : {0.0, 0.05, 0.2})
        for (double rate : {500.0, 100.0})
          for (bool with_vel : {true, false}) {
            const StopRun r = streamThenStop(amplitude, hz, lookahead, 1.8, rate, with_vel);
            SCOPED_TRACE(::testing::Message() << amplitude << " rad, " << hz << " Hz, lookahead " << lookahead << " s, "
                                              << rate << " Hz, velocities " << with_vel);
            ASSERT_GT(r.t_stale, 0.0);
            EXPECT_LE(r.peak_v_ratio, 1.0 + 1e-9);
            EXPECT_LE(r.peak_a_ratio, 1.0 + 1e-9);
            EXPECT_LE(std::abs(r.q_rest - r.q_stale), stoppingBound(r.v_stale, r.a_stale, 10.0));
          }
}

}  // namespace
}  // namespace compliant
