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

// Issue 9 item 1, issue 19 item 13: a path abort of the running trajectory discards the queued one, which
// ends aborted under its own id (before: result() named only the running one, the queued one's id was in a
// side field, discarded_trajectory_id, and resultOf did not exist).
TEST_F(FollowerGoals, PathAbortEndsTheQueuedTrajectoryUnderItsOwnId) {
  JointTrajectory a = moving();
  a.path_tolerance = {{"j0", 0.05, 0.0}};
  send(a, 0.0, CommandStatus::kAccepted, 7);
  send(makeTrajectory(cfg, {0.5}, {{0.2, 0.2, 0.2}}, true, true, 3.0), 0.1, CommandStatus::kQueued, 8);
  ASSERT_TRUE(f.hasQueuedTrajectory());
  EXPECT_EQ(f.queuedTrajectoryId(), 8u);
  EXPECT_EQ(f.resultOf(8).state, GoalState::kActive) << "queued: not ended yet";
  f.sample(0.5, d);
  Eigen::VectorXd q = d.q;
  q[0] += 0.1;
  {
    test::ScopedAllocationCount count;
    ASSERT_EQ(f.check(q, d.dq, 0.5), GoalState::kAborted);
    EXPECT_EQ(count.count(), 0u);
  }
  EXPECT_EQ(f.result().trajectory_id, 7u);
  const GoalResult b = f.resultOf(8);
  EXPECT_EQ(b.trajectory_id, 8u);
  EXPECT_EQ(b.state, GoalState::kAborted);
  EXPECT_EQ(b.fault, GoalFault::kPathPosition);
  EXPECT_EQ(b.joint, 0);
  EXPECT_NEAR(b.error, 0.1, 1e-9);
  EXPECT_NE(std::string(b.reason).find("aborted before its start (the running trajectory 7 aborted"), std::string::npos)
      << b.reason;
  EXPECT_NE(std::string(b.reason).find("path"), std::string::npos) << b.reason;
  EXPECT_EQ(f.resultOf(7).state, GoalState::kAborted);
  EXPECT_FALSE(f.hasQueuedTrajectory());
  f.sample(3.6, d);  // the queued one never runs: the arm stopped and holds
  EXPECT_EQ(f.mode(), FollowerMode::kHold);
  EXPECT_EQ(d.dq.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.resultOf(8).state, GoalState::kAborted) << "still readable after later cycles";
}

TEST_F(FollowerGoals, PathAbortWithoutQueuedTrajectoryEndsOnlyTheRunningOne) {
  JointTrajectory a = moving();
  a.path_tolerance = {{"j0", 0.05, 0.0}};
  send(a, 0.0, CommandStatus::kAccepted, 7);
  f.sample(0.5, d);
  Eigen::VectorXd q = d.q;
  q[0] += 0.1;
  ASSERT_EQ(f.check(q, d.dq, 0.5), GoalState::kAborted);
  EXPECT_EQ(f.endedGoals().recorded(), 1u);
  EXPECT_EQ(f.resultOf(7).state, GoalState::kAborted);
  EXPECT_EQ(f.resultOf(8).state, GoalState::kIdle) << "unknown id";
}

