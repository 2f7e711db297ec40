// The paper's controller runs as published (config/paper_code.yaml: as_published, issue 20 item 2): a
// scenario's controller overrides do not reach it, and where the scenario measures collisions the detector
// watches (reaction ignore) without changing a single command.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "compliant/sim/scenario.hpp"
#include "compliant/sim/scenario_runner.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

const char* kPaper =
    "name: t\nduration: 1.0\ncontroller:\n  config: config/paper_code.yaml\n"
    "  options: {torque_rate_limit: 500, velocity_limiting: true}\n"
    "  gains: {feedforward_scale: 0.5}\n";
const char* kCollision =
    "  collision:\n    enabled: true\n    reaction: stop\n    thresholds:\n"
    "      rest: {joint: [2, 2, 2, 2, 1.5, 1.5, 1.5], force: 6, torque: 2}\n"
    "      moving: {joint: [3, 3, 3, 3, 2, 2, 2], force: 10, torque: 3}\n";

TEST(BaselineAsPublished, TheScenariosOverridesDoNotReachIt) {
  const ControllerSetup plain = loadControllerSetup(test::repoPath("config/paper_code.yaml"));
  ASSERT_TRUE(plain.as_published);
  const ControllerSetup s = loadScenarioControllerSetup(test::loadScenarioText(kPaper, "t.yaml"));
  ASSERT_TRUE(s.as_published);
  for (const ArmSetup& a : s.arms) {
    EXPECT_TRUE(std::isinf(a.options.torque_rate_limit));  // its own: none
    EXPECT_FALSE(a.options.velocity_limiting);
    EXPECT_FALSE(a.options.collision.enabled);
    for (const auto& p : a.profiles) EXPECT_EQ(p.second.feedforward_scale, 0.0) << p.first;
  }
  // The shipped config takes the same overrides.
  std::string ours = kPaper;
  ours.replace(ours.find("paper_code"), 10, "frank");
  const ControllerSetup o = loadScenarioControllerSetup(test::loadScenarioText(ours, "t.yaml"));
  EXPECT_EQ(o.arms.front().options.torque_rate_limit, 500.0);
  EXPECT_EQ(o.arms.front().profile("combined").feedforward_scale, 0.5);
}

TEST(BaselineAsPublished, ACollisionBlockOnlyWatches) {
  const ControllerSetup s =
      loadScenarioControllerSetup(test::loadScenarioText(std::string(kPaper) + kCollision, "t.yaml"));
  for (const ArmSetup& a : s.arms) {
    EXPECT_TRUE(a.options.collision.enabled);
    EXPECT_EQ(a.options.collision.reaction, CollisionReaction::kIgnore);
    EXPECT_TRUE(std::isinf(a.options.torque_rate_limit));
  }
}

// The same robot, the paper's controller with the scenario's detector watching and without it: every figure
// of the run the same to the last digit, so the watching changed no command.
TEST(BaselineAsPublished, WatchingChangesNoCommand) {
  Scenario s = test::loadRepoScenario("pin_insertion");
  s.controller_config = test::repoPath("config/paper_code.yaml");
  s.repetitions = 1;
  s.duration = 6.0;
  const RunReport watched = runScenario(s, RunnerOptions{});
  EXPECT_TRUE(std::any_of(watched.notes.begin(), watched.notes.end(),
                          [](const std::string& n) { return n.find("runs as published") != std::string::npos; }));
  EXPECT_TRUE(watched.has("false_positives"));
  s.controller = ControllerOverrides{};  // no collision block: no detector at all
  const RunReport unwatched = runScenario(s, RunnerOptions{});
  for (const char* m : {"rmse_cm_x", "rmse_cm_y", "rmse_cm_z", "max_contact_force_n", "fast_torque_rms_nm",
                        "rate_limited_cycles", "insertion_depth_mm"})
    EXPECT_EQ(watched.value(m), unwatched.value(m)) << m;
}

}  // namespace
}  // namespace compliant
