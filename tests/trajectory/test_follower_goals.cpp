// TrajectoryFollower: what its goal bookkeeping owes the action server (every accepted trajectory ends
// with a verdict), the ASCII text of its reasons, and the plan copy behind query_state.
#include <gtest/gtest.h>

#include <string>

#include "follower_fixture.hpp"
#include "support/allocation_counter.hpp"

namespace compliant {
namespace {

using test::kDt;
using test::makeConfig;
using test::makeTrajectory;
using test::maxDiff;

bool isAscii(const std::string& s) {
  for (const char c : s)
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  return true;
}

class FollowerGoals : public test::FollowerFixture {
 protected:
  JointTrajectory moving() const { return trajectoryA(); }
};

// Issue 9 item 1: a path abort of the running trajectory discards the queued one; the result names it, so
// its goal can end (before: the queued trajectory vanished without a word and its goal stayed active).
TEST_F(FollowerGoals, PathAbortReportsTheQueuedTrajectoryItDiscards) {
  JointTrajectory a = moving();
  a.path_tolerance = {{"j0", 0.05, 0.0}};
  send(a, 0.0, CommandStatus::kAccepted, 7);
  send(makeTrajectory(cfg, {0.5}, {{0.2, 0.2, 0.2}}, true, true, 3.0), 0.1, CommandStatus::kQueued, 8);
  ASSERT_TRUE(f.hasQueuedTrajectory());
  f.sample(0.5, d);
  Eigen::VectorXd q = d.q;
  q[0] += 0.1;
  ASSERT_EQ(f.check(q, d.dq, 0.5), GoalState::kAborted);
  EXPECT_EQ(f.result().trajectory_id, 7u);
  EXPECT_EQ(f.result().discarded_trajectory_id, 8u);
  EXPECT_FALSE(f.hasQueuedTrajectory());
  f.sample(3.6, d);  // the queued one never runs: the arm stopped and holds
  EXPECT_EQ(f.mode(), FollowerMode::kHold);
  EXPECT_EQ(d.dq.cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(FollowerGoals, PathAbortWithoutQueuedTrajectoryDiscardsNothing) {
  JointTrajectory a = moving();
  a.path_tolerance = {{"j0", 0.05, 0.0}};
  send(a, 0.0, CommandStatus::kAccepted, 7);
  f.sample(0.5, d);
  Eigen::VectorXd q = d.q;
  q[0] += 0.1;
  ASSERT_EQ(f.check(q, d.dq, 0.5), GoalState::kAborted);
  EXPECT_EQ(f.result().discarded_trajectory_id, 0u);
}

// Issue 9 item 15: reasons reach /rosout, which shows only ASCII ("≥" came out as "???").
TEST_F(FollowerGoals, RejectionReasonsAreAscii) {
  JointTrajectory bad = moving();
  bad.start_time = -1.0;
  Validation v = f.prepare(bad, buf);
  ASSERT_FALSE(v.ok);
  EXPECT_TRUE(isAscii(v.reason)) << v.reason;
  EXPECT_NE(v.reason.find(">= 0"), std::string::npos) << v.reason;
  bad = moving();
  bad.points[1].time_from_start = -1.0;
  v = f.prepare(bad, buf);
  ASSERT_FALSE(v.ok);
  EXPECT_TRUE(isAscii(v.reason)) << v.reason;
  TrajectoryBuffer wrong(2, 5);
  v = f.prepare(moving(), wrong);
  ASSERT_FALSE(v.ok);
  EXPECT_TRUE(isAscii(v.reason)) << v.reason;
  EXPECT_NE(v.reason.find("3 joints x 20 points"), std::string::npos) << v.reason;
}

// query_state: a copy of the plan sampled at a later time answers what the follower itself will command
// then, a queued trajectory included; the copy allocates nothing (it runs in the loop's cycle hook).
TEST_F(FollowerGoals, PlanCopyPredictsTheFollowerIncludingQueuedTrajectories) {
  send(moving(), 0.0, CommandStatus::kAccepted, 1);
  send(makeTrajectory(cfg, {0.5}, {{-1, -1, -1}}, true, true, 1.2), 0.3, CommandStatus::kQueued, 2);
  f.sample(0.4, d);
  TrajectoryFollower copy(makeConfig(3, 20));
  bool copied = false;
  {
    test::ScopedAllocationCount count;
    copied = copy.copyPlanFrom(f);
    EXPECT_EQ(count.count(), 0u);
  }
  ASSERT_TRUE(copied);
  DesiredJointState a = f.makeDesired(), b = f.makeDesired();
  for (double t : {0.4, 0.9, 1.2, 1.5, 1.7, 3.0}) {
    copy.sample(t, b);
    f.sample(t, a);
    EXPECT_LT(maxDiff(a, b), 1e-12) << "at t = " << t;
  }
  EXPECT_NEAR(b.q[0], -1.0, 1e-9);  // the queued trajectory ran in the copy too
  TrajectoryFollower other(makeConfig(2, 20));
  EXPECT_FALSE(other.copyPlanFrom(f)) << "shapes differ";
}

}  // namespace
}  // namespace compliant
