// ArmRuntime::sendGains applies the controller's gain rules when it is sent: a refused set comes back with the
// reason (field, element, value), nothing reaches the loop and the arm keeps its gains; a valid one is sent and
// applied, and neither the check nor the cycles that follow allocate.
#include <gtest/gtest.h>

#include <string>

#include "support/allocation_counter.hpp"
#include "support/frank_rig.hpp"

namespace compliant {
namespace {

using test::FrankRig;

TEST(GainCommands, ARefusedSetIsRefusedWhenSentWithTheReason) {
  FrankRig rig;
  ArmRuntime& arm = *rig.arms[0];
  ASSERT_TRUE(rig.loop->cycle());
  const GainSet before = arm.controller().activeGains();
  struct Case {
    void (*spoil)(GainSet&);
    const char* reason;
  };
  const Case cases[] = {
      {[](GainSet& g) { g.task_stiffness = -1000 * Matrix6d::Identity(); },
       "arm 'left': gains refused: task_stiffness: not positive semi-definite (eigenvalue -1000)"},
      {[](GainSet& g) { g.gravity_scale = 2; }, "arm 'left': gains refused: gravity_scale: 2 is outside [0, 1]"},
      {[](GainSet& g) { g.feedforward_scale = -1; },
       "arm 'left': gains refused: feedforward_scale: -1 is outside [0, 1]"},
      {[](GainSet& g) { g.joint_damping[5] = -2; }, "arm 'left': gains refused: joint_damping[5]: -2 is outside"},
  };
  for (const Case& c : cases) {
    GainSet g = before;
    c.spoil(g);
    std::uint64_t seq = 99;
    const Validation v = arm.sendGains(g, 0.0, &seq);
    EXPECT_FALSE(v) << c.reason;
    EXPECT_EQ(v.reason.rfind(c.reason, 0), 0u) << "'" << v.reason << "' does not start with '" << c.reason << "'";
    EXPECT_EQ(seq, 99u) << "a refused command has no sequence number";
    try {
      arm.sendGains(g, 0.0);
      ADD_FAILURE() << "the throwing sender accepted: " << c.reason;
    } catch (const RuntimeError& e) {
      EXPECT_EQ(std::string(e.what()), v.reason);
    }
  }
  EXPECT_FALSE(arm.sendGains(before, std::nan(""), nullptr));
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(rig.loop->cycle());
  EXPECT_EQ(arm.status().gains_seq, 0u) << "nothing reached the loop";
  EXPECT_EQ(arm.status().commands_rejected, 0u);
  EXPECT_TRUE(arm.controller().activeGains().task_stiffness.isApprox(before.task_stiffness));
  EXPECT_DOUBLE_EQ(arm.controller().activeGains().gravity_scale, before.gravity_scale);
}

TEST(GainCommands, SendingAndApplyingGainsAllocatesNothing) {
  FrankRig rig;
  ArmRuntime& arm = *rig.arms[1];
  ASSERT_TRUE(rig.loop->cycle());
  GainSet stiffer = arm.controller().activeGains();
  stiffer.joint_stiffness *= 2.0;
  GainSet bad = stiffer;
  bad.task_stiffness(2, 2) = -5.0;
  std::uint64_t seq = 0;
  bool sent = false, refused = true, cycled = true;
  std::size_t allocations = 0;
  {
    test::ScopedAllocationCount count;  // a cycle hook may send: the check and the copy must not allocate
    sent = arm.sendGains(stiffer, 0.0, &seq).ok;
    for (int k = 0; k < 3; ++k) cycled = rig.loop->cycle() && cycled;
    allocations = count.count();
  }
  refused = !arm.sendGains(bad, 0.0, nullptr).ok;  // the refusal's text allocates: outside the count
  ASSERT_TRUE(sent);
  EXPECT_TRUE(refused);
  EXPECT_TRUE(cycled);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(arm.status().gains_seq, seq);
  EXPECT_TRUE(arm.controller().activeGains().joint_stiffness.isApprox(stiffer.joint_stiffness));
  EXPECT_STREQ(arm.controller().lastGainRefusal().reason, "");
}

}  // namespace
}  // namespace compliant
