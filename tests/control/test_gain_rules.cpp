// The gain rules (gains.hpp): each rule refuses with a reason naming the field, the joint or element and the
// value; the controller's doors (constructor, setGains, setBlendProfiles) apply them and a refused set leaves
// the gains in force; the check itself allocates nothing, so the loop may run it.
#include <gtest/gtest.h>

#include <string>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/allocation_counter.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

// A set that passes every rule (the shipped observer gains, a combined-like profile).
GainSet valid(Eigen::Index n = 7) {
  GainSet g(n);
  g.joint_stiffness.setConstant(5.0);
  g.joint_damping.setConstant(1.8);
  g.task_stiffness.diagonal() << 1000, 1000, 650, 22.5, 12.5, 12.5;
  g.task_damping.diagonal() << 4.6, 4.6, 4.6, 2.0, 2.0, 2.0;
  g.observer_gain.setConstant(75.0);
  g.observer_proportional.setConstant(20.0);
  g.observer_integral.setConstant(60.0);
  return g;
}

bool mentions(const GainCheck& c, const std::string& text) {
  return std::string(c.reason).find(text) != std::string::npos;
}

TEST(GainRules, AValidSetPasses) {
  const GainCheck c = checkGains(valid(), 7);
  EXPECT_TRUE(c) << c.reason;
  EXPECT_STREQ(c.reason, "");
  GainSet zero(7);  // every gain 0: the law adds g only (PD observer off)
  EXPECT_TRUE(checkGains(zero, 7)) << checkGains(zero, 7).reason;
  // A full symmetric PSD matrix with negative off-diagonal entries is a spring too.
  GainSet coupled = valid();
  coupled.task_stiffness.topLeftCorner<2, 2>() << 1000, -400, -400, 1000;
  EXPECT_TRUE(checkGains(coupled, 7)) << checkGains(coupled, 7).reason;
}

TEST(GainRules, EachRuleNamesTheFieldTheElementAndTheValue) {
  struct Case {
    const char* what;
    void (*spoil)(GainSet&);
    const char* field;
    int index;
    const char* reason;  // a part of the reason
  };
  const Case cases[] = {
      {"negative joint stiffness", [](GainSet& g) { g.joint_stiffness[3] = -20; }, "joint_stiffness", 3,
       "joint_stiffness[3]: -20 is outside [0, 100000]"},
      {"negative joint damping", [](GainSet& g) { g.joint_damping[1] = -1; }, "joint_damping", 1,
       "joint_damping[1]: -1 is outside [0, 10000]"},
      {"NaN joint damping", [](GainSet& g) { g.joint_damping[0] = std::nan(""); }, "joint_damping", 0,
       "joint_damping[0]: nan is not finite"},
      {"task stiffness -1000·I", [](GainSet& g) { g.task_stiffness = -1000 * Matrix6d::Identity(); }, "task_stiffness",
       -1, "task_stiffness: not positive semi-definite (eigenvalue -1000)"},
      {"indefinite task damping",
       [](GainSet& g) { g.task_damping.topLeftCorner<2, 2>() << 1, 3, 3, 1; },  // eigenvalues 4 and -2
       "task_damping", -1, "task_damping: not positive semi-definite (eigenvalue -2)"},
      {"asymmetric task stiffness", [](GainSet& g) { g.task_stiffness(0, 1) = 5; }, "task_stiffness", -1,
       "task_stiffness: not symmetric: (0, 1) = 5 but (1, 0) = 0"},
      {"negative observer gain", [](GainSet& g) { g.observer_gain[6] = -75; }, "observer_gain", 6,
       "observer_gain[6]: -75 is outside"},
      {"Li above Lp²/2", [](GainSet& g) { g.observer_integral[2] = 250; }, "observer_integral", 2,
       "observer_integral[2]: must be below Lp²/2 = 200"},
      {"Li above L·Lp (Routh)",
       [](GainSet& g) {
         g.observer_gain[4] = 2;  // L·Lp = 40 < Li = 60 < Lp²/2 = 200
       },
       "observer_integral", 4, "observer_integral[4]: must be below L·Lp = 40"},
      {"gravity_scale 2", [](GainSet& g) { g.gravity_scale = 2; }, "gravity_scale", -1,
       "gravity_scale: 2 is outside [0, 1]"},
      {"feedforward_scale -1", [](GainSet& g) { g.feedforward_scale = -1; }, "feedforward_scale", -1,
       "feedforward_scale: -1 is outside [0, 1]"},
      {"a short vector", [](GainSet& g) { g.observer_proportional.resize(3); }, "observer_proportional", -1,
       "observer_proportional: expected 7 entries (one per joint), got 3"},
  };
  for (const Case& k : cases) {
    GainSet g = valid();
    k.spoil(g);
    const GainCheck c = checkGains(g, 7);
    EXPECT_FALSE(c) << k.what;
    EXPECT_STREQ(c.field, k.field) << k.what;
    EXPECT_EQ(c.index, k.index) << k.what;
    EXPECT_TRUE(mentions(c, k.reason)) << k.what << ": '" << c.reason << "' lacks '" << k.reason << "'";
  }
}

