// Issue 9 item 6 for scenarios: a joint waypoint beyond a position limit of the arm's model is refused
// when the run is assembled, naming the file, the line and the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "compliant/sim/scenario_run.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

std::string writeScenario(const std::string& name, const std::string& waypoint) {
  const std::string path = testing::TempDir() + name + ".yaml";
  std::ofstream f(path);
  f << "name: " << name << "\n"
    << "duration: 0.01\n"
    << "controller: {config: config/frank.yaml, profile: combined}\n"
    << "plant: {model: models/frank.xml}\n"
    << "initial: {keyframe: home}\n"
    << "arms:\n"
    << "  left:\n"
    << "    target: joint_waypoints\n"
    << "    waypoints:\n"
    << "      - {t: 1.0, offset: [0, 0, 0, 0, 0, 0, 0]}\n"
    << "      - " << waypoint << "\n";
  return path;
}

TEST(ScenarioLimits, JointWaypointBeyondAPositionLimitIsRefusedNamingFileLineAndKey) {
  const std::string path = writeScenario("beyond_limit", "{t: 2.0, q: [0, 10.0, 0, 0, 0, 0, 0]}");
  const Scenario s = loadScenario(path, test::repoRoot());
  try {
    ScenarioRun run(s, 0);
    FAIL() << "a waypoint at 10 rad on joint 2 was accepted";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":11: arms.left.waypoints[1].q"), std::string::npos) << what;
    EXPECT_NE(what.find("left_joint_2 = 10 rad"), std::string::npos) << what;
    EXPECT_NE(what.find("outside the limits"), std::string::npos) << what;
  }
}

TEST(ScenarioLimits, RelativeWaypointIsCheckedFromTheInitialConfiguration) {
  // An offset of -6 rad takes joint 4 past its limits (±2.57 rad) from any initial configuration.
  const std::string path = writeScenario("offset_beyond", "{t: 2.0, offset: [0, 0, 0, -6.0, 0, 0, 0]}");
  const Scenario s = loadScenario(path, test::repoRoot());
  EXPECT_THROW(ScenarioRun(s, 0), ScenarioError);
  // Within the limits: accepted.
  const Scenario ok =
      loadScenario(writeScenario("within", "{t: 2.0, offset: [0, 0, 0, 0.2, 0, 0, 0]}"), test::repoRoot());
  EXPECT_NO_THROW(ScenarioRun(ok, 0));
}

}  // namespace
}  // namespace compliant
