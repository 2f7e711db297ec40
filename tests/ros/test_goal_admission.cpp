// admitGoal without a master: one function admits a FollowJointTrajectory goal or names the control_msgs
// error code and the reason it is rejected for, before anything reaches the loop. A three-joint arm (the
// third continuous) with its follower configuration, the ROS-side limits, a loop clock and the collision hold,
// as ArmInterface hands them to the action server.
#include <control_msgs/FollowJointTrajectoryAction.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "compliant/trajectory/trajectory_validation.hpp"
#include "compliant_control_ros/goal_admission.hpp"

namespace compliant::ros_bridge {
namespace {

using Goal = control_msgs::FollowJointTrajectoryGoal;
using Result = control_msgs::FollowJointTrajectoryResult;

const std::vector<std::string> kJoints = {"a", "b", "c"};

FollowerConfig followerConfig() {
  FollowerConfig c;
  c.joint_names = kJoints;
  c.lower_limits = Eigen::Vector3d(-1.0, -2.0, -3.0);
  c.upper_limits = Eigen::Vector3d(1.0, 2.0, 3.0);
  c.continuous = {false, false, true};
  c.max_velocity = Eigen::Vector3d::Constant(1.0);
  c.max_acceleration = Eigen::Vector3d::Constant(10.0);
  c.max_points = 4;
  c.segment_limits = SegmentLimitPolicy::kReject;
  c.default_tolerances.path_position = Eigen::Vector3d(0.1, 0.2, 0.3);
  c.default_tolerances.goal_position = Eigen::Vector3d(0.01, 0.02, 0.03);
  c.default_tolerances.goal_velocity = Eigen::Vector3d(0.5, 0.5, 0.5);
  return checkedConfig(c);
}

InputLimits inputLimits() {
  InputLimits l;
  l.lower = Eigen::Vector3d(-1.0, -2.0, -3.0);
  l.upper = Eigen::Vector3d(1.0, 2.0, 3.0);
  l.continuous = {false, false, true};
  l.max_velocity = Eigen::Vector3d::Constant(1.0);
  return l;
}

trajectory_msgs::JointTrajectoryPoint point(std::vector<double> q, double t) {
  trajectory_msgs::JointTrajectoryPoint p;
  p.positions = std::move(q);
  p.time_from_start = ros::Duration(t);
  return p;
}

Goal goalOf(std::vector<std::string> names, std::vector<trajectory_msgs::JointTrajectoryPoint> points) {
  Goal g;
  g.trajectory.joint_names = std::move(names);
  g.trajectory.points = std::move(points);
  return g;
}

control_msgs::JointTolerance tolerance(const std::string& name, double position, double velocity = 0.0) {
  control_msgs::JointTolerance t;
  t.name = name;
  t.position = position;
  t.velocity = velocity;
  return t;
}

// What ArmInterface owns and hands to the action server by reference.
class GoalAdmissionTest : public ::testing::Test {
 protected:
  FollowerConfig follower_ = followerConfig();
  InputLimits limits_ = inputLimits();
  LoopClock clock_;
  std::string held_;
  AdmissionContext arm_{follower_, limits_, false, clock_, held_};