TEST(GainRules, TheCheckAllocatesNothing) {
  GainSet bad = valid();
  bad.task_stiffness = -1000 * Matrix6d::Identity();
  const GainSet good = valid();
  std::size_t allocations = 0;
  bool results[2] = {true, false};
  // The gain table is built on its first use, which is set-up (the controller's constructor checks its gains):
  // the cycle's calls come after it.
  (void)checkGains(good, 7);
  {
    test::ScopedAllocationCount count;
    results[0] = checkGains(bad, 7).ok;
    results[1] = checkGains(good, 7).ok;
    allocations = count.count();
  }
  EXPECT_FALSE(results[0]);
  EXPECT_TRUE(results[1]);
  EXPECT_EQ(allocations, 0u);
}

class ControllerGainDoors : public ::testing::Test {
 public:
  ControllerGainDoors() : setup(loadControllerSetup(test::repoPath("config/gen3.yaml"))), arm(setup.arm("arm")) {}
  ControllerSetup setup;
  const ArmSetup& arm;
};

TEST_F(ControllerGainDoors, TheConstructorRefusesWithTheReason) {
  GainSet g = arm.profile("combined");
  g.joint_damping[2] = -3;
  try {
    CompliantController c(arm.model, arm.options, g);
    FAIL() << "a negative joint damping was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("joint_damping[2]: -3 is outside"), std::string::npos) << e.what();
  }
  g = arm.profile("combined");
  g.task_stiffness = -1000 * Matrix6d::Identity();
  EXPECT_THROW(CompliantController(arm.model, arm.options, g), InvalidArgument);
}

TEST_F(ControllerGainDoors, ARefusedSetGainsKeepsTheGainsInForceAndSaysWhy) {
  CompliantController c(arm.model, arm.options, arm.profile("combined"));
  const GainSet before = c.activeGains();
  GainSet bad = before;
  bad.task_stiffness = -1000 * Matrix6d::Identity();
  bool accepted = true;
  std::size_t allocations = 0;
  {
    test::ScopedAllocationCount count;  // setGains is the loop's door
    accepted = c.setGains(bad, 0.0);
    allocations = count.count();
  }
  EXPECT_FALSE(accepted);
  EXPECT_EQ(allocations, 0u);
  EXPECT_STREQ(c.lastGainRefusal().reason, "task_stiffness: not positive semi-definite (eigenvalue -1000)");
  EXPECT_FALSE(c.gainSchedule().ramping());
  EXPECT_TRUE(c.gainSchedule().target().task_stiffness.isApprox(before.task_stiffness));
  EXPECT_TRUE(c.activeGains().task_stiffness.isApprox(before.task_stiffness));

  GainSet scale = before;
  scale.gravity_scale = 2;
  EXPECT_FALSE(c.setGains(scale));
  EXPECT_STREQ(c.lastGainRefusal().reason, "gravity_scale: 2 is outside [0, 1]");
  scale.gravity_scale = 1;
  scale.feedforward_scale = -1;
  EXPECT_FALSE(c.setGains(scale));
  EXPECT_STREQ(c.lastGainRefusal().reason, "feedforward_scale: -1 is outside [0, 1]");
  EXPECT_DOUBLE_EQ(c.activeGains().feedforward_scale, before.feedforward_scale);

  EXPECT_FALSE(c.setGains(before, std::nan("")));
  EXPECT_NE(std::string(c.lastGainRefusal().reason).find("ramp_time"), std::string::npos);
  EXPECT_TRUE(c.setGains(before, 0.1)) << c.lastGainRefusal().reason;
  EXPECT_TRUE(c.lastGainRefusal());
}

TEST_F(ControllerGainDoors, ARefusedBlendPairChangesNeitherEnd) {
  CompliantController c(arm.model, arm.options, arm.profile("combined"));
  c.setBlendProfiles(arm.profile("joint"), arm.profile("task"));
  GainSet bad_task = arm.profile("task");
  bad_task.task_damping(0, 0) = -8;
  EXPECT_THROW(c.setBlendProfiles(arm.profile("combined"), bad_task), InvalidArgument);
  // The blend's ends are still joint and task: blend 0 asks for the joint profile, not combined.
  ASSERT_TRUE(c.setBlend(0.0, 0.0));
  EXPECT_TRUE(c.gainSchedule().target().joint_stiffness.isApprox(arm.profile("joint").joint_stiffness));
}

}  // namespace
}  // namespace compliant
