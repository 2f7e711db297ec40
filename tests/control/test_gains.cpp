#include <gtest/gtest.h>

#include "compliant/control/gain_schedule.hpp"
#include "compliant/core/pose_error.hpp"

namespace compliant {
namespace {

GainSet uniform(double value) {
  GainSet g(3);
  g.joint_stiffness.setConstant(value);
  g.joint_damping.setConstant(value);
  g.task_stiffness = Matrix6d::Identity() * value;
  g.observer_gain.setConstant(value);
  return g;
}

TEST(GainSchedule, RampsSmoothlyAndArrivesOnTime) {
  GainSchedule schedule(uniform(0.0));
  ASSERT_TRUE(schedule.setTarget(uniform(100.0), 0.5));
  double previous = 0.0, largest_step = 0.0;
  for (int k = 1; k <= 500; ++k) {
    schedule.advance(0.001);
    const double now = schedule.active().joint_stiffness[0];
    largest_step = std::max(largest_step, now - previous);
    EXPECT_GE(now, previous);
    previous = now;
  }
  EXPECT_DOUBLE_EQ(schedule.active().joint_stiffness[0], 100.0);
  EXPECT_DOUBLE_EQ(schedule.active().task_stiffness(5, 5), 100.0);
  EXPECT_FALSE(schedule.ramping());
  EXPECT_NEAR(largest_step, 100.0 * 1.5 * 0.001 / 0.5, 1e-3);  // smoothstep's steepest slope is 1.5/T
}

TEST(GainSchedule, NewTargetMidRampContinuesFromTheGainsInForce) {
  GainSchedule schedule(uniform(0.0));
  schedule.setTarget(uniform(100.0), 1.0);
  for (int k = 0; k < 500; ++k) schedule.advance(0.001);
  const double mid = schedule.active().joint_stiffness[0];
  schedule.setTarget(uniform(10.0), 1.0);
  schedule.advance(0.001);
  EXPECT_NEAR(schedule.active().joint_stiffness[0], mid, 1e-3);
}

TEST(GainSchedule, RejectsWrongShapeAndBadRamp) {
  GainSchedule schedule(uniform(1.0));
  EXPECT_FALSE(schedule.setTarget(GainSet(4), 0.1));
  EXPECT_FALSE(schedule.setTarget(uniform(2.0), -1.0));
  EXPECT_FALSE(schedule.setTarget(uniform(2.0), std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(schedule.setTarget(uniform(2.0), 0.0));
  schedule.advance(0.001);  // a 0 s ramp: all of it at the next advance
  EXPECT_DOUBLE_EQ(schedule.active().joint_stiffness[0], 2.0);
}

TEST(GainSchedule, MaxStepSlowsARampEvenOfZeroSeconds) {
  GainSchedule schedule(uniform(0.0));
  ASSERT_TRUE(schedule.setTarget(uniform(100.0), 0.0));
  schedule.advance(0.001, 0.1);  // a tenth of the progress: smoothstep(0.1) = 0.028
  EXPECT_NEAR(schedule.active().joint_stiffness[0], 100.0 * 0.028, 1e-9);
  EXPECT_TRUE(schedule.ramping());
  for (int k = 0; k < 9; ++k) schedule.advance(0.001, 0.1);
  EXPECT_DOUBLE_EQ(schedule.active().joint_stiffness[0], 100.0);
  EXPECT_FALSE(schedule.ramping());
}

TEST(GainSchedule, StiffeningEnergyCountsOnlyIncreasesAtTheGivenErrors) {
  GainSchedule schedule(uniform(10.0));
  GainSet target = uniform(10.0);
  target.joint_stiffness << 110.0, 0.0, 10.0;  // +100, −10, unchanged
  target.task_stiffness(0, 0) = 1010.0;        // +1000 along x
  ASSERT_TRUE(schedule.setTarget(target, 1.0));
  const Eigen::Vector3d e_q(0.1, 0.5, 0.5);
  Vector6d e_x = Vector6d::Zero();
  e_x[0] = 0.01;
  // ½·100·0.1² + ½·1000·0.01² (the decrease on joint 1 adds nothing)
  EXPECT_NEAR(schedule.stiffeningEnergy(e_q, e_x), 0.5 + 0.05, 1e-12);
}

TEST(PoseError, ConventionsAgreeForSmallAnglesAndDifferAsDocumented) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  Eigen::Isometry3d desired = Eigen::Isometry3d::Identity();
  desired.translation() << 0.1, 0.2, 0.3;
  desired.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const double angle : {1e-9, 1e-3, 0.5, 2.0, 3.1}) {
    Eigen::Isometry3d actual = desired;
    actual.translation() += Eigen::Vector3d(0.01, -0.02, 0.005);
    actual.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * desired.linear();
    const Vector6d rv = poseError(actual, desired, OrientationError::kRotationVector);
    const Vector6d qv = poseError(actual, desired, OrientationError::kQuaternion);
    EXPECT_NEAR((rv.head<3>() - Eigen::Vector3d(0.01, -0.02, 0.005)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((rv.tail<3>() - angle * axis).norm(), 0.0, 1e-9) << angle;
    EXPECT_NEAR((qv.tail<3>() - 2.0 * std::sin(angle / 2) * axis).norm(), 0.0, 1e-9) << angle;
  }
  // Past π the short way is the other way round.
  Eigen::Isometry3d actual = desired;
  actual.linear() = Eigen::AngleAxisd(M_PI + 0.2, axis).toRotationMatrix() * desired.linear();
  EXPECT_NEAR((poseError(actual, desired, OrientationError::kRotationVector).tail<3>() + (M_PI - 0.2) * axis).norm(),
              0.0, 1e-9);
}

}  // namespace
}  // namespace compliant
