// Scenario-level controller overrides (controller.options, .gains, .collision and the same per variant):
// they reach the set-up of every arm, a variant's go over the scenario's, and a wrong one is reported with
// the scenario file, the line of the offending key and its scenario key (the set-up loader checks values).
#include <gtest/gtest.h>

#include <string>

#include "compliant/sim/scenario.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

Scenario loadText(const std::string& text) { return test::loadScenarioText(text, "overrides_test.yaml"); }

std::string errorOf(const std::string& text) { return test::scenarioTextError(text, "overrides_test.yaml"); }

const char* kHead = "name: t\nduration: 1.0\ncontroller:\n  config: config/frank.yaml\n";  // 4 lines

TEST(ScenarioOverrides, OptionsAndGainsReachEveryArmAndProfile) {
  const Scenario s = loadText(std::string(kHead) +
                              "  options:\n"
                              "    limits: {tool_speed_limit: 0.25}\n"
                              "    damping_design: {enabled: true, task_ratio: [1, 1, 1, 1, 1, 1]}\n"
                              "  gains: {feedforward_scale: 0.5}\n");
  const ControllerSetup setup = loadScenarioControllerSetup(s);
  ASSERT_EQ(setup.arms.size(), 2u);
  for (const ArmSetup& a : setup.arms) {
    EXPECT_EQ(a.options.limits.tool_speed_limit, 0.25);
    EXPECT_TRUE(a.options.damping_design.enabled);
    EXPECT_EQ(a.options.damping_design.task_ratio[2], 1.0);
    EXPECT_EQ(a.options.torque_rate_limit, 1000.0);  // the config's other options stay
    ASSERT_EQ(a.profiles.size(), 3u);
    for (const auto& p : a.profiles) EXPECT_EQ(p.second.feedforward_scale, 0.5) << p.first;
    EXPECT_EQ(a.profile("combined").task_stiffness(0, 0), 1000.0);  // the profile's other gains stay
  }
  // Without overrides: the config's (feed-forward and design off).
  const ControllerSetup plain = loadScenarioControllerSetup(loadText(kHead));
  EXPECT_FALSE(plain.arms.front().options.damping_design.enabled);
  EXPECT_EQ(plain.arms.front().profile("combined").feedforward_scale, 0.0);
}

TEST(ScenarioOverrides, AVariantsOverridesGoOverTheScenarios) {
  const Scenario s = loadText(std::string(kHead) +
                              "  options: {limits: {tool_speed_limit: 0.25, task_force_limit: 40}}\n"
                              "  gains: {feedforward_scale: 1}\n"
                              "  collision:\n"
                              "    enabled: true\n"
                              "    reaction: stop\n"
                              "    thresholds:\n"
                              "      rest: {joint: [2, 2, 2, 2, 1.5, 1.5, 1.5], force: 6, torque: 2}\n"
                              "      moving: {joint: [3, 3, 3, 3, 2, 2, 2], force: 10, torque: 3}\n"
                              "variants:\n"
                              "  - {name: base}\n"
                              "  - name: v\n"
                              "    controller:\n"
                              "      options: {limits: {tool_speed_limit: 0.5}, collision: {retract_distance: 0.02}}\n"
                              "      gains: {feedforward_scale: 0, task_damping: 9}\n");
  ASSERT_EQ(s.variants.size(), 2u);
  const ArmSetup base = loadScenarioControllerSetup(s, &s.variants[0]).arms.front();
  EXPECT_EQ(base.options.limits.tool_speed_limit, 0.25);
  EXPECT_EQ(base.profile("combined").feedforward_scale, 1.0);
  const ArmSetup v = loadScenarioControllerSetup(s, &s.variants[1]).arms.front();
  EXPECT_EQ(v.options.limits.tool_speed_limit, 0.5);   // the variant's
  EXPECT_EQ(v.options.limits.task_force_limit, 40.0);  // the scenario's, merged map by map
  EXPECT_TRUE(v.options.collision.enabled);            // controller.collision, with the variant's key in it
  EXPECT_EQ(v.options.collision.reaction, CollisionReaction::kStop);
  EXPECT_EQ(v.options.collision.retract_distance, 0.02);
  EXPECT_EQ(v.profile("combined").feedforward_scale, 0.0);
  EXPECT_EQ(v.profile("task").task_damping(1, 1), 9.0);
  // A copy of the scenario shares the file's YAML; assigning overrides rebinds, never writes through.
  Scenario copy = s;
  copy.variants[1].controller = copy.variants[0].controller;
  EXPECT_EQ(loadScenarioControllerSetup(s, &s.variants[1]).arms.front().options.limits.tool_speed_limit, 0.5);
}

