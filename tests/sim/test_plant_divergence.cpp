// The plant stops a diverging simulation itself (issue 19 item 3): a force no robot survives makes MuJoCo's
// state explode (or trip its bad-qacc reset); the plant's advance() throws a SimError naming the cause before
// the controller reads the garbage, keeps refusing until reset(), and a normal run raises nothing. MuJoCo's
// warnings and errors come through the library: no MUJOCO_LOG.TXT in the working directory, no exit().
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "compliant/sim/scenario_run.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

using test::FrankPlant;

// u = what holds each arm where it is now (MuJoCo's bias forces at the link dofs) [N·m].
std::vector<Eigen::VectorXd> holding(const MujocoPlant& p) {
  std::vector<Eigen::VectorXd> u(2, Eigen::VectorXd(7));
  for (std::size_t i = 0; i < 2; ++i)
    for (int j = 0; j < 7; ++j) u[i][j] = p.data()->qfrc_bias[p.arm(i).dof_adr[static_cast<std::size_t>(j)]];
  return u;
}

// Holds the arms for up to `periods` periods; the SimError's message, "" if none was thrown.
std::string holdFor(MujocoPlant& p, int periods) {
  try {
    for (int k = 0; k < periods; ++k) {
      p.write(holding(p));
      p.advance(p.options().control_period);
    }
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

// Runs in a fresh temporary directory and goes back to where it was.
class InTemporaryDirectory {
 public:
  explicit InTemporaryDirectory(const std::string& name)
      : previous_(std::filesystem::current_path()), dir_(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
  }
  ~InTemporaryDirectory() {
    std::filesystem::current_path(previous_);
    std::filesystem::remove_all(dir_);
  }
  bool holds(const std::string& file) const { return std::filesystem::exists(dir_ / file); }

 private:
  std::filesystem::path previous_, dir_;
};

TEST(PlantDivergence, HugeForceStopsTheRunWithASimErrorThatNamesTheCause) {
  for (const bool realistic : {false, true}) {
    SCOPED_TRACE(realistic ? "realistic plant" : "ideal plant");
    PlantOptions po = test::frankPlantOptions();
    if (realistic) applyPlantPreset(po, PlantPreset::kRealistic);
    FrankPlant f(po);
    MujocoPlant& p = *f.plant;
    ASSERT_EQ(holdFor(p, 10), "");  // the arms held: nothing to report
    const int b = p.bodyId("left_bracelet_link");
    p.applyForce(b, Eigen::Vector3d(0, 0, 1e9), p.bodyPosition(b));
    const std::string what = holdFor(p, 10);
    ASSERT_FALSE(what.empty()) << "10 periods under 1e9 N and nothing failed";
    std::printf("  %s\n", what.c_str());
    EXPECT_NE(what.find("diverged"), std::string::npos) << what;
    EXPECT_NE(what.find("t = "), std::string::npos) << what;   // when
    EXPECT_NE(what.find("left_"), std::string::npos) << what;  // where: the left arm's joint (or body)
    // Never the garbage: read() refuses, and advance() keeps refusing, until reset().
    std::vector<JointState> s(2, JointState(7));
    EXPECT_FALSE(p.read(s));
    EXPECT_THROW(p.advance(0.001), SimError);
    p.clearForces();
    p.reset("home", {});
    EXPECT_TRUE(p.read(s));
    EXPECT_EQ(holdFor(p, 10), "");
  }
}

// MuJoCo's own check: a velocity beyond mjMAXVAL (1e10) trips mjWARN_BADQVEL (MuJoCo resets its state and
// would step on as if nothing happened); the plant names the warning and the joint.
TEST(PlantDivergence, MujocosBadStateWarningIsASimError) {
  FrankPlant f;
  MujocoPlant& p = *f.plant;
  const int dof = p.arm(1).dof_adr[3];
  p.data()->qvel[dof] = 1e11;
  const std::string what = holdFor(p, 1);
  EXPECT_NE(what.find("QVEL"), std::string::npos) << what;
  EXPECT_NE(what.find("right_joint_4"), std::string::npos) << what;
  EXPECT_NE(std::string(p.lastWarning()).find("QVEL"), std::string::npos) << p.lastWarning();
}

// A warning leaves no MUJOCO_LOG.TXT in the working directory (MuJoCo's default handler appends to it).
TEST(PlantDivergence, WarningsWriteNoLogFile) {
  InTemporaryDirectory tmp("compliant_test_plant_divergence_log");
  FrankPlant f;
  f.plant->data()->qvel[f.plant->arm(0).dof_adr[0]] = std::nan("");
  EXPECT_NE(holdFor(*f.plant, 1), "");
  EXPECT_GT(f.plant->warnings(), 0u);
  EXPECT_NE(f.plant->lastWarning()[0], '\0');  // it reached the plant
  EXPECT_FALSE(tmp.holds("MUJOCO_LOG.TXT"));
}

// A MuJoCo error becomes a SimError (the default handler writes the log and calls exit()).
TEST(PlantDivergence, MujocoErrorIsASimError) {
  InTemporaryDirectory tmp("compliant_test_plant_divergence_error");
  FrankPlant f;
  mjData* d = f.plant->data();
  EXPECT_THROW(mj_stackAlloc(d, d->nstack + 1), SimError);
  EXPECT_FALSE(tmp.holds("MUJOCO_LOG.TXT"));
}

// The same through a scenario run (what FrankSim.apply_force + step does), and a normal run raises nothing.
TEST(PlantDivergence, ScenarioRunStopsOnAHugeForceAndRunsOtherwise) {
  const Scenario s = test::loadRepoScenario("human_push");
  ScenarioRunOptions o;
  o.targets = false;
  o.record = false;
  {
    ScenarioRun run(s, 0, nullptr, o);
    EXPECT_NO_THROW(run.advance(500));
    EXPECT_EQ(run.plant().warnings(), 0u);
  }
  ScenarioRun run(s, 0, nullptr, o);
  run.setExternalForce("right_bracelet_link", Eigen::Vector3d(0, 0, 1e9), Eigen::Vector3d::Zero());
  try {
    run.advance(10);
    ADD_FAILURE() << "10 cycles under 1e9 N and nothing failed";
  } catch (const SimError& e) {
    std::printf("  %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("right_"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace compliant
