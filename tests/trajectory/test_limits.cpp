// Issue 9 item 6: commands must not outrun the arm. Trajectories whose splines imply a velocity or an
// acceleration beyond the limits are rejected naming the joint, the segment and the figure (or slowed
// down with FollowerConfig::scale_to_limits); positions beyond the limits are refused, trajectories and
// streamed setpoints alike. The default policy (kUnchecked) keeps the earlier behaviour.
#include <gtest/gtest.h>

#include "follower_fixture.hpp"

namespace compliant::test {
namespace {

FollowerConfig rejecting(FollowerConfig c) {
  c.segment_limits = SegmentLimitPolicy::kReject;
  return c;
}

JointTrajectory cubicAtRest(const FollowerConfig& c, const std::vector<double>& times,
                            const std::vector<std::vector<double>>& pos) {
  return makeTrajectory(c, times, pos, /*with_vel=*/true, /*with_acc=*/false);
}

TEST(TrajectoryLimits, SegmentFasterThanTheVelocityLimitIsRejectedNamingJointSegmentAndFigure) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(3)));
  TrajectoryBuffer buf(3, c.max_points);
  // Linear: joint j1 moves 1 rad in 0.1 s between points 1 and 2 (10 rad/s, limit 2).
  const JointTrajectory t = makeTrajectory(c, {0.5, 1.0, 1.1}, {{0, 0, 0}, {0, 0.5, 0}, {0, 1.5, 0}});
  const Validation v = prepareTrajectory(c, t, buf);
  ASSERT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("points[1]->points[2]"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("'j1'"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("velocity 10"), std::string::npos) << v.reason;
  EXPECT_FALSE(buf.validated);
}

TEST(TrajectoryLimits, CubicSegmentBeyondTheAccelerationLimitIsRejected) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(3)));
  TrajectoryBuffer buf(3, c.max_points);
  // Rest to rest over 1 rad in 0.8 s: peak velocity 1.875 (< 2), peak acceleration 6/0.64 = 9.4 (< 10) passes;
  // the same in 0.7 s: peak velocity 2.14 > 2 and 12.2 rad/s² > 10, the acceleration decides (√1.22 > 1.07).
  EXPECT_TRUE(prepareTrajectory(c, cubicAtRest(c, {0.5, 1.3}, {{0, 0, 0}, {1, 0, 0}}), buf).ok);
  const Validation v = prepareTrajectory(c, cubicAtRest(c, {0.5, 1.2}, {{0, 0, 0}, {1, 0, 0}}), buf);
  ASSERT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("acceleration"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("'j0'"), std::string::npos) << v.reason;
}

// Peak |q̇*| and |q̈*| of joint j sampled every cycle from t0 for `duration` seconds.
std::pair<double, double> desiredPeaks(TrajectoryFollower& f, std::size_t j, double t0, double duration) {
  DesiredJointState d = f.makeDesired();
  double v = 0.0, a = 0.0;
  for (double t = t0; t <= t0 + duration; t += kDt) {
    f.sample(t, d);
    v = std::max(v, std::abs(d.dq[static_cast<Eigen::Index>(j)]));
    a = std::max(a, std::abs(d.ddq[static_cast<Eigen::Index>(j)]));
  }
  return {v, a};
}

TEST(TrajectoryLimits, FirstPointFarAwayAtOneMillisecondIsRejectedByTheFollowerNamingJointAndFigure) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(3)));
  // The case: the first point 0.5 rad away at time_from_start 1 ms (and 0.1 s). Each segment alone is
  // fine (there is one point), so prepare() accepts it; the join from where the arm is does not fit.
  for (const double t0 : {0.001, 0.1}) {
    TrajectoryFollower f(c);
    f.reset(Eigen::VectorXd::Zero(3), 0.0);
    TrajectoryBuffer buf = f.makeBuffer();
    ASSERT_TRUE(f.prepare(makeTrajectory(c, {t0}, {{0, 0, 0.5}}), buf).ok);
    EXPECT_EQ(f.setTrajectory(buf, 0.01), CommandStatus::kRejectedLimits) << t0;
    EXPECT_TRUE(isRejection(CommandStatus::kRejectedLimits));
    const std::string why = f.lastRejection();
    EXPECT_NE(why.find("the join from the current desired state to points[0] of joint 'j2'"), std::string::npos) << why;
    EXPECT_NE(why.find("exceeds the limit"), std::string::npos) << why;
    EXPECT_EQ(f.mode(), FollowerMode::kHold);  // the arm keeps holding
    EXPECT_EQ(f.result().state, GoalState::kIdle);
  }
  // Reachable in time: 0.5 rad in 1 s (quintic peak 0.94 rad/s, 2.9 rad/s²).
  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(3), 0.0);
  TrajectoryBuffer buf = f.makeBuffer();
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {1.0}, {{0, 0, 0.5}}), buf).ok);
  EXPECT_EQ(f.setTrajectory(buf, 0.01), CommandStatus::kAccepted);
  // A continuous joint takes the short way: 2π + 0.1 rad away is 0.1 rad away.
  const FollowerConfig cc = checkedConfig(rejecting(makeConfig(3, 20, 2)));
  TrajectoryFollower fc(cc);
  fc.reset(Eigen::VectorXd::Zero(3), 0.0);
  TrajectoryBuffer bc = fc.makeBuffer();
  ASSERT_TRUE(fc.prepare(makeTrajectory(cc, {0.5}, {{0, 0, 6.383185307179586}}), bc).ok);
  EXPECT_EQ(fc.setTrajectory(bc, 0.0), CommandStatus::kAccepted) << fc.lastRejection();
}

