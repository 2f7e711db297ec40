// The shipped robot descriptions against the numbers of the Gen3 fact sheet
// (../shared/reference/gen3_parameters.md §1.3, §2, §5, §8).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>

#include "compliant/model/kinematics.hpp"
#include "support/gen3.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

using test::kGen3Home;

TEST(Gen3Urdf, EndEffectorAtZeroAndHomeMatchesTheFactSheet) {
  const RobotModel m = RobotModel::fromUrdfFile(test::repoPath("models/gen3.urdf"), "base_link", "end_effector_link");
  ASSERT_EQ(m.dof(), 7u);
  KinematicsData data(m);
  data.compute(Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(data.tipPose().translation().x(), 0.0, 1e-5);
  EXPECT_NEAR(data.tipPose().translation().y(), -0.02486, 1e-5);
  EXPECT_NEAR(data.tipPose().translation().z(), 1.18738, 1e-5);
  data.compute(kGen3Home);
  EXPECT_NEAR(data.tipPose().translation().x(), 0.4567, 1e-4);
  EXPECT_NEAR(data.tipPose().translation().y(), 0.0014, 1e-4);
  EXPECT_NEAR(data.tipPose().translation().z(), 0.4337, 1e-4);
}

TEST(Gen3Urdf, LimitsAndMass) {
  const RobotModel m = RobotModel::fromUrdfFile(test::repoPath("models/gen3.urdf"), "base_link", "tool_frame");
  const std::vector<bool> continuous = {true, false, true, false, true, false, true};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(m.isContinuous(i), continuous[i]) << i;
  EXPECT_DOUBLE_EQ(m.upperLimits()[1], 2.24);
  EXPECT_DOUBLE_EQ(m.upperLimits()[3], 2.57);
  EXPECT_DOUBLE_EQ(m.upperLimits()[5], 2.09);
  EXPECT_DOUBLE_EQ(m.effortLimits()[0], 39.0);
  EXPECT_DOUBLE_EQ(m.effortLimits()[6], 9.0);
  const auto urdf = urdf::parseURDF(readFile(test::repoPath("models/gen3.urdf")));
  ASSERT_TRUE(urdf);
  double total = 0.0;
  for (const auto& [name, link] : urdf->links_) {
    if (link->inertial) total += link->inertial->mass;
  }
  EXPECT_NEAR(total, 8.19, 0.005);
  EXPECT_NEAR(m.movingMass(), 8.188 - 1.697, 2e-4);  // KDL carries no root-link inertia
}

TEST(Gen3Urdf, GripperVariantMovesTheToolAndCarriesTheGripperMass) {
  const RobotModel bare = RobotModel::fromUrdfFile(test::repoPath("models/gen3.urdf"), "base_link", "tool_frame");
  const RobotModel grip = RobotModel::fromUrdfFile(test::repoPath("models/gen3_2f85.urdf"), "base_link", "tool_frame");
  EXPECT_NEAR(grip.movingMass() - bare.movingMass(), 0.9, 1e-6);
  KinematicsData a(bare), b(grip);
  a.compute(kGen3Home);
  b.compute(kGen3Home);
  const Eigen::Vector3d offset =
      a.tipPose().linear().transpose() * (b.tipPose().translation() - a.tipPose().translation());
  EXPECT_NEAR(offset.z(), 0.120, 1e-9);
  EXPECT_NEAR(offset.head<2>().norm(), 0.0, 1e-9);
  // The gripper hangs off the chain as a side branch: it must load the wrist joints.
  b.compute(kGen3Home);
  a.compute(kGen3Home);
  EXPECT_GT((b.gravityTorque() - a.gravityTorque()).norm(), 0.5);
}

TEST(FrankUrdf, EachArmIsItsOwnSevenJointChainWithSidewaysGravity) {
  const std::string path = test::repoPath("models/frank.urdf");
  for (const std::string side : {"left", "right"}) {
    const RobotModel m = RobotModel::fromUrdfFile(path, side + "_base_link", side + "_tool_frame");
    ASSERT_EQ(m.dof(), 7u) << "only base → tip joints count, not the other arm's";
    EXPECT_EQ(m.jointNames().front(), side + "_joint_1");
    EXPECT_EQ(m.jointNames().back(), side + "_joint_7");
    // Joint 1 points sideways (fact sheet §5.1): gravity lies in the base x–y plane... along ±y.
    EXPECT_NEAR(m.gravity().norm(), 9.81, 1e-9);
    EXPECT_NEAR(std::abs(m.gravity().y()), 9.81, 1e-4) << m.gravity().transpose();
    EXPECT_NEAR(m.basePoseInRoot().translation().z(), 0.28 + 0.52 + 0.1914, 1e-6);
  }
}

}  // namespace
}  // namespace compliant
