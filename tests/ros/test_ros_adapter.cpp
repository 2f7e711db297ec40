// The ROS adapter without a master: message MD5 sums, conversions (and the reasons they refuse), the
// dynamic_reconfigure layout built at runtime from an arm's joints (with the collision group), and the loop
// side (snapshot hook, Cartesian source, a monitored arm's collision state) without allocation.
#include <control_msgs/FollowJointTrajectoryAction.h>
#include <control_msgs/JointTolerance.h>
#include <control_msgs/QueryTrajectoryState.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "compliant/model/kinematics.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/runtime/mock_hardware.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "compliant_control_ros/ControllerState.h"
#include "compliant_control_ros/arm_tuning.hpp"
#include "compliant_control_ros/cartesian_source.hpp"
#include "compliant_control_ros/conversions.hpp"
#include "compliant_control_ros/goal_admission.hpp"
#include "compliant_control_ros/log_throttle.hpp"
#include "compliant_control_ros/snapshot.hpp"
#include "support/allocation_counter.hpp"

namespace compliant::ros_bridge {
namespace {

template <typename M>
std::string md5() {
  return ros::message_traits::MD5Sum<M>::value();
}

// The published control_msgs (1.5, ROS Noetic) sums: a client built against the real package (MoveIt's
// controller manager) only connects when they match.
TEST(RosMessages, ControlMsgsMd5MatchesPublishedDefinition) {
  EXPECT_EQ(md5<control_msgs::JointTolerance>(), "f544fe9c16cf04547e135dd6063ff5be");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryGoal>(), "69636787b6ecbde4d61d711979bc7ecb");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryResult>(), "493383b18409bfb604b4e26c676401d2");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryFeedback>(), "10817c60c2486ef6b33e97dcd87f4474");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryActionGoal>(), "cff5c1d533bf2f82dd0138d57f4304bb");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryActionResult>(), "c4fb3b000dc9da4fd99699380efcc5d9");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryActionFeedback>(), "d8920dc4eae9fc107e00999cce4be641");
  EXPECT_EQ(md5<control_msgs::FollowJointTrajectoryAction>(), "bc4f9b743838566551c0390c65f1a248");
  EXPECT_EQ(std::string(ros::message_traits::DataType<control_msgs::FollowJointTrajectoryActionGoal>::value()),
            "control_msgs/FollowJointTrajectoryActionGoal");
  // query_state (issue 9 item 5): the JTC's service type, as rqt_joint_trajectory_controller calls it.
  EXPECT_EQ(std::string(ros::service_traits::MD5Sum<control_msgs::QueryTrajectoryState>::value()),
            "ec93cdecbd8062d761aa52b7c90cd44b");
  EXPECT_EQ(std::string(ros::service_traits::DataType<control_msgs::QueryTrajectoryState>::value()),
            "control_msgs/QueryTrajectoryState");
  EXPECT_EQ(control_msgs::FollowJointTrajectoryResult::PATH_TOLERANCE_VIOLATED, -4);
  EXPECT_EQ(control_msgs::FollowJointTrajectoryResult::GOAL_TOLERANCE_VIOLATED, -5);
}

const std::vector<std::string> kJoints = {"a", "b", "c"};

InputLimits limits() {
  InputLimits l;
  l.lower = Eigen::Vector3d(-1.0, -2.0, -3.0);
  l.upper = Eigen::Vector3d(1.0, 2.0, 3.0);
  l.continuous = {false, false, true};
  l.max_velocity = Eigen::Vector3d(1.0, 1.0, 1.0);
  return l;
}

trajectory_msgs::JointTrajectory trajectory(std::vector<std::string> names, std::vector<double> q, double t) {
  trajectory_msgs::JointTrajectory m;
  m.joint_names = std::move(names);
  trajectory_msgs::JointTrajectoryPoint p;
  p.positions = std::move(q);
  p.time_from_start = ros::Duration(t);
  m.points.push_back(p);
  return m;
}

