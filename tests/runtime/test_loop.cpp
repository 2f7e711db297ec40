// ControlLoop, ArmRuntime, MockHardware, telemetry and the fault log, on Frank's two arms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include "compliant/runtime/telemetry_logger.hpp"
#include "support/frank_rig.hpp"

namespace compliant {
namespace {

using test::frankPosture;
using test::FrankRig;
using test::onePointTrajectory;

TEST(MockHardware, IntegratesDecoupledUnitInertiaJoints) {
  MockArmConfig a;
  a.description = {"a", {"j0", "j1"}};
  MockHardware hw({a});
  std::vector<JointState> s(1, JointState(2));
  std::vector<Eigen::VectorXd> tau(1, Eigen::Vector2d(1.0, -2.0));
  ASSERT_TRUE(hw.write(tau));
  for (int k = 0; k < 1000; ++k) hw.advance(0.001);
  ASSERT_TRUE(hw.read(s));
  EXPECT_NEAR(hw.time(), 1.0, 1e-9);
  EXPECT_NEAR(s[0].dq[0], 1.0, 1e-9);  // q̈ = τ / 1 for 1 s
  EXPECT_NEAR(s[0].dq[1], -2.0, 1e-9);
  EXPECT_NEAR(s[0].q[0], 0.5, 2e-3);  // ½ a t²
  EXPECT_DOUBLE_EQ(s[0].tau_J[1], -2.0);
  std::vector<Eigen::VectorXd> wrong(1, Eigen::VectorXd::Zero(3));
  EXPECT_FALSE(hw.write(wrong));
  hw.failReads(true);
  EXPECT_FALSE(hw.read(s));
  a.inertia = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(MockHardware({a}), compliant::InvalidArgument);
}

TEST(ControlLoop, RejectsArmsThatDoNotMatchTheHardware) {
  FrankRig rig;
  std::vector<ArmRuntime*> swapped = {rig.arms[1].get(), rig.arms[0].get()};
  EXPECT_THROW(ControlLoop(*rig.hw, swapped), RuntimeError);
  std::vector<ArmRuntime*> one = {rig.arms[0].get()};
  EXPECT_THROW(ControlLoop(*rig.hw, one), RuntimeError);
  LoopOptions bad;
  bad.period = 0.0;
  std::vector<ArmRuntime*> both = {rig.arms[0].get(), rig.arms[1].get()};
  EXPECT_THROW(ControlLoop(*rig.hw, both, bad), RuntimeError);
}

TEST(ControlLoop, FirstCycleHoldsTheMeasuredPosition) {
  FrankRig rig;
  ASSERT_TRUE(rig.loop->cycle());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(rig.arms[i]->desired().q.isApprox(frankPosture()));
    EXPECT_TRUE(rig.arms[i]->controller().started());
    EXPECT_LT(rig.hw->lastTorque(i).cwiseAbs().maxCoeff(), 1e-9);  // at rest on target: no torque
  }
  EXPECT_EQ(rig.loop->run(999), StopReason::kCycleLimit);
  EXPECT_EQ(rig.loop->cycles(), 1000u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((rig.hw->position(i) - frankPosture()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(ControlLoop, TrajectoryMovesTheArmAndReportsSuccess) {
  FrankRig rig;
  ASSERT_TRUE(rig.loop->cycle());
  JointTrajectory traj;
  traj.joint_names = rig.arms[0]->jointNames();
  JointTrajectoryPoint p;
  p.time_from_start = 1.0;
  Eigen::VectorXd goal = frankPosture();
  goal[3] += 0.3;
  goal[1] -= 0.2;
  p.positions.assign(goal.data(), goal.data() + 7);
  p.velocities.assign(7, 0.0);
  traj.points.push_back(p);
  std::uint64_t seq = 0;
  ASSERT_TRUE(rig.arms[0]->sendTrajectory(traj, &seq).ok);
  rig.loop->run(4000);
  ArmFeedback fb;
  ASSERT_TRUE(rig.arms[0]->pollFeedback(fb));
  EXPECT_EQ(fb.trajectory_seq, seq);
  EXPECT_EQ(fb.goal.trajectory_id, seq);
  EXPECT_EQ(fb.last_motion_status, CommandStatus::kAccepted);
  EXPECT_TRUE(rig.arms[0]->desired().q.isApprox(goal));
  EXPECT_LT((rig.hw->position(0) - goal).cwiseAbs().maxCoeff(), 0.02);            // the arm went there
  EXPECT_LT((rig.hw->position(1) - frankPosture()).cwiseAbs().maxCoeff(), 1e-6);  // the other held
  EXPECT_FALSE(rig.arms[0]->pollFeedback(fb));                                    // nothing new since
}

TEST(ControlLoop, InvalidTrajectoryIsRejectedOnTheSenderSide) {
  FrankRig rig;
  JointTrajectory traj;
  traj.joint_names = {"no_such_joint"};
  JointTrajectoryPoint p;
  p.time_from_start = 1.0;
  p.positions = {0.0};
  traj.points.push_back(p);
  const Validation v = rig.arms[0]->sendTrajectory(traj);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.reason.empty());
}

TEST(ControlLoop, AFirstPointTooFarForItsTimeIsRefusedByTheLoopAndTheArmHolds) {
  // Issue 9 item 6: 0.5 rad away at 1 ms or 0.1 s; every segment is fine (one point), the join is not.
  for (const double t : {0.001, 0.1}) {
    FrankRig rig;
    ASSERT_TRUE(rig.loop->cycle());
    Eigen::VectorXd far = frankPosture();
    far[1] += 0.5;
    std::uint64_t seq = 0;
    ASSERT_TRUE(rig.arms[0]->sendTrajectory(onePointTrajectory(*rig.arms[0], far, t), &seq).ok);
    rig.loop->run(500);
    ArmFeedback fb;
    ASSERT_TRUE(rig.arms[0]->pollFeedback(fb));
    EXPECT_EQ(fb.trajectory_seq, seq);
    EXPECT_EQ(fb.last_motion_status, CommandStatus::kRejectedLimits) << t;
    EXPECT_EQ(rig.arms[0]->status().commands_rejected, 1u);
    EXPECT_NE(std::string(rig.arms[0]->follower().lastRejection()).find("joint 'left_joint_2'"), std::string::npos)
        << rig.arms[0]->follower().lastRejection();
    EXPECT_TRUE(rig.arms[0]->desired().q.isApprox(frankPosture()));  // still holding where it was
    EXPECT_LT((rig.hw->position(0) - frankPosture()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(ControlLoop, PoolExhaustionIsReportedNotBlocking) {
  ArmRuntimeOptions few;
  few.trajectory_buffers = 2;
  FrankRig rig(ClockKind::kSimulated, {}, 16, few);
  const JointTrajectory traj = onePointTrajectory(*rig.arms[0], frankPosture(), 0.5);
  EXPECT_TRUE(rig.arms[0]->sendTrajectory(traj).ok);
  EXPECT_TRUE(rig.arms[0]->sendTrajectory(traj).ok);
  const Validation v = rig.arms[0]->sendTrajectory(traj);  // the loop has not run: both in flight
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("in flight"), std::string::npos);
  rig.loop->run(3);  // takes both (the older is superseded), holds the newer for one cycle, releases
  EXPECT_TRUE(rig.arms[0]->sendTrajectory(traj).ok);
  EXPECT_EQ(rig.arms[0]->status().trajectories_superseded, 1u);
}

TEST(ControlLoop, CommandsOfOneCycleApplyInSendingOrder) {
  FrankRig rig;
  ASSERT_TRUE(rig.loop->cycle());
  ArmRuntime& arm = *rig.arms[0];
  StreamSetpoint sp = arm.follower().makeSetpoint();
  sp.positions = frankPosture();
  sp.positions[0] += 0.2;
  const JointTrajectory traj = onePointTrajectory(arm, frankPosture(), 2.0);

  arm.sendTrajectory(traj);  // older
  arm.sendSetpoint(sp);      // newer: wins
  ASSERT_TRUE(rig.loop->cycle());
  EXPECT_EQ(arm.follower().mode(), FollowerMode::kStreaming);

  arm.sendSetpoint(sp);      // older
  arm.sendTrajectory(traj);  // newer: wins
  ASSERT_TRUE(rig.loop->cycle());
  EXPECT_EQ(arm.follower().mode(), FollowerMode::kTrajectory)
      << toString(arm.status().last_motion_status) << ": " << arm.follower().lastRejection();

  arm.requestStop();
  ASSERT_TRUE(rig.loop->cycle());
  EXPECT_EQ(arm.follower().mode(), FollowerMode::kStopping);
  EXPECT_EQ(arm.follower().result().state, GoalState::kPreempted);
}

TEST(ControlLoop, GainsAndBlendReachTheController) {
  FrankRig rig;
  ASSERT_TRUE(rig.loop->cycle());
  GainSet g = rig.arms[1]->controller().activeGains();
  g.joint_stiffness.setConstant(33.0);
  const std::uint64_t seq = rig.arms[1]->sendGains(g, 0.0);
  ASSERT_TRUE(rig.loop->cycle());
  ASSERT_TRUE(rig.loop->cycle());
  EXPECT_EQ(rig.arms[1]->status().gains_seq, seq);
  EXPECT_DOUBLE_EQ(rig.arms[1]->controller().activeGains().joint_stiffness[4], 33.0);
  const GainSet task = rig.setup.arm("right").profile("task");
  rig.arms[1]->sendBlend(1.0, 0.0);
  ASSERT_TRUE(rig.loop->cycle());
  ASSERT_TRUE(rig.loop->cycle());
  EXPECT_TRUE(rig.arms[1]->controller().activeGains().task_stiffness.isApprox(task.task_stiffness));
  GainSet wrong(3);
  EXPECT_THROW(rig.arms[1]->sendGains(wrong), RuntimeError);
  StreamSetpoint short_sp;
  short_sp.positions = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(rig.arms[1]->sendSetpoint(short_sp), RuntimeError);
}

TEST(ControlLoop, TelemetryDropsAndCountsWhenNobodyDrains) {
  LoopOptions o;
  o.telemetry_capacity = 8;
  FrankRig rig(ClockKind::kSimulated, o);
  EXPECT_EQ(rig.loop->run(100), StopReason::kCycleLimit);
  const LoopStats s = rig.loop->stats();
  EXPECT_EQ(s.telemetry_pushed, 8u);
  EXPECT_EQ(s.telemetry_dropped, 92u);
  // The ring keeps the oldest samples in order; draining makes room again.
  std::uint64_t expected = 0;
  while (const CycleSample* c = rig.loop->telemetry().front()) {
    EXPECT_EQ(c->cycle, expected++);
    EXPECT_EQ(c->arms.size(), 2u);
    rig.loop->telemetry().pop();
  }
  EXPECT_EQ(expected, 8u);
  rig.loop->run(5);
  EXPECT_EQ(rig.loop->stats().telemetry_pushed, 13u);
}

TEST(ControlLoop, LoggerWritesOneCsvRowPerCycle) {
  FrankRig rig;
  const std::string path = ::testing::TempDir() + "runtime_telemetry.csv";
  {
    TelemetryLogger logger(*rig.loop, path);
    logger.start();
    rig.loop->start(500);
    rig.loop->join();
    logger.stop();
    EXPECT_EQ(logger.rowsWritten(), 500u);
  }
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  EXPECT_NE(header.find("left.tau_f.6"), std::string::npos);
  EXPECT_NE(header.find("right.status"), std::string::npos);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 500);
  EXPECT_EQ(rig.loop->telemetryDropped(), 0u);
  std::remove(path.c_str());
}

TEST(ControlLoop, FaultFreezesTheLastCyclesAndCanStopTheLoop) {
  LoopOptions o;
  o.fault_log_length = 16;
  o.stop_on_fault = true;
  FrankRig rig(ClockKind::kSimulated, o);
  EXPECT_EQ(rig.loop->run(40), StopReason::kCycleLimit);
  FaultReport report;
  EXPECT_FALSE(rig.loop->takeFaultReport(report));
  Eigen::VectorXd bad = rig.hw->position(1);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  rig.hw->setPosition(1, bad);
  EXPECT_EQ(rig.loop->run(100), StopReason::kFault);
  ASSERT_TRUE(rig.loop->takeFaultReport(report));
  EXPECT_EQ(report.arm, 1u);
  EXPECT_EQ(report.status, ControlStatus::kNonFiniteInput);
  EXPECT_EQ(report.cycle, 40u);
  ASSERT_EQ(report.samples.size(), 16u);  // the ring was full: the last 16 cycles, oldest first
  EXPECT_EQ(report.samples.front().cycle, 25u);
  EXPECT_EQ(report.samples.back().cycle, 40u);
  EXPECT_EQ(report.samples.back().arms[1].status, ControlStatus::kNonFiniteInput);
  EXPECT_EQ(report.samples[14].arms[1].status, ControlStatus::kOk);
  EXPECT_FALSE(rig.loop->takeFaultReport(report));  // taken once
  std::ostringstream csv;
  writeFaultReportCsv(csv, report, rig.loop->armNames());
  EXPECT_NE(csv.str().find("\"NaN or Inf"), std::string::npos);
  EXPECT_EQ(rig.loop->stats().fault_reports, 1u);
}

TEST(ControlLoop, PersistentReadFailuresEndTheRun) {
  LoopOptions o;
  o.max_consecutive_read_failures = 5;
  FrankRig rig(ClockKind::kSimulated, o);
  rig.loop->run(10);
  rig.hw->failReads(true);
  EXPECT_EQ(rig.loop->run(100), StopReason::kHardwareRead);
  EXPECT_EQ(rig.loop->stats().read_failures, 5u);
  EXPECT_EQ(rig.loop->cycles(), 15u);
}

TEST(ControlLoop, StopFlagEndsAThreadedRun) {
  FrankRig rig;
  rig.loop->start();  // no cycle limit
  while (rig.loop->cycles() < 100) std::this_thread::yield();
  rig.loop->requestStop();
  rig.loop->join();
  EXPECT_FALSE(rig.loop->running());
  EXPECT_EQ(rig.loop->stats().stop_reason, StopReason::kRequested);
  EXPECT_GE(rig.loop->cycles(), 100u);
}

// The wall-clock path: 200 cycles at 1 kHz. Only sanity is asserted, never timing thresholds.
TEST(ControlLoop, WallClockRunReportsStatistics) {
  LoopOptions o;
  o.realtime.prefault_stack = 64 * 1024;
  FrankRig rig(ClockKind::kWall, o);
  rig.loop->start(200);  // in its own thread: SCHED_FIFO, if granted, must not stay on the test's thread
  rig.loop->join();
  const LoopStats s = rig.loop->stats();
  EXPECT_EQ(s.stop_reason, StopReason::kCycleLimit);
  EXPECT_EQ(s.cycles, 200u);
  EXPECT_EQ(s.compute.count, 200u);
  EXPECT_EQ(s.period.count, 199u);
  EXPECT_EQ(s.wake_latency.count, 200u);
  EXPECT_LE(s.compute.p50, s.compute.p99);
  EXPECT_LE(s.compute.p99, s.compute.max);
  EXPECT_GT(s.period.max, 0.0);
  EXPECT_GT(rig.hw->time(), 0.1);  // the mock's wall clock moved on (≈ 0.2 s)
  if (!s.realtime.notice.empty()) {
    EXPECT_FALSE(s.realtime.fifo && s.realtime.memory_locked);
  }
  std::printf(
      "wall clock, 200 cycles: compute p50 %.1f µs p99 %.1f µs max %.1f µs; period p50 %.1f µs "
      "p99 %.1f µs max %.1f µs; overruns %llu; fifo %d mlock %d\n",
      s.compute.p50 * 1e6, s.compute.p99 * 1e6, s.compute.max * 1e6, s.period.p50 * 1e6, s.period.p99 * 1e6,
      s.period.max * 1e6, static_cast<unsigned long long>(s.overruns), s.realtime.fifo, s.realtime.memory_locked);
}

}  // namespace
}  // namespace compliant