TEST(TrajectoryLimits, TheJoinStartsFromTheMovingDesiredStateNotFromRest) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(1)));
  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(1), 0.0);
  TrajectoryBuffer buf = f.makeBuffer();
  // Cruising at 1.5 rad/s (limit 2) when the next trajectory arrives at t = 1 s: a point 0.2 rad behind the arm
  // in 0.5 s is fine from rest (peaks 0.75 rad/s, 4.6 rad/s²), but reversing from 1.5 rad/s needs > 30 rad/s²
  // (limit 10): the check must start from the moving state.
  JointTrajectory cruise = makeTrajectory(c, {1.0, 2.0}, {{0.75}, {2.25}}, true);
  cruise.points[0].velocities[0] = cruise.points[1].velocities[0] = 1.5;
  ASSERT_TRUE(f.prepare(cruise, buf).ok);
  ASSERT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted) << f.lastRejection();
  DesiredJointState d = f.makeDesired();
  f.sample(1.0, d);
  ASSERT_NEAR(d.dq[0], 1.5, 1e-9);
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {0.5}, {{0.75 - 0.2}}), buf).ok);
  EXPECT_EQ(f.setTrajectory(buf, 1.0), CommandStatus::kRejectedLimits);
  EXPECT_NE(std::string(f.lastRejection()).find("acceleration"), std::string::npos) << f.lastRejection();
  EXPECT_EQ(f.mode(), FollowerMode::kTrajectory);  // the running trajectory carries on
}

TEST(TrajectoryLimits, TimeScalePolicyDelaysThePointsUntilTheJoinFits) {
  FollowerConfig c = makeConfig(3);
  c.segment_limits = SegmentLimitPolicy::kTimeScale;
  c = checkedConfig(c);
  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(3), 0.0);
  TrajectoryBuffer buf = f.makeBuffer();
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {0.001, 0.501}, {{0, 0, 0.5}, {0, 0, 0.6}}), buf).ok);
  ASSERT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted) << f.lastRejection();
  // The join now lasts long enough: 0.5 rad needs ≥ 15/8 · 0.5 / 2 = 0.47 s; the segment after it keeps its
  // 0.5 s; nothing on the way exceeds the limits.
  const double end = f.endTime();
  EXPECT_GT(end, 0.47 + 0.5 - 1e-9);
  EXPECT_LT(end, 1.5);
  const auto [v, a] = desiredPeaks(f, 2, 0.0, end + 0.2);
  EXPECT_LE(v, 2.0 * (1 + 1e-6));
  EXPECT_LE(a, 10.0 * (1 + 1e-6));
  DesiredJointState d = f.makeDesired();
  f.sample(end + 0.1, d);
  EXPECT_NEAR(d.q[2], 0.6, 1e-12);
}

TEST(TrajectoryLimits, AQueuedTrajectoryIsCheckedFromThePlanAtItsStart) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(1)));
  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(1), 0.0);
  TrajectoryBuffer buf = f.makeBuffer();
  // The arm will be at 1 rad from t = 1 s: a trajectory starting at t = 2 s that goes to 0 in 0.2 s is
  // refused at once (not when it would start); one that goes to 1.05 rad in 0.2 s is queued and runs.
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {1.0}, {{1.0}}), buf).ok);
  ASSERT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted);
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {0.2}, {{0.0}}, false, false, 2.0), buf).ok);
  EXPECT_EQ(f.setTrajectory(buf, 0.1), CommandStatus::kRejectedLimits);
  EXPECT_FALSE(f.hasQueuedTrajectory());
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {0.2}, {{1.05}}, false, false, 2.0), buf).ok);
  EXPECT_EQ(f.setTrajectory(buf, 0.1), CommandStatus::kQueued) << f.lastRejection();
  DesiredJointState d = f.makeDesired();
  f.sample(2.3, d);
  EXPECT_NEAR(d.q[0], 1.05, 1e-12);
}