// Issue 9 item 4: goal_time_tolerance as the JTC's updateSegmentTolerances: > 0 sets it, 0 keeps the
// default, < 0 means no grace time (0 s; before, any value <= 0 became the node's default of 1 s).
TEST(RosConversions, GoalTimeToleranceFollowsTheJtc) {
  EXPECT_DOUBLE_EQ(toGoalTimeTolerance(ros::Duration(2.5)), 2.5);
  EXPECT_DOUBLE_EQ(toGoalTimeTolerance(ros::Duration(0.0)), -1.0);  // JointTrajectory: < 0 = the default
  EXPECT_DOUBLE_EQ(toGoalTimeTolerance(ros::Duration(-1.0)), 0.0);
  EXPECT_DOUBLE_EQ(toGoalTimeTolerance(ros::Duration(-0.001)), 0.0);
}

// Issue 9 item 10: two publishers alternating NaN and wrong-size setpoints at 1 kHz made 8 844 ERROR lines
// in 5 s (the old throttle was keyed on the exact text, so alternating reasons defeated it).
TEST(RefusalThrottle, AlternatingReasonsAreThrottledPerClassWithACount) {
  RefusalThrottle throttle(1.0, 5);
  const std::string nan = "positions of joint 'left_joint_2': not finite";
  const std::string size = "positions: expected 7 values (a, b), got 6";
  int lines = 0;
  std::uint64_t suppressed = 0, reported = 0;
  for (int k = 0; k < 5000; ++k) {  // 5 s at 1 kHz, alternating
    const std::string& r = k % 2 ? nan : size;
    if (throttle.admit("setpoint", r, k * 1e-3, suppressed)) {
      ++lines;
      reported += suppressed;
    }
  }
  EXPECT_LE(lines, 2 * 5 + 2) << "one line per class and second";
  EXPECT_GE(lines, 2);
  // Those of the last second are reported with the next line of their class.
  EXPECT_GT(reported, 3900u) << "the suppressed refusals are counted in the lines that are logged";
  // One class whatever the joint or number; different inputs are throttled separately.
  EXPECT_EQ(RefusalThrottle::classOf("positions of joint 'a': 3 rad beyond the limits [-1, 1]"),
            RefusalThrottle::classOf("positions of joint 'b': 7.5 rad beyond the limits [-2.24, 2.24]"));
  EXPECT_NE(RefusalThrottle::classOf(nan), RefusalThrottle::classOf(size));
  EXPECT_TRUE(throttle.admit("command", nan, 5.0, suppressed));
  // A flood of distinct classes on one input: at most max_lines per second.
  RefusalThrottle many(1.0, 5);
  int flood = 0;
  for (int k = 0; k < 1000; ++k)
    if (many.admit("setpoint", "unknown joint name(s) x" + std::string(static_cast<std::size_t>(k % 50), 'y'), k * 1e-4,
                   suppressed))
      ++flood;
  EXPECT_LE(flood, 5);
}

// ROS logs are ASCII: the library's symbols are spelled out, anything else becomes one '?' per character.
TEST(RosConversions, AsciiTextSpellsTheLibrarySymbolsAndMarksTheRest) {
  EXPECT_EQ(asciiText("expected \u2265 0, \u2264 1, 3 \u00d7 4, rad/s\u00b2, \u2212x"),
            "expected >= 0, <= 1, 3 x 4, rad/s^2, -x");
  EXPECT_EQ(asciiText("caf\u00e9 \u4e2d!"), "caf? ?!");
  EXPECT_EQ(asciiText("plain"), "plain");
}

