// The C++ side of what the Python package drives (python/src/bind_sim.cpp): a ScenarioRun built with
// ScenarioRunOptions{targets = false, record = false}, commanded from outside through ArmRuntime's channels,
// a PoseTargetSource and ScenarioRun::setExternalForce. The loop thread allocates nothing while it runs
// such a run (tests/support/allocation_counter.cpp counts operator new and malloc), the run is not bounded by
// the scenario's duration, and the external force acts like a scenario disturbance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "compliant/model/kinematics.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#include "compliant/sim/scenario_run.hpp"
#include "compliant/sim/scenario_targets.hpp"
#include "support/allocation_counter.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

ScenarioRunOptions commanded() {
  ScenarioRunOptions o;
  o.targets = false;
  o.record = false;
  return o;
}

Eigen::Vector3d toolPosition(const ScenarioRun& run, std::size_t arm) {
  const RobotModel& m = run.loop().arm(arm).controller().model();
  KinematicsData kin(m);
  kin.compute(run.loop().measuredState(arm).q, KinematicsData::kPose);
  return (m.basePoseInRoot() * kin.tipPose()).translation();
}

TEST(CommandedRun, ArmsHoldWithoutTheScenarioTargetsAndRunPastTheDuration) {
  const Scenario s = test::loadRepoScenario("tracking");  // sine targets on both arms, 6 s
  ScenarioRun run(s, 0, nullptr, commanded());
  const std::size_t n = run.totalCycles() + 500;
  EXPECT_EQ(run.advance(n), n);  // no record: not bounded by the duration
  for (std::size_t i = 0; i < run.loop().numArms(); ++i) {
    EXPECT_FALSE(run.loop().arm(i).status().reference_source_active);
    EXPECT_EQ(run.loop().arm(i).status().mode, FollowerMode::kHold);
  }
  ScenarioRun as_written(s, 0);  // the default: the scenario's targets, bounded by its duration
  EXPECT_EQ(as_written.advance(n), as_written.totalCycles());
  EXPECT_TRUE(as_written.loop().arm(0).status().reference_source_active);
}

TEST(CommandedRun, TheCounterSeesAllocations) {  // or the test below measures nothing
  test::ScopedAllocationCount count;
  auto v = std::make_unique<std::vector<double>>(100);
  EXPECT_GE(count.count(), 2u);
  EXPECT_EQ(v->size(), 100u);
}

TEST(CommandedRun, CommandsPoseTargetAndExternalForceAllocateNothing) {
  const Scenario s = test::loadRepoScenario("tracking");
  ScenarioRun run(s, 0, nullptr, commanded());
  ASSERT_EQ(run.advance(10), 10u);
  // Left: a tool pose target 3 cm up, through a PoseTargetSource. Right: streamed setpoints.
  ArmRuntime& left = run.loop().arm(0);
  PoseTargetSource pose(left.controller().model(), s.plant.control_period);
  const Eigen::Vector3d p0 = toolPosition(run, 0);
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  {
    const RobotModel& m = left.controller().model();
    KinematicsData kin(m);
    kin.compute(run.loop().measuredState(0).q, KinematicsData::kPose);
    goal = m.basePoseInRoot() * kin.tipPose();
  }
  goal.translation().z() += 0.03;
  pose.setTarget(goal);
  left.setReferenceSource(&pose);
  ArmRuntime& right = run.loop().arm(1);
  StreamSetpoint sp;
  sp.positions = run.loop().measuredState(1).q;
  sp.positions[3] += 0.1;
  right.sendSetpoint(sp);
  run.setExternalForce("right_forearm_link", Eigen::Vector3d(0.0, 0.0, -20.0), Eigen::Vector3d::Zero());
  ASSERT_EQ(run.advance(50), 50u);  // the source's begin(), the first setpoint: uncounted
  std::size_t ran = 0, allocations = 0;
  {
    test::ScopedAllocationCount count;
    for (int k = 0; k < 30; ++k) {  // a producer sending between chunks, as the binding does
      right.sendSetpoint(sp);
      ran += run.advance(100);
    }
    allocations = count.count();
  }
  EXPECT_EQ(ran, 3000u);
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(left.status().reference_source_active);
  EXPECT_LT((toolPosition(run, 0) - goal.translation()).norm(), 0.005);
  EXPECT_GT((toolPosition(run, 0) - p0).norm(), 0.025);
  EXPECT_EQ(run.loop().stats().controller_faults, 0u);
}

TEST(CommandedRun, ExternalForcePushesAndClearingReleases) {
  const Scenario s = test::loadRepoScenario("tracking");
  ScenarioRun run(s, 0, nullptr, commanded());
  ASSERT_EQ(run.advance(200), 200u);
  const int body = run.plant().bodyId("left_bracelet_link");
  const Eigen::Vector3d b0 = run.plant().bodyPosition(body);
  EXPECT_THROW(run.setExternalForce("no_body", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()), SimError);
  run.setExternalForce("left_bracelet_link", Eigen::Vector3d(0.0, 0.0, -10.0), Eigen::Vector3d::Zero());
  run.setExternalForce("left_bracelet_link", Eigen::Vector3d(0.0, 0.0, -30.0), Eigen::Vector3d::Zero());  // replaces
  run.advance(1500);
  const double pushed = b0.z() - run.plant().bodyPosition(body).z();
  EXPECT_GT(pushed, 0.005);
  run.clearExternalForces();
  run.advance(3000);
  EXPECT_LT((run.plant().bodyPosition(body) - b0).norm(), 0.3 * pushed);
}

}  // namespace
}  // namespace compliant
