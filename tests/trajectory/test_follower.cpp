// TrajectoryFollower behaviour: replacement (past / now / future start, all points in the past, empty,
// partial), tolerances, streaming and its watchdog, bad input, continuous joints.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "follower_fixture.hpp"

namespace compliant {
namespace {

using test::kDt;
using test::makeConfig;
using test::makeTrajectory;
using test::maxDiff;

// Runs the follower over [t0, t1) at kDt and returns the largest per-cycle change of q*, q̇* and q̈*
// (a step would show as a change far above what the limits allow in one cycle).
struct Jumps {
  double dq_per_cycle = 0.0;   // max |Δq*|  [rad]
  double ddq_per_cycle = 0.0;  // max |Δq̇*| [rad/s]
  double peak_velocity = 0.0;
  double peak_acceleration = 0.0;
};
Jumps run(TrajectoryFollower& f, double t0, double t1, DesiredJointState* last = nullptr) {
  DesiredJointState prev = f.makeDesired(), cur = f.makeDesired();
  f.sample(t0, prev);
  Jumps j;
  for (double t = t0 + kDt; t < t1; t += kDt) {
    f.sample(t, cur);
    j.dq_per_cycle = std::max(j.dq_per_cycle, (cur.q - prev.q).cwiseAbs().maxCoeff());
    j.ddq_per_cycle = std::max(j.ddq_per_cycle, (cur.dq - prev.dq).cwiseAbs().maxCoeff());
    j.peak_velocity = std::max(j.peak_velocity, cur.dq.cwiseAbs().maxCoeff());
    j.peak_acceleration = std::max(j.peak_acceleration, cur.ddq.cwiseAbs().maxCoeff());
    prev = cur;
  }
  if (last) *last = prev;
  return j;
}

class FollowerTest : public test::FollowerFixture {
 protected:
  DesiredJointState before = f.makeDesired();

