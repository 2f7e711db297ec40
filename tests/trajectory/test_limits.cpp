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

TEST(TrajectoryLimits, FirstPointFarAwayAtOneMillisecondIsRejectedWhenTheStartIsKnown) {
  const FollowerConfig c = checkedConfig(rejecting(makeConfig(3)));
  TrajectoryBuffer buf(3, c.max_points);
  // The case: the first point 0.5 rad away at time_from_start 1 ms (and 0.1 s).
  const Eigen::VectorXd from = Eigen::VectorXd::Zero(3);
  for (const double t0 : {0.001, 0.1}) {
    const JointTrajectory t = makeTrajectory(c, {t0}, {{0, 0, 0.5}});
    const Validation v = prepareTrajectory(c, t, buf, &from);
    ASSERT_FALSE(v.ok) << t0;
    EXPECT_NE(v.reason.find("the join from the current position to points[0] of joint 'j2'"), std::string::npos)
        << v.reason;
  }
  // Reachable in time: 0.5 rad in 1 s (quintic peak 0.94 rad/s, 2.9 rad/s²).
  EXPECT_TRUE(prepareTrajectory(c, makeTrajectory(c, {1.0}, {{0, 0, 0.5}}), buf, &from).ok);
  // A continuous joint takes the short way: 2π + 0.1 rad away is 0.1 rad away.
  const FollowerConfig cc = checkedConfig(rejecting(makeConfig(3, 20, 2)));
  EXPECT_TRUE(prepareTrajectory(cc, makeTrajectory(cc, {0.5}, {{0, 0, 6.383185307179586}}), buf, &from).ok);
}

TEST(TrajectoryLimits, ScaleToLimitsSlowsTheTrajectoryDownUniformlyToFit) {
  FollowerConfig c = makeConfig(3);
  c.segment_limits = SegmentLimitPolicy::kTimeScale;
  c = checkedConfig(c);
  TrajectoryBuffer buf(3, c.max_points);
  const Eigen::VectorXd from = Eigen::VectorXd::Zero(3);
  JointTrajectory t = makeTrajectory(c, {0.1, 0.2}, {{0, 0, 0.5}, {0, 0, 1.0}}, true, true);
  t.points[0].velocities[2] = 1.0;  // within the limit on its own
  const Validation v = prepareTrajectory(c, t, buf, &from);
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
  EXPECT_TRUE(prepareTrajectory(c, scaled, check, &from).ok);
  for (auto& p : scaled.points) p.time_from_start /= 1.01;
  for (auto& p : scaled.points)
    for (auto& a : p.accelerations) a *= 1.01 * 1.01;
  for (auto& p : scaled.points)
    for (auto& vv : p.velocities) vv *= 1.01;
  EXPECT_FALSE(prepareTrajectory(c, scaled, check, &from).ok);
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