// A trajectory replaced by a newer one ends preempted under its own id, readable after the newer one ran to
// its own verdict (before: its result was overwritten by the newer one's when it took effect).
TEST_F(FollowerGoals, ReplacedTrajectoryEndsPreemptedUnderItsOwnId) {
  send(moving(), 0.0, CommandStatus::kAccepted, 7);
  f.sample(0.5, d);
  send(makeTrajectory(cfg, {0.5}, {{0.2, 0.2, 0.2}}, true, true), 0.5, CommandStatus::kAccepted, 9);
  EXPECT_EQ(f.result().trajectory_id, 9u);
  GoalResult a = f.resultOf(7);
  EXPECT_EQ(a.state, GoalState::kPreempted);
  EXPECT_NE(std::string(a.reason).find("replaced by trajectory 9"), std::string::npos) << a.reason;
  for (double t = 0.5; t < 2.0; t += kDt) {
    f.sample(t, d);
    f.check(d.q, d.dq, t);
  }
  EXPECT_EQ(f.resultOf(9).state, GoalState::kSucceeded);
  EXPECT_EQ(f.resultOf(7).state, GoalState::kPreempted);
  // A queued trajectory replaced by a newer queued one, then that one starting: each ends under its own id.
  send(moving(), 2.0, CommandStatus::kAccepted, 10);
  send(makeTrajectory(cfg, {0.5}, {{0.1, 0.1, 0.1}}, true, true, 3.0), 2.1, CommandStatus::kQueued, 11);
  send(makeTrajectory(cfg, {0.5}, {{0.3, 0.3, 0.3}}, true, true, 3.5), 2.2, CommandStatus::kQueued, 12);
  a = f.resultOf(11);
  EXPECT_EQ(a.state, GoalState::kPreempted);
  EXPECT_NE(std::string(a.reason).find("before its start: replaced by trajectory 12"), std::string::npos) << a.reason;
  f.sample(3.6, d);
  EXPECT_EQ(f.result().trajectory_id, 12u);
  a = f.resultOf(10);
  EXPECT_EQ(a.state, GoalState::kPreempted);
  EXPECT_NE(std::string(a.reason).find("trajectory 12 started"), std::string::npos) << a.reason;
}

// A stop ends the running trajectory and the queued one, each preempted under its own id (before: the queued
// one vanished with no verdict at all).
TEST_F(FollowerGoals, StopEndsTheRunningAndTheQueuedTrajectoryUnderTheirIds) {
  send(moving(), 0.0, CommandStatus::kAccepted, 7);
  send(makeTrajectory(cfg, {0.5}, {{0.2, 0.2, 0.2}}, true, true, 3.0), 0.1, CommandStatus::kQueued, 8);
  f.sample(0.5, d);
  {
    test::ScopedAllocationCount count;
    f.stop(0.5);
    EXPECT_EQ(count.count(), 0u);
  }
  const GoalResult a = f.resultOf(7), b = f.resultOf(8);
  EXPECT_EQ(a.state, GoalState::kPreempted);
  EXPECT_NE(std::string(a.reason).find("stop requested"), std::string::npos) << a.reason;
  EXPECT_EQ(b.state, GoalState::kPreempted);
  EXPECT_NE(std::string(b.reason).find("before its start: stop requested"), std::string::npos) << b.reason;
  // A stream started over a running trajectory ends it too.
  send(moving(), 1.0, CommandStatus::kAccepted, 9);
  StreamSetpoint sp = f.makeSetpoint();
  ASSERT_EQ(f.setSetpoint(sp, 1.1), CommandStatus::kAccepted);
  EXPECT_EQ(f.resultOf(9).state, GoalState::kPreempted);
}

// The history keeps the last GoalHistory::kCapacity verdicts; older ids become unknown (kIdle), not wrong.
TEST_F(FollowerGoals, HistoryKeepsTheLastVerdicts) {
  const std::uint64_t n = GoalHistory::kCapacity + 3;
  for (std::uint64_t id = 1; id <= n + 1; ++id)
    send(moving(), 0.01 * static_cast<double>(id), CommandStatus::kAccepted, id);
  EXPECT_EQ(f.endedGoals().recorded(), n);
  EXPECT_EQ(f.resultOf(n + 1).state, GoalState::kActive);
  for (std::uint64_t id = n + 1 - GoalHistory::kCapacity; id <= n; ++id)
    EXPECT_EQ(f.resultOf(id).state, GoalState::kPreempted) << id;
  EXPECT_EQ(f.resultOf(1).state, GoalState::kIdle);
  EXPECT_EQ(f.resultOf(1).trajectory_id, 1u);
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
