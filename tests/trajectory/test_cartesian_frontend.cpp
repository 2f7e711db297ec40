// The Cartesian front-end on the Gen3: convergence, behaviour at a singular configuration, limits,
// null-space posture, bad targets, no allocation.
#include <gtest/gtest.h>

#include "compliant/core/pose_error.hpp"
#include "compliant/trajectory/cartesian_frontend.hpp"
#include "support/allocation_counter.hpp"
#include "support/gen3.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

using test::kGen3Home;

class Gen3FrontEnd : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::fromUrdfFile(test::repoPath("models/gen3_2f85.urdf"), "base_link", "tool_frame");
  JointTarget out{7};
};

TEST_F(Gen3FrontEnd, ConvergesToAReachablePose) {
  CartesianFrontEnd ik(model, {});
  ik.reset(kGen3Home);
  Eigen::Isometry3d goal = ik.target();
  goal.translation() += Eigen::Vector3d(0.05, -0.08, 0.06);
  goal.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() * goal.linear();
  ASSERT_TRUE(ik.setTarget(goal));
  for (int k = 0; k < 3000; ++k) ik.step(0.001, out);
  KinematicsData kin(model);
  kin.compute(out.q);
  const Vector6d e = poseError(kin.tipPose(), goal, OrientationError::kRotationVector);
  EXPECT_LT(e.head<3>().norm(), 1e-4);
  EXPECT_LT(e.tail<3>().norm(), 1e-3);
  EXPECT_LT(out.dq.norm(), 1e-2);  // settled
}

TEST_F(Gen3FrontEnd, StaysBoundedAtASingularConfiguration) {
  // Fully stretched (q = 0, the "candlestick"), asked to go further up than the arm reaches.
  CartesianFrontEndOptions options;
  CartesianFrontEnd ik(model, options);
  ik.reset(Eigen::VectorXd::Zero(7));
  Eigen::Isometry3d goal = ik.target();
  goal.translation().z() += 0.2;
  ASSERT_TRUE(ik.setTarget(goal));
  double fastest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    ik.step(0.001, out);
    ASSERT_TRUE(out.q.allFinite() && out.dq.allFinite()) << k;
    fastest = std::max(fastest, (out.dq.cwiseAbs().array() / model.velocityLimits().array()).maxCoeff());
  }
  EXPECT_LE(fastest, 1.0 + 1e-12) << "joint velocities must stay within their limits";
  EXPECT_LT(ik.manipulability(), 0.05);
}

TEST_F(Gen3FrontEnd, RespectsJointLimits) {
  CartesianFrontEnd ik(model, {});
  ik.reset(kGen3Home);
  Eigen::Isometry3d goal = ik.target();
  goal.translation() = Eigen::Vector3d(0.05, 0.0, 0.15);  // close to the base: folds joint 4 towards its limit
  ik.setTarget(goal);
  for (int k = 0; k < 5000; ++k) {
    ik.step(0.001, out);
    for (Eigen::Index i : {1, 3, 5}) {
      ASSERT_LE(out.q[i], model.upperLimits()[i]);
      ASSERT_GE(out.q[i], model.lowerLimits()[i]);
    }
  }
}

TEST_F(Gen3FrontEnd, PostureMovesTheElbowWithoutMovingTheTip) {
  CartesianFrontEndOptions options;
  options.posture = kGen3Home;
  options.posture[2] += 0.4;  // a different elbow angle, reachable through self-motion
  options.posture_gain = 2.0;
  CartesianFrontEnd ik(model, options);
  ik.reset(kGen3Home);
  const Eigen::Isometry3d start = ik.target();
  for (int k = 0; k < 3000; ++k) ik.step(0.001, out);
  KinematicsData kin(model);
  kin.compute(out.q);
  EXPECT_LT((kin.tipPose().translation() - start.translation()).norm(), 1e-3);
  EXPECT_GT(std::abs(out.q[2] - kGen3Home[2]), 0.05) << "the null-space motion should move joint 3";
}

TEST_F(Gen3FrontEnd, RejectsBadTargetsAndKeepsTheOldOne) {
  CartesianFrontEnd ik(model, {});
  ik.reset(kGen3Home);
  const Eigen::Isometry3d before = ik.target();
  Eigen::Isometry3d nan_pose = before;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ik.setTarget(nan_pose));
  Eigen::Isometry3d skewed = before;
  skewed.linear()(0, 1) += 0.3;
  EXPECT_FALSE(ik.setTarget(skewed));
  EXPECT_TRUE(ik.target().isApprox(before));
  CartesianFrontEndOptions wrong;
  wrong.max_velocity = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(CartesianFrontEnd(model, wrong), compliant::InvalidArgument);
}

TEST_F(Gen3FrontEnd, StepsWithoutAllocating) {
  CartesianFrontEnd ik(model, {});
  ik.reset(kGen3Home);
  Eigen::Isometry3d goal = ik.target();
  std::size_t allocations = 0;
  for (int k = 0; k < 10000; ++k) {
    goal.translation().x() = ik.target().translation().x() + 1e-5;
    test::ScopedAllocationCount count;
    ik.setTarget(goal);
    ik.step(0.001, out);
    allocations += count.count();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace compliant