TEST(RosConversions, TrajectoryNamesChecked) {
  JointTrajectory out;
  Check c = toJointTrajectory(trajectory({"a", "b", "c"}, {0.1, 0.2, 0.3}, 1.0), kJoints, 0.0, false, out);
  ASSERT_TRUE(c) << c.reason;
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_DOUBLE_EQ(out.points[0].time_from_start, 1.0);

  c = toJointTrajectory(trajectory({"a", "x", "c"}, {0, 0, 0}, 1.0), kJoints, 0.0, false, out);
  EXPECT_FALSE(c);
  EXPECT_EQ(c.kind, Check::kInvalidJoints);
  EXPECT_NE(c.reason.find("unknown joint name(s) x"), std::string::npos) << c.reason;

  c = toJointTrajectory(trajectory({"a", "b"}, {0, 0}, 1.0), kJoints, 0.0, false, out);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("missing joint(s) c"), std::string::npos) << c.reason;
  EXPECT_TRUE(toJointTrajectory(trajectory({"a", "b"}, {0, 0}, 1.0), kJoints, 0.0, true, out));

  c = toJointTrajectory(trajectory({"a", "a", "b", "c"}, {0, 0, 0, 0}, 1.0), kJoints, 0.0, false, out);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("duplicate"), std::string::npos) << c.reason;
}

TEST(RosConversions, TrajectoryLimitsChecked) {
  JointTrajectory out;
  ASSERT_TRUE(toJointTrajectory(trajectory({"a", "b", "c"}, {1.5, 0.0, 9.0}, 10.0), kJoints, 0.0, false, out));
  Check c = checkLimits(out, kJoints, limits());
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("joint 'a'"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("beyond the limits"), std::string::npos) << c.reason;

  // 9 rad on the continuous joint c is fine; 0.9 rad on a too, unless the margin says otherwise.
  ASSERT_TRUE(toJointTrajectory(trajectory({"a", "b", "c"}, {0.9, 0.0, 9.0}, 10.0), kJoints, 0.0, false, out));
  EXPECT_TRUE(checkLimits(out, kJoints, limits()));
  InputLimits tight = limits();
  tight.position_margin = 0.2;
  EXPECT_FALSE(checkLimits(out, kJoints, tight));

  // Two points 1.5 rad apart in 0.5 s need 3 rad/s.
  auto m = trajectory({"a", "b", "c"}, {0.0, 0.0, 0.0}, 1.0);
  trajectory_msgs::JointTrajectoryPoint p;
  p.positions = {0.0, 1.5, 0.0};
  p.time_from_start = ros::Duration(1.5);
  m.points.push_back(p);
  ASSERT_TRUE(toJointTrajectory(m, kJoints, 0.0, false, out));
  c = checkLimits(out, kJoints, limits());
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("beyond the velocity limit"), std::string::npos) << c.reason;
}

TEST(RosConversions, SetpointChecked) {
  StreamSetpoint sp;
  sp.positions = Eigen::VectorXd::Zero(3);
  sp.velocities = Eigen::VectorXd::Zero(3);
  trajectory_msgs::JointTrajectoryPoint p;
  p.positions = {0.1, 0.2, 0.3};
  ASSERT_TRUE(toSetpoint(p, kJoints, limits(), sp));
  EXPECT_DOUBLE_EQ(sp.positions[1], 0.2);
  EXPECT_FALSE(sp.has_velocities);

  p.positions = {0.1, std::numeric_limits<double>::quiet_NaN(), 0.3};
  Check c = toSetpoint(p, kJoints, limits(), sp);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("joint 'b': not finite"), std::string::npos) << c.reason;
  EXPECT_DOUBLE_EQ(sp.positions[1], 0.2) << "a refused setpoint must not change the output";

  p.positions = {0.1, 0.2};
  c = toSetpoint(p, kJoints, limits(), sp);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("expected 3 values"), std::string::npos) << c.reason;

  p.positions = {0.1, 2.5, 0.3};
  EXPECT_FALSE(toSetpoint(p, kJoints, limits(), sp));

  p.positions = {0.1, 0.2, 0.3};
  p.velocities = {0.0, 5.0, 0.0};
  c = toSetpoint(p, kJoints, limits(), sp);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("velocity limit"), std::string::npos) << c.reason;
}