  // Expects a rejection with `code` whose reason contains `text`.
  static void expectRejected(const GoalAdmission& a, int code, const std::string& text) {
    EXPECT_FALSE(a);
    EXPECT_EQ(a.error_code, code) << a.error_string;
    EXPECT_NE(a.error_string.find(text), std::string::npos) << a.error_string;
  }
};

TEST_F(GoalAdmissionTest, AcceptedGoalCarriesTheTrajectoryAndItsTolerances) {
  Goal g = goalOf(kJoints, {point({0.1, 0.2, 3.5}, 1.0), point({0.2, 0.4, 3.6}, 2.0)});
  g.path_tolerance = {tolerance("a", 0.05)};
  g.goal_tolerance = {tolerance("b", 0.0, 0.25), tolerance("c", -1.0, -1.0)};
  g.goal_time_tolerance = ros::Duration(0.5);
  const GoalAdmission a = admitGoal(g, arm_);
  ASSERT_TRUE(a) << a.error_string;
  EXPECT_EQ(a.error_code, Result::SUCCESSFUL);
  EXPECT_TRUE(a.error_string.empty());
  const JointTrajectory& t = a.trajectory;
  EXPECT_EQ(t.joint_names, kJoints);
  EXPECT_DOUBLE_EQ(t.start_time, 0.0) << "header.stamp 0: now";
  ASSERT_EQ(t.points.size(), 2u);
  EXPECT_DOUBLE_EQ(t.points[1].time_from_start, 2.0);
  EXPECT_DOUBLE_EQ(t.points[1].positions[2], 3.6) << "the continuous joint has no position limits";
  ASSERT_EQ(t.path_tolerance.size(), 1u);
  EXPECT_DOUBLE_EQ(t.path_tolerance[0].position, 0.05);
  ASSERT_EQ(t.goal_tolerance.size(), 2u);
  EXPECT_DOUBLE_EQ(t.goal_tolerance[0].position, 0.02) << "0: the follower's default for joint b";
  EXPECT_DOUBLE_EQ(t.goal_tolerance[0].velocity, 0.25);
  EXPECT_DOUBLE_EQ(t.goal_tolerance[1].position, 0.0) << "-1: the check is off";
  EXPECT_DOUBLE_EQ(t.goal_tolerance[1].velocity, 0.0);
  EXPECT_DOUBLE_EQ(t.goal_time_tolerance, 0.5);

  g.goal_time_tolerance = ros::Duration(0.0);
  EXPECT_DOUBLE_EQ(admitGoal(g, arm_).trajectory.goal_time_tolerance, -1.0) << "0: the follower's default";
  g.goal_time_tolerance = ros::Duration(-1.0);
  EXPECT_DOUBLE_EQ(admitGoal(g, arm_).trajectory.goal_time_tolerance, 0.0) << "< 0: no grace time";
}

TEST_F(GoalAdmissionTest, WrongJointNamesAreInvalidJoints) {
  const std::vector<double> q = {0.0, 0.0, 0.0};
  expectRejected(admitGoal(Goal(), arm_), Result::INVALID_JOINTS, "trajectory.joint_names is empty");
  expectRejected(admitGoal(Goal(), arm_), Result::INVALID_JOINTS, "this arm's joints are a, b, c");
  expectRejected(admitGoal(goalOf({"a", "x", "c"}, {point(q, 1.0)}), arm_), Result::INVALID_JOINTS,
                 "unknown joint name(s) x");
  expectRejected(admitGoal(goalOf({"a", "a", "b", "c"}, {point({0, 0, 0, 0}, 1.0)}), arm_), Result::INVALID_JOINTS,
                 "duplicate joint name(s) a");
  expectRejected(admitGoal(goalOf({"a", "b"}, {point({0, 0}, 1.0)}), arm_), Result::INVALID_JOINTS,
                 "missing joint(s) c");
  const AdmissionContext partial{follower_, limits_, true, clock_, held_};
  EXPECT_TRUE(admitGoal(goalOf({"a", "b"}, {point({0, 0}, 1.0)}), partial)) << "~allow_partial_joints_goal";
  Goal g = goalOf(kJoints, {point(q, 1.0)});
  g.goal_tolerance = {tolerance("x", 0.1)};
  expectRejected(admitGoal(g, arm_), Result::INVALID_JOINTS, "goal_tolerance: unknown joint 'x'");
}

// An empty trajectory that names the joints stops the arm (JTC semantics), even while a collision reaction
// holds it; one with points is refused then, naming the hold.
TEST_F(GoalAdmissionTest, EmptyTrajectoryIsAStopAndAHeldArmTakesOnlyThat) {
  const GoalAdmission stop = admitGoal(goalOf(kJoints, {}), arm_);
  ASSERT_TRUE(stop) << stop.error_string;
  EXPECT_TRUE(stop.trajectory.points.empty());
  held_ = "arm 'right' is held by its collision reaction (...); call reset_collision first";
  EXPECT_TRUE(admitGoal(goalOf(kJoints, {}), arm_));
  expectRejected(admitGoal(goalOf(kJoints, {point({0.1, 0.2, 0.3}, 1.0)}), arm_), Result::INVALID_GOAL,
                 "call reset_collision first");
}

// The follower's own validation runs here, before the goal is accepted or ends anything.
TEST_F(GoalAdmissionTest, TimesThatDoNotIncreaseAndTooManyPointsAreInvalidGoal) {
  const std::vector<double> q = {0.1, 0.2, 0.3};
  expectRejected(admitGoal(goalOf(kJoints, {point(q, 1.0), point(q, 0.5)}), arm_), Result::INVALID_GOAL,
                 "points[1].time_from_start: 0.500000 s does not increase");
  expectRejected(admitGoal(goalOf(kJoints, {point(q, 1.0), point(q, 1.0)}), arm_), Result::INVALID_GOAL,
                 "does not increase");
  std::vector<trajectory_msgs::JointTrajectoryPoint> many;
  for (int k = 1; k <= 5; ++k) many.push_back(point(q, k));
  expectRejected(admitGoal(goalOf(kJoints, many), arm_), Result::INVALID_GOAL, "exceed the capacity of 4");
}

TEST_F(GoalAdmissionTest, TolerancesThatAreNotFiniteAreInvalidGoal) {
  Goal g = goalOf(kJoints, {point({0.1, 0.2, 0.3}, 1.0)});
  g.path_tolerance = {tolerance("b", std::numeric_limits<double>::quiet_NaN())};
  expectRejected(admitGoal(g, arm_), Result::INVALID_GOAL, "path_tolerance of joint 'b': not finite");
  g.path_tolerance = {tolerance("b", 0.0, std::numeric_limits<double>::infinity())};
  expectRejected(admitGoal(g, arm_), Result::INVALID_GOAL, "not finite");
  g.path_tolerance = {tolerance("b", 0.0)};
  const GoalAdmission a = admitGoal(g, arm_);
  ASSERT_TRUE(a) << a.error_string;
  EXPECT_DOUBLE_EQ(a.trajectory.path_tolerance[0].position, 0.2) << "0: the follower's default for joint b";
}

// The limits are referenced, not copied: what dynamic_reconfigure tuned applies to the next goal.
TEST_F(GoalAdmissionTest, TunedLimitsApplyToTheNextGoal) {
  const Goal g = goalOf(kJoints, {point({0.0, 0.0, 0.0}, 1.0), point({0.7, 0.0, 0.0}, 2.0)});
  EXPECT_TRUE(admitGoal(g, arm_));
  limits_.max_velocity[0] = 0.5;
  expectRejected(admitGoal(g, arm_), Result::INVALID_GOAL, "beyond the velocity limit 0.5 rad/s");
  limits_.max_velocity[0] = 1.0;
  limits_.position_margin = 0.4;
  expectRejected(admitGoal(g, arm_), Result::INVALID_GOAL, "less the margin 0.4 rad");
}

// Nothing left to execute is refused before anything is preempted: INVALID_GOAL for a trajectory that starts
// now and ends at time_from_start 0, OLD_HEADER_TIMESTAMP for one whose stamp puts its end in the past.
TEST_F(GoalAdmissionTest, NothingLeftToExecuteAndHeaderStamps) {
  const std::vector<double> q = {0.1, 0.2, 0.3};
  expectRejected(admitGoal(goalOf(kJoints, {point(q, 0.0)}), arm_), Result::INVALID_GOAL,
                 "every point lies in the past");
  Goal g = goalOf(kJoints, {point(q, 1.0)});
  g.trajectory.header.stamp = ros::Time(995.0);
  const GoalAdmission before_clock = admitGoal(g, arm_);  // no loop time observed yet: a stamp means now
  ASSERT_TRUE(before_clock) << before_clock.error_string;
  EXPECT_DOUBLE_EQ(before_clock.trajectory.start_time, 0.0);

  clock_.observe(10.0, ros::Time(1000.0));  // loop time 10 s is ROS time 1000 s
  expectRejected(admitGoal(g, arm_), Result::OLD_HEADER_TIMESTAMP, "s in the past: nothing left to execute");
  g.trajectory.header.stamp = ros::Time(1002.0);
  const GoalAdmission future = admitGoal(g, arm_);
  ASSERT_TRUE(future) << future.error_string;
  EXPECT_NEAR(future.trajectory.start_time, 12.0, 1e-9) << "header.stamp on the loop clock";
}

// The command topic passes the same checks (its Check's kind is what a goal's error code is made of).
TEST_F(GoalAdmissionTest, CommandTopicSharesTheTrajectoryChecks) {
  JointTrajectory out;
  trajectory_msgs::JointTrajectory msg = goalOf({"a", "x", "c"}, {point({0, 0, 0}, 1.0)}).trajectory;
  Check c = admitTrajectory(msg, arm_, out);
  EXPECT_EQ(c.kind, Check::kInvalidJoints);
  msg = goalOf(kJoints, {point({0.1, 0.2, 0.3}, 0.0)}).trajectory;
  c = admitTrajectory(msg, arm_, out);
  EXPECT_EQ(c.kind, Check::kInvalidGoal);
  EXPECT_NE(c.reason.find("every point lies in the past"), std::string::npos) << c.reason;
  msg = goalOf(kJoints, {point({0.1, 0.2, 0.3}, 1.0)}).trajectory;
  EXPECT_TRUE(admitTrajectory(msg, arm_, out));
  EXPECT_EQ(out.points.size(), 1u);
}

}  // namespace
}  // namespace compliant::ros_bridge
