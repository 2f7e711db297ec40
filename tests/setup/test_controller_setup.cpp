#include <gtest/gtest.h>

#include <cmath>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

std::string configDir() { return test::repoPath("config"); }

const char* kValid = R"(urdf: ../models/gen3_2f85.urdf
arms:
  arm: {base_link: base_link, tip_link: tool_frame}
options:
  rotor_inertia: 0.3
  torque_sensor_sign: -1
observer_gains: {L: 75, Lp: 20, Li: 0}
profiles:
  soft:
    joint_stiffness: [1, 2, 3, 4, 5, 6, 7]
    joint_damping: 1
    task_stiffness: [100, 100, 100, 10, 10, 10]
    task_damping: 2
initial_profile: soft
)";

std::string errorOf(const std::string& yaml) {
  try {
    loadControllerSetupFromString(yaml, configDir(), "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ConfigLoader, ShippedConfigurationsLoadAndBuildControllers) {
  for (const char* file : {"gen3.yaml", "frank.yaml"}) {
    const ControllerSetup setup = loadControllerSetup(configDir() + "/" + file);
    for (const ArmSetup& arm : setup.arms) {
      EXPECT_EQ(arm.model.dof(), 7u) << file << " " << arm.name;
      EXPECT_EQ(arm.profiles.size(), 3u);
      for (const char* profile : {"combined", "joint", "task"}) {
        EXPECT_NO_THROW(CompliantController(arm.model, arm.options, arm.profile(profile))) << profile;
      }
      EXPECT_DOUBLE_EQ(arm.profile("combined").task_stiffness(0, 0), 1000.0);
      EXPECT_DOUBLE_EQ(arm.profile("combined").task_stiffness(3, 3), 22.5);  // the paper's 45 on ½θ
      EXPECT_DOUBLE_EQ(arm.profile("joint").joint_stiffness[0], 120.0);
      EXPECT_DOUBLE_EQ(arm.options.torque_sensor_sign, -1.0);
    }
  }
  const ControllerSetup frank = loadControllerSetup(configDir() + "/frank.yaml");
  EXPECT_EQ(frank.arm("left").model.jointNames()[0], "left_joint_1");
  EXPECT_THROW(frank.arm("middle"), ConfigError);
}

TEST(ConfigLoader, ScalarsBroadcastAndDiagonalsExpand) {
  const ControllerSetup setup = loadControllerSetupFromString(kValid, configDir(), "test.yaml");
  const ArmSetup& arm = setup.arm("arm");
  EXPECT_EQ(arm.options.rotor_inertia.size(), 7);
  EXPECT_DOUBLE_EQ(arm.profile("soft").task_damping(4, 4), 2.0);
  EXPECT_DOUBLE_EQ(arm.profile("soft").task_damping(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(arm.profile("soft").observer_gain[6], 75.0);
  EXPECT_THROW(arm.profile("hard"), ConfigError);
}

TEST(ConfigLoader, ErrorsNameTheKeyAndTheLine) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {replaced(kValid, "[1, 2, 3, 4, 5, 6, 7]", "[1, 2, 3]"),
       "test.yaml:10: profiles.soft.joint_stiffness: expected 7 values, got 3"},
      {replaced(kValid, "rotor_inertia: 0.3", "rotor_inertia: -1"), "options.rotor_inertia"},
      {replaced(kValid, "rotor_inertia: 0.3", "rotor_inertia: fast"), "expected a number, got 'fast'"},
      {replaced(kValid, "torque_sensor_sign: -1", "torque_sensor_sign: 0.5"), "options.torque_sensor_sign"},
      {replaced(kValid, "torque_sensor_sign: -1", "torque_sensign: -1"), "options.torque_sensign: unknown option"},
      {replaced(kValid, "Li: 0", "Li: 250"), "observer_gains.Li[0]: must be below Lp²/2"},
      {replaced(kValid, "initial_profile: soft", "initial_profile: hard"), "no profile named 'hard'"},
      {replaced(kValid, "tip_link: tool_frame", "tip_link: hand"), "no link 'hand'"},
      {replaced(kValid, "../models/gen3_2f85.urdf", "../models/missing.urdf"), "cannot open"},
      {replaced(kValid, "task_damping: 2", "task_damping: [1, 2]"), "expected 6 values (the diagonal) or 36"},
      {replaced(kValid, "    joint_damping: 1\n", ""), "profiles.soft.joint_damping: required key is missing"},
      {"urdf: [unclosed", "malformed YAML"},
      {"- just\n- a list\n", "expected a mapping at the top level"},
  };
  for (const Case& c : cases) {
    const std::string error = errorOf(c.yaml);
    EXPECT_NE(error.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in '" << error << "'";
  }
}

// A profile goes through the gain rules every door applies (checkGains): the table's ranges refuse a negative
// value while reading, the rules what no single entry shows (an indefinite matrix, an unstable observer).
TEST(ConfigLoader, ProfilesObeyTheGainRules) {
  struct Case {
    std::string yaml, expected;
  };
  const std::string full =
      "[1, 3, 0, 0, 0, 0,  3, 1, 0, 0, 0, 0,  0, 0, 1, 0, 0, 0,  0, 0, 0, 1, 0, 0, "
      " 0, 0, 0, 0, 1, 0,  0, 0, 0, 0, 0, 1]";  // eigenvalues 4, -2, 1, ...
  const std::vector<Case> cases = {
      {replaced(kValid, "joint_damping: 1", "joint_damping: [1, 1, -1, 1, 1, 1, 1]"), "profiles.soft.joint_damping"},
      {replaced(kValid, "joint_stiffness: [1, 2, 3", "joint_stiffness: [1, -2, 3"), "profiles.soft.joint_stiffness"},
      {replaced(kValid, "task_stiffness: [100, 100, 100, 10, 10, 10]", "task_stiffness: " + full),
       "test.yaml:12: profiles.soft.task_stiffness: not positive semi-definite (eigenvalue -2)"},
      {replaced(kValid, "    task_damping: 2\n", "    task_damping: 2\n    gravity_scale: 2\n"),
       "profiles.soft.gravity_scale"},
      {replaced(kValid, "    task_damping: 2\n", "    task_damping: 2\n    L: 2\n    Li: 60\n"),
       "profiles.soft.Li[0]: must be below L·Lp = 40"},
  };
  for (const Case& c : cases) {
    const std::string error = errorOf(c.yaml);
    EXPECT_NE(error.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in '" << error << "'";
  }
}

TEST(ConfigLoader, CollisionBlock) {
  const std::string with = replaced(kValid, "  torque_sensor_sign: -1\n", R"(  torque_sensor_sign: -1
  collision:
    enabled: true
    observer_gain: 40
    reaction: float
    stop_stiffness: 80
    thresholds:
      rest: {joint: [2, 2, 2, 2, 1, 1, 1], force: 5}
      moving: {torque: .inf}
      moving_hold: 0.3
)");
  const ControllerSetup setup = loadControllerSetupFromString(with, configDir(), "test.yaml");
  const CollisionOptions& c = setup.arm("arm").options.collision;
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.reaction, CollisionReaction::kFloat);
  EXPECT_DOUBLE_EQ(c.observer_gain[6], 40.0);
  EXPECT_DOUBLE_EQ(c.stop_stiffness[0], 80.0);
  EXPECT_DOUBLE_EQ(c.thresholds.rest.joint[4], 1.0);
  EXPECT_DOUBLE_EQ(c.thresholds.rest.force, 5.0);
  EXPECT_DOUBLE_EQ(c.thresholds.rest.torque, gen3CollisionDefaults().rest.torque);  // unset keys keep the default
  EXPECT_TRUE(std::isinf(c.thresholds.moving.torque));
  EXPECT_DOUBLE_EQ(c.thresholds.moving_hold, 0.3);
  const ArmSetup& arm = setup.arm("arm");
  CompliantController controller(arm.model, arm.options, arm.profile("soft"));
  ASSERT_NE(controller.collisionMonitor(), nullptr);
  EXPECT_DOUBLE_EQ(controller.options().collision.stop_damping[0], 0.5 * 39.0);  // default from the torque limit
  EXPECT_FALSE(loadControllerSetupFromString(kValid, configDir(), "test.yaml").arm("arm").options.collision.enabled);
  // Only `enabled`: every threshold keeps the Gen3 default.
  const std::string minimal = replaced(kValid, "  torque_sensor_sign: -1\n",
                                       "  torque_sensor_sign: -1\n  collision: {enabled: true, reaction: retract}\n");
  const ControllerSetup minimal_setup = loadControllerSetupFromString(minimal, configDir(), "test.yaml");
  const CollisionOptions& m = minimal_setup.arm("arm").options.collision;
  EXPECT_TRUE(m.enabled);
  EXPECT_EQ(m.reaction, CollisionReaction::kRetract);
  EXPECT_DOUBLE_EQ(m.thresholds.rest.force, gen3CollisionDefaults().rest.force);

  const std::string block = "  torque_sensor_sign: -1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  collision: {enabled: yes, reaction: back_off}\n",
       "options.collision.reaction: expected one of float, ignore, retract, stop, got 'back_off'"},
      {"  collision: {retract_distance: 1}\n", "options.collision.retract_distance"},
      {"  limits: {task_force_limit: 0}\n", "options.limits.task_force_limit"},
      {"  limits: {speed: 1}\n", "options.limits.speed: unknown key"},
      {"  damping_design: {task_ratio: [1, 1]}\n", "options.damping_design.task_ratio: expected 6 values, got 2"},
      {"  collision: {enable: true}\n", "options.collision.enable: unknown key"},
      {"  collision: {observer_gain: [1, 2]}\n", "options.collision.observer_gain: expected 7 values, got 2"},
      {"  collision: {thresholds: {rest: {joint: 0}}}\n", "options.collision.thresholds.rest.joint"},
      {"  collision: {thresholds: {still: {}}}\n", "options.collision.thresholds.still: unknown key"},
      {"  collision: {thresholds: {moving: {force: -1}}}\n", "options.collision.thresholds.moving.force"},
      {"  collision: true\n", "options.collision: expected a map"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string error = errorOf(replaced(kValid, block, block + yaml));
    EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in '" << error << "'";
    EXPECT_EQ(error.rfind("test.yaml:", 0), 0u) << error;
  }
}

TEST(ConfigLoader, LimitsAndDampingDesignBlocks) {
  const std::string with = replaced(kValid, "  torque_sensor_sign: -1\n", R"(  torque_sensor_sign: -1
  limits: {task_force_limit: 40, task_torque_limit: 4, tool_speed_limit: 0.25, energy_tank_capacity: 2}
  damping_design: {enabled: true, task_ratio: [1, 1, 1, 0.7, 0.7, 0.7], update_period: 0.005}
)");
  const ControllerSetup setup = loadControllerSetupFromString(with, configDir(), "test.yaml");
  const ArmSetup& arm = setup.arm("arm");
  EXPECT_DOUBLE_EQ(arm.options.limits.task_force_limit, 40.0);
  EXPECT_DOUBLE_EQ(arm.options.limits.task_torque_limit, 4.0);
  EXPECT_DOUBLE_EQ(arm.options.limits.tool_speed_limit, 0.25);
  EXPECT_DOUBLE_EQ(arm.options.limits.energy_tank_capacity, 2.0);
  EXPECT_TRUE(arm.options.damping_design.enabled);
  EXPECT_DOUBLE_EQ(arm.options.damping_design.task_ratio[3], 0.7);
  EXPECT_DOUBLE_EQ(arm.options.damping_design.update_period, 0.005);
}

// yaml-cpp stops a deeply nested document with DeepRecursion, whose text is only "bad file".
TEST(ConfigLoader, DeepNestingIsReportedAsSuch) {
  for (const std::string& deep : {std::string(100000, '['), "urdf: x\narms:\n  " + std::string(100000, '{')}) {
    const std::string error = errorOf(deep);
    EXPECT_NE(error.find("test.yaml:"), std::string::npos) << error;
    EXPECT_NE(error.find("nesting too deep"), std::string::npos) << error;
    EXPECT_EQ(error.find("bad file"), std::string::npos) << error;
  }
  std::string nested;  // 100 000 levels of "- ": same
  for (int i = 0; i < 100000; ++i) nested += "- ";
  const std::string error = errorOf(nested + "1\n");
  EXPECT_NE(error.find("test.yaml:1: malformed YAML: nesting too deep"), std::string::npos) << error;
  // A reader raising its own error type (the scenario loader's ScenarioError) gets the same text.
  struct Raised : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  const YamlReader reader("deep.yaml", [](const std::string& m) { throw Raised(m); });
  try {
    reader.parse(std::string(100000, '['));
    ADD_FAILURE() << "a 100000-deep document parsed";
  } catch (const Raised& e) {
    EXPECT_NE(std::string(e.what()).find("deep.yaml:1: malformed YAML: nesting too deep"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace compliant

namespace compliant {
namespace {

// A loader error carries its parts as fields, and what() is still made of them.
TEST(ConfigLoader, ErrorCarriesSourceLineKeyAndMessage) {
  try {
    loadControllerSetupFromString(replaced(kValid, "[1, 2, 3, 4, 5, 6, 7]", "[1, 2, 3]"), configDir(), "test.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), "test.yaml");
    EXPECT_EQ(e.line(), 10);
    EXPECT_EQ(e.key(), "profiles.soft.joint_stiffness");
    EXPECT_EQ(e.message(), "expected 7 values, got 3");
    EXPECT_STREQ(e.what(), "test.yaml:10: profiles.soft.joint_stiffness: expected 7 values, got 3");
  }
}

// Every row reaches a field of its kind, and every top-level row is a key the loader accepts: a file giving the
// struct's own default for each scalar row loads (so no reader lacks a row, nor has one the table lacks).
TEST(OptionTables, EveryRowIsAcceptedByTheLoader) {
  const ControllerOptions defaults;
  std::string extra;
  for (const OptionField<ControllerOptions>& f : controllerOptionTable()) {
    EXPECT_TRUE(f.kind == OptionKind::kSection || f.real || f.integer || f.flag || f.vector || f.vector6 || f.get_enum)
        << f.name;
    if (f.kind == OptionKind::kDouble && std::string(f.key).find('.') == std::string::npos &&
        std::isfinite(f.getNumber(defaults)) && f.name != std::string("rotor_inertia") &&
        f.name != std::string("torque_sensor_sign"))
      extra += "  " + std::string(f.key) + ": " + formatOptionNumber(f.getNumber(defaults)) + "\n";
  }
  const std::string yaml = replaced(kValid, "  torque_sensor_sign: -1\n", "  torque_sensor_sign: -1\n" + extra);
  EXPECT_EQ(errorOf(yaml), "") << yaml;
  for (const char* table_key : {"observer.window", "collision", "limits", "damping_design", "cycle_order"})
    EXPECT_NE(findOption(controllerOptionTable(), table_key), nullptr) << table_key;
  EXPECT_EQ(findOption(gainTable(), "L")->vector, &GainSet::observer_gain);
}

}  // namespace
}  // namespace compliant