TEST(RosConversions, ToleranceConventions) {
  std::vector<control_msgs::JointTolerance> in(3);
  in[0].name = "a";
  in[0].position = 0.05;  // set
  in[1].name = "b";
  in[1].position = 0.0;  // default
  in[2].name = "c";
  in[2].position = -1.0;  // off
  std::vector<JointTolerance> out;
  const Eigen::Vector3d dflt(0.1, 0.2, 0.3);
  ASSERT_TRUE(toTolerances(in, kJoints, dflt, Eigen::Vector3d::Zero(), "goal_tolerance", out));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out[0].position, 0.05);
  EXPECT_DOUBLE_EQ(out[1].position, 0.2);
  EXPECT_DOUBLE_EQ(out[2].position, 0.0);
  in[0].name = "nope";
  EXPECT_FALSE(toTolerances(in, kJoints, dflt, Eigen::Vector3d::Zero(), "goal_tolerance", out));
}

TEST(RosConversions, PoseFrames) {
  geometry_msgs::PoseStamped m;
  m.pose.orientation.w = 1.0;
  m.pose.position.x = 0.3;
  Eigen::Isometry3d base_in_root = Eigen::Isometry3d::Identity();
  base_in_root.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
  Eigen::Isometry3d out;
  m.header.frame_id = "base";
  ASSERT_TRUE(toBasePose(m, "base", "world", base_in_root, out));
  EXPECT_NEAR(out.translation().x(), 0.3, 1e-12);
  m.header.frame_id = "world";
  ASSERT_TRUE(toBasePose(m, "base", "world", base_in_root, out));
  EXPECT_NEAR(out.translation().y(), -1.0, 1e-12);
  m.header.frame_id = "camera";
  Check c = toBasePose(m, "base", "world", base_in_root, out);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("camera"), std::string::npos);
  m.header.frame_id = "base";
  m.pose.orientation.w = 0.5;
  c = toBasePose(m, "base", "world", base_in_root, out);
  EXPECT_FALSE(c);
  EXPECT_NE(c.reason.find("norm"), std::string::npos);
}

// Any number of joints: the parameters are built from the list, and map back to the same gains.
TEST(RosTuning, CollisionGroupMapsToAContactScale) {
  TuningLayout layout;
  addCollisionTuning(layout);
  ASSERT_EQ(layout.groups, std::vector<std::string>{"collision"});
  ASSERT_EQ(layout.params.size(), 2u);
  EXPECT_EQ(layout.params[0].name, "contact_scale");
  EXPECT_GT(layout.params[0].min, 0.0) << "a scale of 0 would make every residual a collision";
  EXPECT_EQ(layout.params[0].value, 1.0);
  EXPECT_EQ(layout.params[1].name, "collision_detection");
  EXPECT_EQ(layout.params[1].type, ReconfigureParam::Type::kBool);
  EXPECT_FALSE(touchesGains({"contact_scale", "collision_detection"}));
  EXPECT_EQ(contactScaleOf({{"contact_scale", 3.0}, {"collision_detection", 1.0}}), 3.0);
  EXPECT_TRUE(std::isinf(contactScaleOf({{"contact_scale", 3.0}, {"collision_detection", 0.0}})));
}