  // Starts `ref` (a follower of cfg) on A at t = 0: the reference f is compared with.
  void followA(TrajectoryFollower& ref) const {
    TrajectoryBuffer ref_buf = ref.makeBuffer();
    ASSERT_TRUE(ref.prepare(trajectoryA(), ref_buf).ok);
    ref.setTrajectory(ref_buf, 0.0);
  }
};

// ---- Replacement ---------------------------------------------------------------------------------

TEST_F(FollowerTest, ReplacementNowJoinsFromCurrentDesiredState) {
  send(trajectoryA(), 0.0);
  f.sample(0.5, before);
  ASSERT_GT(before.dq.cwiseAbs().maxCoeff(), 0.1);  // really moving
  send(makeTrajectory(cfg, {0.5, 1.0}, {{-1, -1, -1}, {-2, 1, 0}}, true, true), 0.5);
  f.sample(0.5, d);
  EXPECT_LT(maxDiff(before, d), 1e-12) << "q*, q̇*, q̈* continuous at the replacement";
  f.sample(1.0, d);
  EXPECT_NEAR(d.q[0], -1.0, 1e-9);
  f.sample(1.5, d);
  EXPECT_NEAR(d.q[0], -2.0, 1e-9);
  EXPECT_NEAR(d.q[1], 1.0, 1e-9);
  const Jumps j = run(f, 0.4, 2.0);
  EXPECT_LT(j.ddq_per_cycle, 0.1);
}

TEST_F(FollowerTest, ReplacementStartInThePastDropsPastPoints) {
  send(trajectoryA(), 0.0);
  f.sample(0.5, before);
  // start 0.3: points at 0.4 (past, dropped), 0.7 and 1.1.
  send(makeTrajectory(cfg, {0.1, 0.4, 0.8}, {{2, 2, 2}, {-1, 0, 1}, {0, 0, 0}}, true, true, 0.3), 0.5);
  f.sample(0.5, d);
  EXPECT_LT(maxDiff(before, d), 1e-12);
  const Jumps j = run(f, 0.5, 0.7);
  EXPECT_LT(j.peak_velocity, 1.875 * 1.7 / 0.2);  // a short join is fast, as in the JTC
  for (double t = 0.5; t < 0.7; t += kDt) {       // never heads to the dropped point (2, 2, 2)
    f.sample(t, d);
    EXPECT_LT(d.q[0], 1.5);
  }
  f.sample(0.7, d);
  EXPECT_NEAR(d.q[0], -1.0, 1e-9);
  EXPECT_NEAR(d.q[2], 1.0, 1e-9);
  f.sample(1.1, d);
  EXPECT_NEAR(d.q[1], 0.0, 1e-9);
}

TEST_F(FollowerTest, ReplacementStartInTheFutureKeepsCurrentPlanUntilStart) {
  TrajectoryFollower ref(cfg);  // follows A only
  ASSERT_NO_FATAL_FAILURE(followA(ref));
  send(trajectoryA(), 0.0);
  send(makeTrajectory(cfg, {0.5}, {{-1, -1, -1}}, true, true, 1.2), 0.5, CommandStatus::kQueued);
  EXPECT_TRUE(f.hasQueuedTrajectory());
  DesiredJointState r = ref.makeDesired();
  for (double t = 0.5; t < 1.2 - 1e-9; t += kDt) {
    f.sample(t, d);
    ref.sample(t, r);
    ASSERT_LT(maxDiff(d, r), 1e-12) << "at t = " << t;
  }
  ref.sample(1.2, r);
  f.sample(1.2, d);
  EXPECT_FALSE(f.hasQueuedTrajectory());
  EXPECT_LT(maxDiff(d, r), 1e-12) << "spliced at the start time without a step";
  f.sample(1.7, d);
  EXPECT_NEAR(d.q[0], -1.0, 1e-9);
  EXPECT_EQ(f.result().state, GoalState::kActive);
}

TEST_F(FollowerTest, AllPointsInThePastIsRejectedAndMotionCarriesOn) {
  TrajectoryFollower ref(cfg);
  ASSERT_NO_FATAL_FAILURE(followA(ref));
  send(trajectoryA(), 0.0);
  send(makeTrajectory(cfg, {0.1, 0.2}, {{2, 2, 2}, {1, 1, 1}}, true, true, 0.2), 0.5,
       CommandStatus::kRejectedAllInPast);
  EXPECT_NE(std::string(f.lastRejection()).find("past"), std::string::npos);
  DesiredJointState r = ref.makeDesired();
  for (double t = 0.5; t < 2.5; t += 0.01) {
    f.sample(t, d);
    ref.sample(t, r);
    ASSERT_LT(maxDiff(d, r), 1e-12);
  }
}

TEST_F(FollowerTest, EmptyTrajectoryStopsSmoothly) {
  send(trajectoryA(), 0.0);
  f.sample(0.5, before);
  send(JointTrajectory{}, 0.5, CommandStatus::kStopping);
  EXPECT_EQ(f.result().state, GoalState::kPreempted);
  f.sample(0.5, d);
  EXPECT_LT(maxDiff(before, d), 1e-12);
  EXPECT_EQ(f.mode(), FollowerMode::kStopping);
  const double t_stop = f.endTime();
  EXPECT_LE(t_stop - 0.5, 1.5 * before.dq.cwiseAbs().maxCoeff() / 5.0 + 0.06);  // bounded stop time
  DesiredJointState end = f.makeDesired();
  const Jumps j = run(f, 0.5, t_stop + 0.1, &end);
  EXPECT_LT(j.ddq_per_cycle, 0.05);
  EXPECT_LE(j.peak_acceleration, 1.5 * 10.0 + 1e-6);
  EXPECT_EQ(end.dq.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.mode(), FollowerMode::kHold);
  DesiredJointState later = f.makeDesired();
  f.sample(t_stop + 5.0, later);
  EXPECT_LT(maxDiff(end, later), 1e-12) << "holds where it stopped";
}

TEST_F(FollowerTest, PartialTrajectoryMovesNamedJointsOthersStopAndHold) {
  send(trajectoryA(), 0.0);
  f.sample(0.5, before);
  send(makeTrajectory(cfg, {0.5}, {{2.0}}, true, true, 0.0, {"j1"}), 0.5);
  f.sample(0.5, d);
  EXPECT_LT(maxDiff(before, d), 1e-12);
  run(f, 0.5, 1.0);
  f.sample(1.0, d);
  EXPECT_NEAR(d.q[1], 2.0, 1e-9);
  f.sample(3.0, d);
  EXPECT_NEAR(d.q[1], 2.0, 1e-9);
  EXPECT_EQ(d.dq.cwiseAbs().maxCoeff(), 0.0);
  // j0, j2 stopped from their state at 0.5: ended near where they were, not at A's points.
  EXPECT_NEAR(d.q[0], before.q[0], 0.5 * before.dq.cwiseAbs().maxCoeff());
  EXPECT_GT(std::abs(d.q[0] - 1.0), 0.05);
  const Jumps j = run(f, 0.45, 1.2);
  EXPECT_LT(j.ddq_per_cycle, 0.1);
}

TEST_F(FollowerTest, LinearJoinMatchesSlopeAndHoldsAtEnd) {
  send(makeTrajectory(cfg, {1.0, 2.0}, {{1, 1, 1}, {2, 2, 2}}), 0.0);
  f.sample(1.0, d);
  EXPECT_NEAR(d.dq[0], 1.0, 1e-9) << "join arrives with the slope of the next linear segment";
  f.sample(2.5, d);
  EXPECT_NEAR(d.q[0], 2.0, 1e-12);
  EXPECT_EQ(d.dq[0], 0.0);
}

TEST_F(FollowerTest, LastPointWithVelocityIsFollowedBySmoothStop) {
  JointTrajectory jt = makeTrajectory(cfg, {1.0}, {{1, 1, 1}}, true);
  jt.points[0].velocities = {1.0, 0.0, 0.0};
  send(jt, 0.0);
  const Jumps j = run(f, 0.9, 1.5);
  EXPECT_LT(j.ddq_per_cycle, 0.05);
  f.sample(2.0, d);
  EXPECT_EQ(d.dq[0], 0.0);
  EXPECT_GT(d.q[0], 1.0);  // went on a little, then stopped
}

// ---- Tolerances ----------------------------------------------------------------------------------

TEST_F(FollowerTest, PathToleranceViolationAbortsWithJointAndStops) {
  JointTrajectory jt = trajectoryA();
  jt.path_tolerance = {{"j0", 0.1, 0.0}, {"j1", 0.1, 0.0}, {"j2", 0.1, 0.0}};
  send(jt, 0.0);
  for (double t = 0.0; t < 0.6; t += kDt) {
    f.sample(t, d);
    ASSERT_EQ(f.check(d.q, d.dq, t), GoalState::kActive);
  }
  f.sample(0.6, before);
  Eigen::VectorXd q = before.q;
  q[2] += 0.15;
  EXPECT_EQ(f.check(q, before.dq, 0.6), GoalState::kAborted);
  const GoalResult& r = f.result();
  EXPECT_EQ(r.fault, GoalFault::kPathPosition);
  EXPECT_EQ(r.joint, 2);
  EXPECT_NEAR(r.error, 0.15, 1e-9);
  EXPECT_NE(std::string(r.reason).find("'j2'"), std::string::npos) << r.reason;
  EXPECT_EQ(f.mode(), FollowerMode::kStopping);
  f.sample(0.6, d);
  EXPECT_LT(maxDiff(before, d), 1e-12);
  const Jumps j = run(f, 0.6, 1.5, &d);
  EXPECT_LT(j.ddq_per_cycle, 0.05);
  EXPECT_EQ(d.dq.cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(FollowerTest, PathVelocityToleranceAborts) {
  JointTrajectory jt = trajectoryA();
  jt.path_tolerance = {{"j1", 0.0, 0.2}};
  send(jt, 0.0);
  f.sample(0.3, d);
  Eigen::VectorXd dq = d.dq;
  dq[1] -= 0.3;
  EXPECT_EQ(f.check(d.q, dq, 0.3), GoalState::kAborted);
  EXPECT_EQ(f.result().fault, GoalFault::kPathVelocity);
  EXPECT_EQ(f.result().joint, 1);
}

TEST_F(FollowerTest, GoalSucceedsWhenArrived) {
  JointTrajectory jt = trajectoryA();
  jt.goal_tolerance = {{"j0", 0.01, 0.01}, {"j1", 0.01, 0.01}, {"j2", 0.01, 0.01}};
  jt.goal_time_tolerance = 0.2;
  send(jt, 0.0);
  GoalState s = GoalState::kActive;
  double t = 0.0;
  for (; t < 3.0 && s == GoalState::kActive; t += kDt) {
    f.sample(t, d);
    s = f.check(d.q, d.dq, t);
  }
  EXPECT_EQ(s, GoalState::kSucceeded) << f.result().reason;
  EXPECT_NEAR(t, 2.0, 2 * kDt);
}

TEST_F(FollowerTest, GoalTimeExceededAborts) {
  JointTrajectory jt = trajectoryA();
  jt.goal_tolerance = {{"j0", 0.01, 0.0}};
  jt.goal_time_tolerance = 0.2;
  send(jt, 0.0);
  Eigen::VectorXd q(3), dq = Eigen::VectorXd::Zero(3);
  q << 0.05, 0.0, 0.0;  // stuck 0.05 rad from the goal on j0
  for (double t = 0.0; t <= 2.2 - kDt / 2; t += kDt) ASSERT_EQ(f.check(q, dq, t), GoalState::kActive) << t;
  EXPECT_EQ(f.check(q, dq, 2.2 + kDt), GoalState::kAborted);
  EXPECT_EQ(f.result().fault, GoalFault::kGoalTimeExceeded);
  EXPECT_EQ(f.result().joint, 0);
  EXPECT_NE(std::string(f.result().reason).find("goal time"), std::string::npos);
}

// ---- Streaming -----------------------------------------------------------------------------------

TEST_F(FollowerTest, StreamedSetpointsHaveNoStepsAndRespectLimits) {
  StreamSetpoint sp = f.makeSetpoint();
  sp.positions << 2.0, -2.0, 1.0;  // far: the limits set the horizon
  ASSERT_EQ(f.setSetpoint(sp, 0.0), CommandStatus::kAccepted);
  EXPECT_EQ(f.mode(), FollowerMode::kStreaming);
  const double T = f.endTime();
  EXPECT_GE(T, 2.0 / 2.0 - 1e-9);  // at least distance / v_max
  DesiredJointState prev = f.makeDesired();
  f.sample(0.0, prev);
  double max_dv = 0.0, peak_v = 0.0, peak_a = 0.0;
  for (int i = 1; i * kDt < T + 0.5; ++i) {
    const double t = i * kDt;
    if (i % 10 == 0) {  // same target at 100 Hz
      ASSERT_EQ(f.setSetpoint(sp, t), CommandStatus::kAccepted);
    }
    f.sample(t, d);
    max_dv = std::max(max_dv, (d.dq - prev.dq).cwiseAbs().maxCoeff());
    peak_v = std::max(peak_v, d.dq.cwiseAbs().maxCoeff());
    peak_a = std::max(peak_a, d.ddq.cwiseAbs().maxCoeff());
    prev = d;
  }
  EXPECT_LE(peak_v, 2.0 * (1 + 1e-3));
  EXPECT_LE(peak_a, 10.0 * 1.1);  // limits checked at 16 samples per replan
  EXPECT_LT(max_dv, 10.0 * kDt * 1.1);
  EXPECT_NEAR(d.q[0], 2.0, 1e-6) << "re-sending the target does not stretch the motion";
  EXPECT_NEAR(d.q[1], -2.0, 1e-6);
}

TEST_F(FollowerTest, StreamRampAt1kHzIsTrackedWithoutSteps) {
  StreamSetpoint sp = f.makeSetpoint();
  DesiredJointState prev = f.makeDesired();
  f.sample(0.0, prev);
  double max_dv = 0.0;
  for (double t = 0.0; t < 1.0; t += kDt) {
    sp.positions << 0.5 * t, -0.3 * t, std::sin(t);
    sp.velocities << 0.5, -0.3, std::cos(t);
    sp.has_velocities = true;
    ASSERT_EQ(f.setSetpoint(sp, t), CommandStatus::kAccepted);
    f.sample(t, d);
    max_dv = std::max(max_dv, (d.dq - prev.dq).cwiseAbs().maxCoeff());
    prev = d;
  }
  EXPECT_LT(max_dv, 0.05);
  EXPECT_NEAR(d.q[0], 0.5, 0.02);  // tracks the ramp closely when given velocities
}

TEST_F(FollowerTest, WatchdogFlagsStaleStreamDeceleratesAndResumes) {
  StreamSetpoint sp = f.makeSetpoint();
  sp.has_velocities = true;
  double t = 0.0, t_last = 0.0;
  for (; t < 0.5; t += kDt) {
    sp.positions << 0.8 * t, 0.0, 0.0;
    sp.velocities << 0.8, 0.0, 0.0;
    f.setSetpoint(sp, t);
    t_last = t;
    f.sample(t, d);
  }
  ASSERT_GT(d.dq[0], 0.5);
  DesiredJointState prev = d;
  double stale_at = -1.0, max_dv = 0.0;
  for (; t < 1.5; t += kDt) {
    f.sample(t, d);
    max_dv = std::max(max_dv, (d.dq - prev.dq).cwiseAbs().maxCoeff());
    prev = d;
    if (stale_at < 0 && f.streamStale()) stale_at = t;
  }
  ASSERT_GT(stale_at, 0.0);
  EXPECT_GT(stale_at - t_last, cfg.stream_timeout);
  EXPECT_LE(stale_at - t_last, cfg.stream_timeout + kDt + 1e-9) << "flag within one cycle of the timeout";
  EXPECT_LT(max_dv, 0.05) << "deceleration without a step";
  EXPECT_EQ(d.dq.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.mode(), FollowerMode::kHold);
  // Resume: the next setpoint clears the flag and moves on from the held state.
  f.sample(t, before);
  sp.positions << d.q[0] + 0.2, 0.0, 0.0;
  sp.has_velocities = false;
  ASSERT_EQ(f.setSetpoint(sp, t), CommandStatus::kAccepted);
  EXPECT_FALSE(f.streamStale());
  EXPECT_EQ(f.mode(), FollowerMode::kStreaming);
  f.sample(t, d);
  EXPECT_LT(maxDiff(before, d), 1e-12);
}

// ---- Bad input -----------------------------------------------------------------------------------

TEST_F(FollowerTest, BadTrajectoriesAreRejectedWithAReasonWhileMotionCarriesOn) {
  send(trajectoryA(), 0.0);
  TrajectoryFollower ref(cfg);
  ASSERT_NO_FATAL_FAILURE(followA(ref));

  const JointTrajectory good = makeTrajectory(cfg, {0.5, 1.0}, {{0, 0, 0}, {1, 1, 1}}, true);
  struct Case {
    const char* what;
    JointTrajectory jt;
    const char* expect;  // substring of the reason
  };
  std::vector<Case> cases;
  auto add = [&](const char* what, const char* expect, auto mutate) {
    JointTrajectory jt = good;
    mutate(jt);
    cases.push_back({what, jt, expect});
  };
  add("non-monotonic", "does not increase", [](JointTrajectory& j) { j.points[1].time_from_start = 0.5; });
  add("negative time", "time_from_start", [](JointTrajectory& j) { j.points[0].time_from_start = -0.1; });
  add("NaN position", "not finite", [](JointTrajectory& j) { j.points[1].positions[2] = std::nan(""); });
  add("Inf velocity", "not finite",
      [](JointTrajectory& j) { j.points[0].velocities[0] = std::numeric_limits<double>::infinity(); });
  add("size", "expected 3 values", [](JointTrajectory& j) { j.points[1].positions.pop_back(); });
  add("unknown joint", "unknown joint 'elbow'", [](JointTrajectory& j) { j.joint_names[1] = "elbow"; });
  add("duplicate joint", "duplicate joint 'j0'", [](JointTrajectory& j) { j.joint_names[1] = "j0"; });
  add("outside limits", "outside the limits", [](JointTrajectory& j) { j.points[1].positions[0] = 3.5; });
  add("velocity limit", "exceeds the limit", [](JointTrajectory& j) { j.points[1].velocities[0] = 2.5; });
  add("mixed fields", "same fields", [](JointTrajectory& j) { j.points[1].velocities.clear(); });
  add("acc without vel", "without velocities", [](JointTrajectory& j) {
    for (auto& p : j.points) {
      p.accelerations = p.velocities;
      p.velocities.clear();
    }
  });
  add("too many points", "capacity", [](JointTrajectory& j) {
    for (int k = 0; k < 25; ++k) j.points.push_back(j.points.back()), j.points.back().time_from_start += 1.0 + k;
  });
  add("NaN start time", "start_time", [](JointTrajectory& j) { j.start_time = std::nan(""); });
  add("bad tolerance joint", "unknown joint", [](JointTrajectory& j) { j.path_tolerance = {{"nope", 1, 1}}; });

  double t = 0.3;
  DesiredJointState r = ref.makeDesired();
  for (const Case& c : cases) {
    const Validation v = f.prepare(c.jt, buf);
    EXPECT_FALSE(v.ok) << c.what;
    EXPECT_NE(v.reason.find(c.expect), std::string::npos) << c.what << ": " << v.reason;
    EXPECT_FALSE(buf.validated);
    EXPECT_EQ(f.setTrajectory(buf, t), CommandStatus::kRejectedNotValidated) << c.what;
    f.sample(t, d);
    ref.sample(t, r);
    EXPECT_LT(maxDiff(d, r), 1e-12) << c.what << ": current motion must carry on";
    t += 0.05;
  }
}

TEST_F(FollowerTest, BadSetpointsAreRejectedWhileMotionCarriesOn) {
  send(trajectoryA(), 0.0);
  TrajectoryFollower ref(cfg);
  ASSERT_NO_FATAL_FAILURE(followA(ref));
  StreamSetpoint sp = f.makeSetpoint();
  DesiredJointState r = ref.makeDesired();
  sp.positions << 0.0, std::nan(""), 0.0;
  EXPECT_EQ(f.setSetpoint(sp, 0.2), CommandStatus::kRejectedInvalid);
  EXPECT_NE(std::string(f.lastRejection()).find("'j1'"), std::string::npos);
  sp.positions << 0.0, 0.0, -4.0;
  EXPECT_EQ(f.setSetpoint(sp, 0.3), CommandStatus::kRejectedInvalid);
  EXPECT_NE(std::string(f.lastRejection()).find("outside the limits"), std::string::npos);
  sp.positions.setZero();
  sp.time_from_start = -1.0;
  EXPECT_EQ(f.setSetpoint(sp, 0.4), CommandStatus::kRejectedInvalid);
  StreamSetpoint wrong;
  wrong.positions = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(f.setSetpoint(wrong, 0.5), CommandStatus::kRejectedShape);
  TrajectoryBuffer small(3, 5);
  small.validated = true;
  EXPECT_EQ(f.setTrajectory(small, 0.55), CommandStatus::kRejectedShape);
  EXPECT_EQ(f.mode(), FollowerMode::kTrajectory);
  for (double t = 0.6; t < 2.5; t += 0.05) {
    f.sample(t, d);
    ref.sample(t, r);
    ASSERT_LT(maxDiff(d, r), 1e-12);
  }
  EXPECT_EQ(f.result().state, GoalState::kActive);
}

TEST(FollowerConfigTest, BadConfigurationThrowsNamingTheField) {
  FollowerConfig c = makeConfig(3);
  c.max_velocity[1] = 0.0;
  try {
    TrajectoryFollower f(c);
    FAIL() << "expected TrajectoryError";
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("max_velocity of joint 'j1'"), std::string::npos) << e.what();
  }
  FollowerConfig dup = makeConfig(3);
  dup.joint_names[2] = "j0";
  EXPECT_THROW(TrajectoryFollower{dup}, TrajectoryError);
}

// ---- Continuous joints ---------------------------------------------------------------------------

TEST(ContinuousJoint, TrajectoryJoinTakesTheShortWay) {
  const FollowerConfig cfg = makeConfig(2, 10, 0);
  TrajectoryFollower f(cfg);
  TrajectoryBuffer buf = f.makeBuffer();
  Eigen::VectorXd q0(2);
  q0 << 3.0, 0.0;
  f.reset(q0, 0.0);
  // -3.0 rad is 0.283 rad away going up through π, 6.0 rad going down.
  ASSERT_TRUE(f.prepare(makeTrajectory(cfg, {0.5, 1.0}, {{-3.0, 0.0}, {-2.9, 0.0}}, true, true), buf).ok);
  ASSERT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted);
  DesiredJointState d = f.makeDesired();
  double max_excursion = 0.0;
  for (double t = 0.0; t <= 1.0; t += kDt) {
    f.sample(t, d);
    max_excursion = std::max(max_excursion, std::abs(d.q[0] - 3.0));
  }
  EXPECT_LT(max_excursion, 0.4);
  f.sample(0.5, d);
  EXPECT_NEAR(std::remainder(d.q[0] - (-3.0), 2 * M_PI), 0.0, 1e-9);
  EXPECT_NEAR(d.q[0], -3.0 + 2 * M_PI, 1e-9) << "unwrapped, continuous q*";
  f.sample(1.0, d);
  EXPECT_NEAR(d.q[0], -2.9 + 2 * M_PI, 1e-9) << "later points keep their given interpolation";
  // Goal check compares modulo 2π.
  Eigen::VectorXd q(2), dq = Eigen::VectorXd::Zero(2);
  q << -2.9, 0.0;
  EXPECT_EQ(f.check(q, dq, 1.1), GoalState::kSucceeded);
}

TEST(ContinuousJoint, SetpointWrapsToTheNearBranch) {
  FollowerConfig cfg = makeConfig(2, 10, 0);
  cfg.stream_timeout = 1.0;
  TrajectoryFollower f(cfg);
  Eigen::VectorXd q0(2);
  q0 << -3.1, 0.0;
  f.reset(q0, 0.0);
  StreamSetpoint sp = f.makeSetpoint();
  sp.positions << 3.1, 0.0;  // 0.083 rad away through −π
  ASSERT_EQ(f.setSetpoint(sp, 0.0), CommandStatus::kAccepted);
  EXPECT_LT(f.endTime(), 0.3) << "horizon from the short distance";
  DesiredJointState d = f.makeDesired();
  f.sample(0.2, d);
  EXPECT_GT(d.q[0], -3.1 - 0.1);
  f.sample(0.5, d);
  EXPECT_NEAR(d.q[0], 3.1 - 2 * M_PI, 1e-9);
}

}  // namespace
}  // namespace compliant
