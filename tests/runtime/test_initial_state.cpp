// The initial desired state: ArmRuntime refuses a non-finite or out-of-limit start position, at set-up
// (checkInitialPosition throws) and in the loop's first cycle (begin() refuses, the run ends without a
// command, and a later run starts once the position is fine).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/frank_rig.hpp"

namespace compliant {
namespace {

using test::frankPosture;
using test::FrankRig;

std::string messageOf(const ArmRuntime& arm, const Eigen::VectorXd& q) {
  try {
    arm.checkInitialPosition(q);
  } catch (const RuntimeError& e) {
    return e.what();
  }
  return "";
}

TEST(InitialState, SetUpCheckNamesTheArmJointAndLimits) {
  FrankRig rig;
  const ArmRuntime& arm = *rig.arms[1];
  const FollowerConfig& c = arm.follower().config();
  EXPECT_EQ(messageOf(arm, frankPosture()), "");

  Eigen::VectorXd q = frankPosture();
  q[2] = std::numeric_limits<double>::quiet_NaN();
  std::string m = messageOf(arm, q);
  EXPECT_NE(m.find("arm 'right'"), std::string::npos) << m;
  EXPECT_NE(m.find("'" + c.joint_names[2] + "'"), std::string::npos) << m;
  EXPECT_NE(m.find("not finite"), std::string::npos) << m;

  q = frankPosture();
  q[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(messageOf(arm, q).find("not finite"), std::string::npos);

  q = frankPosture();
  ASSERT_TRUE(std::isfinite(c.upper_limits[1]));
  q[1] = c.upper_limits[1] + 0.05;
  m = messageOf(arm, q);
  EXPECT_NE(m.find("'" + c.joint_names[1] + "'"), std::string::npos) << m;
  EXPECT_NE(m.find("outside its position limits"), std::string::npos) << m;
  q[1] = c.lower_limits[1] - 1e-9;
  EXPECT_NE(messageOf(arm, q).find("outside its position limits"), std::string::npos);
  q[1] = c.lower_limits[1];  // the limits themselves are allowed
  EXPECT_EQ(messageOf(arm, q), "");

  EXPECT_NE(messageOf(arm, Eigen::VectorXd::Zero(6)).find("expected 7 values, got 6"), std::string::npos);
}

TEST(InitialState, ToleranceWidensTheLimitsAndMustBeValid) {
  ArmRuntimeOptions o;
  o.initial_position_tolerance = 0.1;
  FrankRig rig(ClockKind::kSimulated, {}, 16, o);
  const ArmRuntime& arm = *rig.arms[0];
  Eigen::VectorXd q = frankPosture();
  q[1] = arm.follower().config().upper_limits[1] + 0.05;
  EXPECT_EQ(messageOf(arm, q), "");
  q[1] += 0.1;
  EXPECT_NE(messageOf(arm, q), "");

  for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN()}) {
    ArmRuntimeOptions b;
    b.initial_position_tolerance = bad;
    EXPECT_THROW(FrankRig(ClockKind::kSimulated, {}, 16, b), RuntimeError) << bad;
  }
}

TEST(InitialState, FirstCycleRefusesANonFiniteMeasuredPosition) {
  FrankRig rig;
  Eigen::VectorXd q = frankPosture();
  q[4] = std::numeric_limits<double>::quiet_NaN();
  rig.hw->setPosition(1, q);
  EXPECT_FALSE(rig.loop->cycle());
  EXPECT_EQ(rig.loop->run(100), StopReason::kInitialStateRefused);
  EXPECT_EQ(rig.hw->writes(), 0u) << "a command was sent from a refused start";
  EXPECT_EQ(rig.loop->cycles(), 0u);
  const LoopStats st = rig.loop->stats();
  EXPECT_EQ(st.stop_reason, StopReason::kInitialStateRefused);
  EXPECT_STREQ(toString(st.stop_reason), "initial_state_refused");
  EXPECT_NE(st.refusal.find("arm 'right'"), std::string::npos) << st.refusal;
  EXPECT_NE(st.refusal.find(rig.arms[1]->jointNames()[4]), std::string::npos) << st.refusal;
  EXPECT_EQ(st.refusal.find("arm 'left'"), std::string::npos) << st.refusal;
  EXPECT_STREQ(rig.arms[0]->refusal(), "");
  EXPECT_FALSE(rig.arms[1]->controller().started());
  EXPECT_FALSE(rig.arms[1]->desired().q.hasNaN());

  // Fixed: the next run starts from the measured position and holds it.
  rig.hw->setPosition(1, frankPosture());
  EXPECT_EQ(rig.loop->run(200), StopReason::kCycleLimit);
  EXPECT_STREQ(rig.arms[1]->refusal(), "");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(rig.arms[i]->desired().q.allFinite());
    EXPECT_TRUE(rig.arms[i]->desired().q.isApprox(frankPosture()));
    EXPECT_EQ(rig.arms[i]->controller().faultCount(), 0u);
  }
}

TEST(InitialState, FirstCycleRefusesAPositionBeyondTheLimits) {
  FrankRig rig;
  Eigen::VectorXd q = frankPosture();
  ASSERT_TRUE(std::isfinite(rig.arms[0]->follower().config().lower_limits[3]));
  q[3] = rig.arms[0]->follower().config().lower_limits[3] - 0.5;
  rig.hw->setPosition(0, q);
  EXPECT_EQ(rig.loop->run(100), StopReason::kInitialStateRefused);
  EXPECT_EQ(rig.hw->writes(), 0u);
  const std::string refusal = rig.loop->stats().refusal;
  EXPECT_NE(refusal.find("arm 'left'"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("outside its position limits"), std::string::npos) << refusal;
  EXPECT_FALSE(rig.arms[0]->controller().started());
}

}  // namespace
}  // namespace compliant