TEST(RosTuning, LayoutFollowsTheJoints) {
  for (std::size_t n : {3u, 7u}) {
    std::vector<std::string> joints;
    for (std::size_t j = 0; j < n; ++j) joints.push_back("arm_joint_" + std::to_string(j + 1));
    GainSet g(static_cast<Eigen::Index>(n));
    g.joint_stiffness.setLinSpaced(10.0, 70.0);
    g.joint_damping.setConstant(2.0);
    g.observer_gain.setConstant(75.0);
    g.task_stiffness.diagonal() << 1000, 1000, 650, 22.5, 12.5, 12.5;
    g.task_stiffness(0, 1) = 5.0;  // off-diagonal entries survive tuning
    InputLimits lim;
    lim.max_velocity = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 1.2);
    const TuningLayout layout = makeTuningLayout(joints, g, 0.0, 0.5, lim);
    EXPECT_EQ(layout.params.size(), 3 + 6 * n + 12 + 1);
    EXPECT_EQ(layout.groups.size(), n + 3);
    ParamValues v;
    for (const auto& p : layout.params) {
      EXPECT_LE(p.min, p.value) << p.name;
      EXPECT_LE(p.value, p.max) << p.name;
      v[p.name] = p.value;
    }
    v["arm_joint_2_stiffness"] = 42.0;
    v["task_damping_rz"] = 3.0;
    v["gravity_compensation"] = 0.0;
    GainSet tuned = g;
    valuesToGains(v, joints, tuned);
    EXPECT_EQ(tuned.gravity_scale, 0.0);
    EXPECT_TRUE(touchesGains({"gravity_compensation"}));
    EXPECT_DOUBLE_EQ(tuned.joint_stiffness[1], 42.0);
    EXPECT_DOUBLE_EQ(tuned.task_damping(5, 5), 3.0);
    EXPECT_DOUBLE_EQ(tuned.task_stiffness(0, 1), 5.0);
    EXPECT_DOUBLE_EQ(tuned.joint_stiffness[0], g.joint_stiffness[0]);
    EXPECT_TRUE(touchesGains({"arm_joint_2_stiffness"}));
    EXPECT_TRUE(touchesGains({"task_damping_rz"}));
    EXPECT_TRUE(touchesGains({"arm_joint_1_observer_Li"}));
    EXPECT_FALSE(touchesGains({"blend", "ramp_time", "arm_joint_1_velocity_limit", "position_limit_margin"}));
  }
}

// dynamic_reconfigure's door: a tuned set that breaks the gain rules is refused naming the parameter, the field
// and the value, and the gains stay as they were.
TEST(RosTuning, TuningThatBreaksTheGainRulesIsRefusedWithTheReason) {
  const std::vector<std::string> joints = {"arm_joint_1", "arm_joint_2", "arm_joint_3"};
  GainSet g(3);
  g.joint_stiffness.setConstant(20.0);
  g.joint_damping.setConstant(2.0);
  g.observer_gain.setConstant(75.0);
  g.observer_proportional.setConstant(20.0);
  g.observer_integral.setConstant(60.0);
  g.task_stiffness.diagonal().setConstant(100.0);
  const GainSet before = g;
  std::string why;
  EXPECT_FALSE(tuneGains({{"arm_joint_2_observer_Li", 250.0}}, joints, g, why));
  EXPECT_NE(why.find("arm_joint_2_observer_Li refused (observer_integral[1]: must be below Lp²/2 = 200"),
            std::string::npos)
      << why;
  EXPECT_FALSE(tuneGains({{"arm_joint_3_damping", -1.0}}, joints, g, why));
  EXPECT_NE(why.find("arm_joint_3_damping refused (joint_damping[2]: -1 is outside [0, 10000])"), std::string::npos)
      << why;
  EXPECT_FALSE(tuneGains({{"task_stiffness_z", -50.0}}, joints, g, why));
  EXPECT_NE(why.find("task_stiffness: not positive semi-definite (eigenvalue -50)"), std::string::npos) << why;
  EXPECT_FALSE(tuneGains({{"gravity_compensation", 2.0}}, joints, g, why));
  EXPECT_NE(why.find("gravity_compensation refused (gravity_scale: 2 is outside [0, 1])"), std::string::npos) << why;
  EXPECT_TRUE(g.joint_damping.isApprox(before.joint_damping));
  EXPECT_TRUE(g.observer_integral.isApprox(before.observer_integral));
  EXPECT_DOUBLE_EQ(g.gravity_scale, before.gravity_scale);
  EXPECT_TRUE(tuneGains({{"arm_joint_3_damping", 3.0}}, joints, g, why)) << why;
  EXPECT_DOUBLE_EQ(g.joint_damping[2], 3.0);
}

