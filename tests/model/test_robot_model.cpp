#include <gtest/gtest.h>

#include "compliant/model/robot_model.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

TEST(RobotModel, ReadsJointsLimitsAndKinds) {
  const RobotModel m = RobotModel::fromUrdfString(test::continuousAndPrismaticUrdf(), "base", "slider");
  ASSERT_EQ(m.dof(), 2u);
  EXPECT_EQ(m.jointNames()[0], "spin");
  EXPECT_EQ(m.jointNames()[1], "lift");
  EXPECT_TRUE(m.isContinuous(0));
  EXPECT_EQ(m.jointKinds()[1], JointKind::kPrismatic);
  EXPECT_TRUE(std::isinf(m.lowerLimits()[0]) && m.lowerLimits()[0] < 0);
  EXPECT_DOUBLE_EQ(m.upperLimits()[1], 0.5);
  EXPECT_DOUBLE_EQ(m.effortLimits()[0], 10.0);
  EXPECT_DOUBLE_EQ(m.velocityLimits()[1], 1.0);
  EXPECT_NEAR(m.movingMass(), 3.0, 1e-12);
}

TEST(RobotModel, MissingLinkNamesTheLinkAndTheKnownOnes) {
  try {
    RobotModel::fromUrdfString(test::planarTwoLinkUrdf(1, 1, 1, 1), "base", "hand");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no link 'hand'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link2"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, MalformedUrdfIsAClearError) {
  EXPECT_THROW(RobotModel::fromUrdfString("<robot name='x'><link name='a'>", "a", "a"), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfString("not xml at all", "a", "b"), ModelError);
  EXPECT_THROW(RobotModel::fromUrdfFile("/nonexistent/robot.urdf", "a", "b"), ModelError);
}

TEST(RobotModel, ChainWithoutMovableJointIsRejected) {
  try {
    RobotModel::fromUrdfString(test::planarTwoLinkUrdf(1, 1, 1, 1), "link2", "tip");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no movable joint"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, GravityFollowsTheBaseOrientationInTheTree) {
  // A base link rolled by +90° about x: world −z is base −y... (R_x(90°)ᵀ·(0,0,−g) = (0, −g, 0)).
  const std::string urdf =
      "<robot name='r'><link name='world'/><link name='base'/>"
      "<link name='l'><inertial><mass value='1'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' "
      "iyz='0'/></inertial></link>"
      "<joint name='mount' type='fixed'><parent link='world'/><child link='base'/><origin rpy='1.5707963267948966 0 "
      "0'/></joint>"
      "<joint name='j' type='revolute'><parent link='base'/><child link='l'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  const RobotModel m = RobotModel::fromUrdfString(urdf, "base", "l");
  EXPECT_NEAR(m.gravity().x(), 0.0, 1e-12);
  EXPECT_NEAR(m.gravity().y(), -9.81, 1e-9);
  EXPECT_NEAR(m.gravity().z(), 0.0, 1e-9);
}

}  // namespace
}  // namespace compliant