TEST(TrajectoryLimits, UncheckedPolicyDoesNotCheckTheJoin) {
  const FollowerConfig c = checkedConfig(makeConfig(3));
  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(3), 0.0);
  TrajectoryBuffer buf = f.makeBuffer();
  ASSERT_TRUE(f.prepare(makeTrajectory(c, {0.001}, {{0, 0, 0.5}}), buf).ok);
  EXPECT_EQ(f.setTrajectory(buf, 0.0), CommandStatus::kAccepted);
}

TEST(TrajectoryLimits, ScaleToLimitsSlowsTheTrajectoryDownUniformlyToFit) {
  FollowerConfig c = makeConfig(3);
  c.segment_limits = SegmentLimitPolicy::kTimeScale;
  c = checkedConfig(c);
  TrajectoryBuffer buf(3, c.max_points);
  JointTrajectory t = makeTrajectory(c, {0.1, 0.2}, {{0, 0, 0.5}, {0, 0, 1.0}}, true, true);
  t.points[0].velocities[2] = 1.0;  // within the limit on its own
  const Validation v = prepareTrajectory(c, t, buf);
  ASSERT_TRUE(v.ok) << v.reason;
  EXPECT_GT(v.time_scale, 1.0);
  EXPECT_NEAR(buf.time_from_start[0], 0.1 * v.time_scale, 1e-12);
  EXPECT_NEAR(buf.time_from_start[1], 0.2 * v.time_scale, 1e-12);
  EXPECT_NEAR(buf.velocities(2, 0), 1.0 / v.time_scale, 1e-12);
  // The scaled trajectory passes the check without scaling: it fits, and only just (s is the smallest).
  c.segment_limits = SegmentLimitPolicy::kReject;
  JointTrajectory scaled = t;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    scaled.points[k].time_from_start = buf.time_from_start[static_cast<Eigen::Index>(k)];
    for (std::size_t i = 0; i < 3; ++i) {
      scaled.points[k].velocities[i] = buf.velocities(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
      scaled.points[k].accelerations[i] = buf.accelerations(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
    }
  }
  TrajectoryBuffer check(3, c.max_points);
  EXPECT_TRUE(prepareTrajectory(c, scaled, check).ok);
  for (auto& p : scaled.points) p.time_from_start /= 1.01;
  for (auto& p : scaled.points)
    for (auto& a : p.accelerations) a *= 1.01 * 1.01;
  for (auto& p : scaled.points)
    for (auto& vv : p.velocities) vv *= 1.01;
  EXPECT_FALSE(prepareTrajectory(c, scaled, check).ok);
}

TEST(TrajectoryLimits, UncheckedPolicyKeepsTheEarlierBehaviour) {
  const FollowerConfig c = checkedConfig(makeConfig(3));
  TrajectoryBuffer buf(3, c.max_points);
  EXPECT_TRUE(prepareTrajectory(c, makeTrajectory(c, {0.5, 1.0, 1.1}, {{0, 0, 0}, {0, 0.5, 0}, {0, 1.5, 0}}), buf).ok);
}

TEST(TrajectoryLimits, PositionsBeyondTheLimitsAreRefusedEvenWhenScaling) {
  FollowerConfig c = makeConfig(3);
  c.segment_limits = SegmentLimitPolicy::kTimeScale;
  c = checkedConfig(c);
  TrajectoryBuffer buf(3, c.max_points);
  const Validation v = prepareTrajectory(c, makeTrajectory(c, {5.0}, {{0, 10.0, 0}}), buf);
  ASSERT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("outside the limits"), std::string::npos) << v.reason;

  TrajectoryFollower f(c);
  f.reset(Eigen::VectorXd::Zero(3), 0.0);
  StreamSetpoint sp = f.makeSetpoint();
  sp.positions << 0.0, 10.0, 0.0;
  EXPECT_EQ(f.setSetpoint(sp, 0.001), CommandStatus::kRejectedInvalid);
  EXPECT_NE(std::string(f.lastRejection()).find("outside the limits"), std::string::npos);
}

}  // namespace
}  // namespace compliant::test