// The parts of the adapter that run in the loop — the snapshot hook (the loop's cycle hook) and the
// in-loop Cartesian source of target_pose — on Frank's two arms with MockHardware: no allocation per cycle,
// and the source brings the tool to its target.
TEST(RosLoopSide, SnapshotHookAndCartesianSourceRunWithoutAllocating) {
  const ControllerSetup setup = loadControllerSetup(COMPLIANT_SOURCE_DIR "/config/frank.yaml");
  std::vector<std::unique_ptr<CompliantController>> controllers;
  std::vector<std::unique_ptr<ArmRuntime>> runtimes;
  std::vector<ArmRuntime*> arms;
  std::vector<MockArmConfig> mock;
  Eigen::VectorXd q0(7);
  q0 << 0.1, 0.4, -0.2, 1.3, 0.2, 0.7, -0.1;
  for (const ArmSetup& a : setup.arms) {
    ControllerOptions o = a.options;
    o.gravity_source = GravitySource::kNone;  // the mock has no gravity
    o.torque_sensor_sign = 1.0;
    // The second arm monitors collisions: on the gravity-free mock its residual is the model's gravity, so an
    // event latches and the hook copies the collision state, r and F̂ with everything else.
    o.collision.enabled = &a == &setup.arms.back();
    controllers.push_back(std::make_unique<CompliantController>(a.model, o, a.profile("joint")));
    controllers.back()->setBlendProfiles(a.profile(a.blend_joint_profile), a.profile(a.blend_task_profile));
    runtimes.push_back(std::make_unique<ArmRuntime>(a.name, *controllers.back(), followerConfigFor(a.model, 16)));
    arms.push_back(runtimes.back().get());
    MockArmConfig m;
    m.description = {a.name, a.model.jointNames()};
    m.q0 = q0;
    m.damping = Eigen::VectorXd::Constant(7, 0.5);
    mock.push_back(m);
  }
  MockHardware hw(mock, ClockKind::kSimulated);
  LoopOptions lo;
  lo.telemetry_decimation = 0;
  ControlLoop loop(hw, arms, lo);
  SnapshotRecorder recorder(loop, 1, 10, 32);
  recorder.attach(loop);
  const RobotModel& model = setup.arms[0].model;
  CartesianPoseSource source(model, CartesianFrontEndOptions{}, lo.period);
  KinematicsData kin(model);
  kin.compute(q0, KinematicsData::kPose);
  Eigen::Isometry3d target = kin.tipPose();
  target.translation() += Eigen::Vector3d(0.0, 0.0, 0.02);

  std::uint64_t collisions = 0;  // the second arm's, as the snapshots report them
  double residual = 0.0;         // its largest |r_i| in a snapshot [N·m]
  auto drain = [&](std::size_t& seen) {
    while (const LoopSnapshot* s = recorder.queue().front()) {
      ++seen;
      collisions = std::max(collisions, s->arms.back().status.collisions);
      residual = std::max(residual, s->arms.back().status.external_torque.cwiseAbs().maxCoeff());
      recorder.queue().pop();
    }
  };
  std::size_t snapshots = 0;
  for (int k = 0; k < 20; ++k) loop.cycle();
  drain(snapshots);
  source.setTarget(target);
  runtimes[0]->setReferenceSource(&source);
  for (int k = 0; k < 20; ++k) loop.cycle();  // adopt the source, first steps
  drain(snapshots);
  std::size_t allocations = 0;
  for (int k = 0; k < 3000; ++k) {
    {
      test::ScopedAllocationCount count;
      loop.cycle();
      allocations += count.count();
    }
    if (k % 16 == 0) drain(snapshots);
  }
  drain(snapshots);
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(snapshots, 3000u);
  EXPECT_EQ(recorder.dropped(), 0u);
  kin.compute(runtimes[0]->desired().q, KinematicsData::kPose);
  EXPECT_LT((kin.tipPose().translation() - target.translation()).norm(), 1e-3);
  EXPECT_NE(runtimes[0]->referenceSource(), nullptr);
  EXPECT_EQ(collisions, 1u) << "the monitored arm's event did not reach the snapshots";
  EXPECT_GT(residual, 0.1);
}

}  // namespace
}  // namespace compliant::ros_bridge