TEST(ScenarioOverrides, ErrorsNameTheScenarioLineAndKey) {
  const std::string range = errorOf(std::string(kHead) + "  options:\n    limits:\n      tool_speed_limit: -1\n");
  EXPECT_NE(range.find("overrides_test.yaml:7: controller.options.limits.tool_speed_limit"), std::string::npos)
      << range;
  const std::string unknown = errorOf(std::string(kHead) + "  options: {no_such_option: 1}\n");
  EXPECT_NE(unknown.find("overrides_test.yaml:5: controller.options.no_such_option: unknown option"), std::string::npos)
      << unknown;
  const std::string size =
      errorOf(std::string(kHead) + "  options:\n    damping_design: {enabled: true, task_ratio: [1, 1]}\n");
  EXPECT_NE(size.find("overrides_test.yaml:6: controller.options.damping_design.task_ratio"), std::string::npos)
      << size;
  const std::string gain = errorOf(std::string(kHead) + "  gains:\n    feedforward_scale: 2\n");
  EXPECT_NE(gain.find("overrides_test.yaml:6: controller.gains.feedforward_scale"), std::string::npos) << gain;
  const std::string typo = errorOf(std::string(kHead) + "  gains: {feedforward: 1}\n");
  EXPECT_NE(typo.find("controller.gains.feedforward: unknown key"), std::string::npos) << typo;
  const std::string not_map = errorOf(std::string(kHead) + "  options: [1, 2]\n");
  EXPECT_NE(not_map.find("controller.options: expected a map"), std::string::npos) << not_map;
  const std::string twice =
      errorOf(std::string(kHead) + "  options: {collision: {enabled: false}}\n  collision: {enabled: false}\n");
  EXPECT_NE(twice.find("controller.collision: given twice"), std::string::npos) << twice;
  const std::string variant = errorOf(std::string(kHead) +
                                      "variants:\n"
                                      "  - {name: a}\n"
                                      "  - name: b\n"
                                      "    controller:\n"
                                      "      options: {damping_design: {joint_ratio: 20}}\n");
  EXPECT_NE(variant.find("overrides_test.yaml:9: variants[1].controller.options.damping_design.joint_ratio"),
            std::string::npos)
      << variant;
  const std::string variant_key = errorOf(std::string(kHead) + "variants:\n  - {name: a, controller: {limits: {}}}\n");
  EXPECT_NE(variant_key.find("variants[0].controller.limits: unknown key"), std::string::npos) << variant_key;
}

// The gain rules reach the overrides through the loader: a matrix no single entry of which is out of range, but
// which is not positive semi-definite (eigenvalues 4, -2, ...), is refused naming the scenario's line and key.
TEST(ScenarioOverrides, GainOverridesObeyTheGainRules) {
  const std::string indefinite =
      errorOf(std::string(kHead) +
              "  gains:\n"
              "    task_stiffness: [1, 3, 0, 0, 0, 0,  3, 1, 0, 0, 0, 0,  0, 0, 1, 0, 0, 0,\n"
              "                     0, 0, 0, 1, 0, 0,  0, 0, 0, 0, 1, 0,  0, 0, 0, 0, 0, 1]\n");
  EXPECT_NE(indefinite.find("overrides_test.yaml:6: controller.gains.task_stiffness"), std::string::npos) << indefinite;
  EXPECT_NE(indefinite.find("not positive semi-definite (eigenvalue -2)"), std::string::npos) << indefinite;
}

}  // namespace
}  // namespace compliant
