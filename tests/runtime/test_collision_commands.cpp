// ArmRuntime's collision channel on a closed loop: a Gen3 (config/gen3.yaml, collision monitoring on) on the
// tests' rigid KDL plant, stepped by a ControlLoop on a simulated clock. Proves that a push latches an event
// the feedback and telemetry carry (with r and F̂), that the reaction aborts the running goal with a reason
// and refuses motion until a reset, that the reset hands the arm back without a step in the desired state so
// that a later trajectory succeeds, that the contact scale reaches the detector (∞ = off), that reaction
// ignore only reports, and that invalid commands are refused when sent (never a silent no-op).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/runtime/telemetry.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/gen3.hpp"
#include "support/planar_arm.hpp"
#include "support/rigid_arm_plant.hpp"

namespace compliant {
namespace {

using test::kGen3Home;
constexpr double kInf = std::numeric_limits<double>::infinity();

// RigidArmPlant as the loop's hardware: one arm, the simulated clock, the command applied over each period.
class RigidArmHardware final : public HardwareInterface {
 public:
  RigidArmHardware(const RobotModel& model, double sensor_sign)
      : descriptions_{{"arm", model.jointNames()}},
        plant_(model, (Eigen::VectorXd(7) << 0.4, 0.4, 0.4, 0.4, 0.22, 0.22, 0.22).finished(), sensor_sign),
        tau_(Eigen::VectorXd::Zero(7)) {
    plant_.setFriction(Eigen::VectorXd::Constant(7, 1.0), Eigen::VectorXd::Constant(7, 0.5));
    plant_.setState(kGen3Home, Eigen::VectorXd::Zero(7));
  }
  const std::vector<ArmDescription>& arms() const override { return descriptions_; }
  ClockKind clockKind() const override { return ClockKind::kSimulated; }
  bool read(std::vector<JointState>& states) override {
    plant_.read(states[0]);
    return true;
  }
  bool write(const std::vector<Eigen::VectorXd>& torques) override {
    tau_ = torques[0];
    return true;
  }
  double time() const override { return t_; }
  void advance(double dt) override {
    plant_.step(tau_, dt, 1);
    t_ += dt;
  }
  test::RigidArmPlant& plant() { return plant_; }

 private:
  std::vector<ArmDescription> descriptions_;
  test::RigidArmPlant plant_;
  Eigen::VectorXd tau_;
  double t_ = 0.0;
};

struct Rig {
  ControllerSetup setup = loadControllerSetup(test::repoPath("config/gen3.yaml"));
  std::unique_ptr<CompliantController> controller;
  std::unique_ptr<ArmRuntime> runtime;
  std::unique_ptr<RigidArmHardware> hw;
  std::unique_ptr<ControlLoop> loop;

  explicit Rig(bool monitoring, CollisionReaction reaction = CollisionReaction::kStop, bool takes_arm = true) {
    const ArmSetup& a = setup.arm("arm");
    ControllerOptions o = a.options;
    o.collision.enabled = monitoring;
    o.collision.reaction = reaction;
    controller = std::make_unique<CompliantController>(a.model, o, a.profile(a.initial_profile));
    ArmRuntimeOptions ro;
    ro.collision_takes_arm = takes_arm;
    runtime = std::make_unique<ArmRuntime>("arm", *controller, followerConfigFor(a.model), ro);
    hw = std::make_unique<RigidArmHardware>(a.model, a.options.torque_sensor_sign);
    LoopOptions lo;
    lo.telemetry_decimation = 0;
    loop = std::make_unique<ControlLoop>(*hw, std::vector<ArmRuntime*>{runtime.get()}, lo);
  }
  ArmFeedback feedback() {
    ArmFeedback f;
    runtime->pollFeedback(f);
    return f;
  }
  // Joint 0 by `dq0` [rad] from where the arm holds now, in `duration` [s].
  JointTrajectory move(double dq0, double duration) const {
    JointTrajectory traj;
    traj.joint_names = runtime->jointNames();
    JointTrajectoryPoint p;
    p.time_from_start = duration;
    Eigen::VectorXd q = runtime->desired().q;
    q[0] += dq0;
    p.positions.assign(q.data(), q.data() + q.size());
    p.velocities.assign(7, 0.0);
    traj.points.push_back(p);
    return traj;
  }
  // Runs until the feedback satisfies `done` or `max_cycles` have passed; returns the last feedback.
  template <typename Done>
  ArmFeedback runUntil(Done done, int max_cycles) {
    ArmFeedback f;
    for (int k = 0; k < max_cycles; ++k) {
      loop->run(1);
      runtime->pollFeedback(f);
      if (done(f)) return f;
    }
    return f;
  }
  // 10 N·m on J2 (5× its rest threshold, 3.3× the moving one) from now on; runs until an event latches or
  // `max_cycles` have passed.
  ArmFeedback pushUntilLatched(int max_cycles = 100) {
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
    tau[1] = 10.0;
    hw->plant().setExternalTorque(tau);
    return runUntil([](const ArmFeedback& fb) { return fb.collision; }, max_cycles);
  }
  // Starts joint 0 moving 0.2 rad in 1 s after 200 cycles at rest, and pushes 200 cycles into it.
  ArmFeedback pushDuringMove(std::uint64_t* goal) {
    loop->run(200);
    EXPECT_TRUE(runtime->sendTrajectory(move(0.2, 1.0), goal).ok);
    loop->run(200);
    return pushUntilLatched();
  }
};

TEST(CollisionCommands, AreRefusedWithAReasonWhenMonitoringIsOffOrTheValueIsInvalid) {
  Rig off(false);
  Validation v = off.runtime->sendCollisionReset();
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("collision monitoring is off"), std::string::npos) << v.reason;
  v = off.runtime->sendContactScale(2.0);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("collision monitoring is off"), std::string::npos) << v.reason;
  off.loop->run(3);
  ArmFeedback f = off.feedback();
  EXPECT_FALSE(f.collision_monitoring);
  EXPECT_EQ(f.collision_reset_seq, 0u);
  EXPECT_EQ(f.contact_scale_seq, 0u);

  Rig on(true);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    v = on.runtime->sendContactScale(bad);
    EXPECT_FALSE(v.ok) << bad;
    EXPECT_NE(v.reason.find("expected a value in (0, inf]"), std::string::npos) << v.reason;
  }
  for (double bad : {std::nan(""), kInf, -kInf}) {
    v = on.runtime->sendCollisionReset(bad);
    EXPECT_FALSE(v.ok) << bad;
    EXPECT_NE(v.reason.find("ramp_time"), std::string::npos) << v.reason;
  }
  on.loop->run(3);
  f = on.feedback();
  EXPECT_TRUE(f.collision_monitoring);
  EXPECT_EQ(f.contact_scale_seq, 0u) << "a refused command reached the loop";
  EXPECT_EQ(f.collision_reset_seq, 0u) << "a refused command reached the loop";
  std::uint64_t seq = 0;
  ASSERT_TRUE(on.runtime->sendContactScale(kInf, &seq).ok);
  on.loop->run(1);
  f = on.feedback();
  EXPECT_EQ(f.contact_scale_seq, seq);
  EXPECT_EQ(f.contact_scale, kInf);
  ASSERT_TRUE(on.runtime->sendCollisionReset(-1.0, &seq).ok);  // nothing latched: harmless
  on.loop->run(1);
  EXPECT_EQ(on.feedback().collision_reset_seq, seq);
  EXPECT_EQ(on.feedback().commands_rejected, 0u);
}

TEST(CollisionCommands, APushAbortsTheGoalTheResetHandsBackAndTheNextGoalSucceeds) {
  Rig rig(true, CollisionReaction::kStop);
  rig.loop->run(200);  // settle at home
  ArmFeedback f = rig.feedback();
  ASSERT_FALSE(f.collision) << "a collision at rest without a push: the test's plant is not quiet";
  std::uint64_t goal = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(0.4, 2.0), &goal).ok);
  rig.loop->run(500);
  f = rig.feedback();
  ASSERT_EQ(f.goal.state, GoalState::kActive);
  ASSERT_EQ(f.goal.trajectory_id, goal);

  f = rig.pushUntilLatched();  // J2, against the moving threshold of 3 N·m
  ASSERT_TRUE(f.collision) << "a 10 N·m push was not detected within 100 ms";
  const Eigen::VectorXd q_detect = rig.loop->measuredState(0).q;
  EXPECT_TRUE(f.collision_reacting);
  EXPECT_EQ(f.collisions, 1u);
  EXPECT_EQ(f.collision_event.kind, CollisionKind::kJoint);
  EXPECT_EQ(f.collision_event.joint, 1);
  EXPECT_GT(f.collision_event.magnitude, f.collision_event.threshold);
  EXPECT_GT(f.collision_loop_time, 0.7);
  EXPECT_GT(std::abs(f.external_torque[1]), f.collision_event.threshold);
  EXPECT_GT(f.external_wrench.head<3>().norm(), 1.0) << "a torque on J2 is a force at the tool";
  // The goal ends aborted, naming the collision, and the follower no longer runs the trajectory.
  EXPECT_EQ(f.goal.state, GoalState::kAborted);
  EXPECT_EQ(f.goal.trajectory_id, goal);
  EXPECT_EQ(f.collision_aborted_id, goal);
  EXPECT_NE(std::string(f.goal.reason).find("collision"), std::string::npos) << f.goal.reason;
  EXPECT_NE(f.mode, FollowerMode::kTrajectory);
  // The latch froze the fault log with its event and the cycles before it.
  FaultReport report;
  ASSERT_TRUE(rig.loop->takeFaultReport(report));
  EXPECT_EQ(report.collision.kind, CollisionKind::kJoint);
  EXPECT_EQ(report.collision.joint, 1);
  EXPECT_FALSE(report.samples.empty());
  EXPECT_TRUE(report.samples.back().arms[0].collision);
  std::ostringstream csv;
  writeFaultReportCsv(csv, report, {"arm"});
  EXPECT_NE(csv.str().find("# collision: joint 1,"), std::string::npos) << csv.str().substr(0, 200);

  // Motion is refused while latched, with the runtime's reason.
  std::uint64_t refused = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(-0.2, 1.0), &refused).ok);  // valid: the loop refuses it
  rig.loop->run(300);
  f = rig.feedback();
  EXPECT_EQ(f.trajectory_seq, refused);
  EXPECT_EQ(f.last_motion_status, CommandStatus::kRejectedInvalid);
  EXPECT_NE(std::string(rig.runtime->lastRejection()).find("collision is latched"), std::string::npos)
      << rig.runtime->lastRejection();
  EXPECT_TRUE(f.collision);
  EXPECT_EQ(f.goal.state, GoalState::kAborted) << "the aborted goal's result must stay until a new goal";
  // The stop reaction holds J1 where it was (the trajectory would have taken it ~0.1 rad further by now); J2
  // yields to the push only as far as K_stop lets it (10 N·m / 97.5 N·m/rad ≈ 0.1 rad).
  const Eigen::VectorXd& q_now = rig.loop->measuredState(0).q;
  EXPECT_LT(std::abs(q_now[0] - q_detect[0]), 0.02);
  EXPECT_LT(std::abs(q_now[1] - q_detect[1]), 0.15);

  // Push released, reset: the follower holds where the arm is (no step in q*), the reaction fades out.
  rig.hw->plant().setExternalTorque(Eigen::VectorXd::Zero(7));
  rig.loop->run(300);
  std::uint64_t reset = 0;
  ASSERT_TRUE(rig.runtime->sendCollisionReset(0.3, &reset).ok);
  rig.loop->run(1);
  f = rig.feedback();
  EXPECT_EQ(f.collision_reset_seq, reset);
  EXPECT_FALSE(f.collision);
  EXPECT_TRUE(f.collision_reacting) << "the reaction fades out over the ramp";
  EXPECT_LT((rig.runtime->desired().q - rig.loop->measuredState(0).q).cwiseAbs().maxCoeff(), 1e-12);
  f = rig.runUntil([](const ArmFeedback& fb) { return !fb.collision_reacting; }, 1000);
  EXPECT_FALSE(f.collision_reacting);
  EXPECT_FALSE(f.collision) << "the resumed law tripped the detector again";

  // A trajectory after the reset runs to success.
  std::uint64_t next = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(-0.3, 1.5), &next).ok);
  f = rig.runUntil(
      [&](const ArmFeedback& fb) { return fb.goal.trajectory_id == next && fb.goal.state != GoalState::kActive; },
      4000);
  EXPECT_EQ(f.goal.trajectory_id, next);
  EXPECT_EQ(f.goal.state, GoalState::kSucceeded) << f.goal.reason;
  EXPECT_FALSE(f.collision);
  EXPECT_EQ(f.collisions, 1u);

  // A second event with no goal running, and its reset: the first goal's abort must not come back.
  f = rig.pushUntilLatched();
  ASSERT_TRUE(f.collision);
  EXPECT_EQ(f.collisions, 2u);
  rig.hw->plant().setExternalTorque(Eigen::VectorXd::Zero(7));
  rig.loop->run(300);
  ASSERT_TRUE(rig.runtime->sendCollisionReset().ok);
  rig.loop->run(2);
  f = rig.feedback();
  EXPECT_FALSE(f.collision);
  EXPECT_NE(f.goal.state, GoalState::kAborted) << "a stale abort resurfaced: " << f.goal.reason;
  EXPECT_EQ(f.collision_aborted_id, goal) << "the last goal a collision aborted is still the first one";
}

TEST(CollisionCommands, TheContactScaleReachesTheDetectorAndInfinityTurnsItOff) {
  Rig rig(true, CollisionReaction::kStop);
  rig.loop->run(200);
  ASSERT_TRUE(rig.runtime->sendContactScale(kInf).ok);
  ArmFeedback f = rig.pushUntilLatched(500);
  EXPECT_FALSE(f.collision) << "detection was not off at scale inf";
  EXPECT_EQ(f.contact_scale, kInf);
  EXPECT_GT(std::abs(f.external_torque[1]), 5.0) << "the estimate must still be reported with detection off";
  ASSERT_TRUE(rig.runtime->sendContactScale(1.0).ok);
  f = rig.runUntil([](const ArmFeedback& fb) { return fb.collision; }, 10);
  EXPECT_TRUE(f.collision) << "the push still on was not detected once the scale was back to 1";
  EXPECT_EQ(f.contact_scale, 1.0);
}

TEST(CollisionCommands, ReactionIgnoreReportsAndLetsTheGoalRun) {
  Rig rig(true, CollisionReaction::kIgnore);
  std::uint64_t goal = 0;
  ArmFeedback f = rig.pushDuringMove(&goal);
  ASSERT_TRUE(f.collision);
  EXPECT_FALSE(f.collision_reacting);
  EXPECT_EQ(f.collisions, 1u);
  EXPECT_EQ(f.goal.state, GoalState::kActive);
  EXPECT_EQ(f.collision_aborted_id, 0u);
  rig.hw->plant().setExternalTorque(Eigen::VectorXd::Zero(7));
  f = rig.runUntil([](const ArmFeedback& fb) { return fb.goal.state != GoalState::kActive; }, 3000);
  EXPECT_EQ(f.goal.trajectory_id, goal);
  EXPECT_NE(f.goal.state, GoalState::kAborted) << f.goal.reason;
}

TEST(CollisionCommands, WithoutCollisionTakesArmTheRuntimeOnlyReports) {
  Rig rig(true, CollisionReaction::kStop, false);
  std::uint64_t goal = 0;
  ArmFeedback f = rig.pushDuringMove(&goal);
  ASSERT_TRUE(f.collision);
  EXPECT_TRUE(f.collision_reacting) << "the controller's reaction is on regardless";
  EXPECT_EQ(f.goal.state, GoalState::kActive) << "the runtime took the arm";
  EXPECT_EQ(f.mode, FollowerMode::kTrajectory);
  EXPECT_EQ(f.collision_aborted_id, 0u);
}

TEST(CollisionTelemetry, TheCsvCarriesTheExternalTorqueAndTheLatch) {
  Rig rig(true, CollisionReaction::kStop);
  rig.loop->run(200);
  rig.pushUntilLatched();
  const CycleSample& s = rig.loop->lastSample();
  ASSERT_TRUE(s.arms[0].collision);
  EXPECT_EQ(s.arms[0].tau_ext, rig.controller->lastOutput().external_torque);
  std::ostringstream csv;
  writeCsvHeader(csv, rig.loop->armNames(), rig.loop->armDofs());
  writeCsvRow(csv, s);
  std::istringstream in(csv.str());
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  const auto names = fields(header), values = fields(row);
  ASSERT_EQ(names.size(), values.size()) << "header and row disagree";
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_EQ(column("arm.collision"), "1");
  EXPECT_NEAR(std::stod(column("arm.tau_ext.1")), s.arms[0].tau_ext[1], 1e-4 * std::abs(s.arms[0].tau_ext[1]));
  EXPECT_EQ(column("arm.stale"), "0");
}

// Issue 19 item 13 through ArmRuntime's feedback: every trajectory sent ends under its own id. A runs with a
// path tolerance, B waits queued (a future start), a push drives A off its path: A ends aborted, and so does
// B, readable as fb.resultOf(B) (before: B's verdict was only a side field of A's result).
TEST(GoalResults, APathAbortEndsTheQueuedTrajectoryUnderItsOwnId) {
  Rig rig(false);
  rig.loop->run(200);
  JointTrajectory a = rig.move(0.2, 2.0);
  a.path_tolerance = {{rig.runtime->jointNames()[0], 0.02, 0.0}};
  std::uint64_t id_a = 0, id_b = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(a, &id_a).ok);
  rig.loop->run(1);
  JointTrajectory b = rig.move(-0.1, 1.0);
  b.start_time = rig.feedback().t + 3.0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(b, &id_b).ok);
  rig.loop->run(1);
  ArmFeedback f = rig.feedback();
  ASSERT_EQ(f.last_motion_status, CommandStatus::kQueued);
  EXPECT_EQ(f.queued_trajectory_id, id_b);
  EXPECT_EQ(f.resultOf(id_b).state, GoalState::kActive) << "queued";
  EXPECT_EQ(f.resultOf(id_a).state, GoalState::kActive);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  tau[0] = 30.0;
  rig.hw->plant().setExternalTorque(tau);
  f = rig.runUntil([&](const ArmFeedback& fb) { return fb.resultOf(id_a).state != GoalState::kActive; }, 1500);
  ASSERT_EQ(f.resultOf(id_a).state, GoalState::kAborted) << f.resultOf(id_a).reason;
  const GoalResult rb = f.resultOf(id_b);
  EXPECT_EQ(rb.trajectory_id, id_b);
  EXPECT_EQ(rb.state, GoalState::kAborted);
  EXPECT_EQ(rb.fault, GoalFault::kPathPosition);
  EXPECT_NE(std::string(rb.reason).find("before its start"), std::string::npos) << rb.reason;
  EXPECT_EQ(f.queued_trajectory_id, 0u);
  rig.hw->plant().setExternalTorque(Eigen::VectorXd::Zero(7));
  rig.loop->run(4000);  // past B's start: it never runs, its verdict stays
  f = rig.feedback();
  EXPECT_EQ(f.resultOf(id_b).state, GoalState::kAborted);
  EXPECT_NE(f.mode, FollowerMode::kTrajectory);
}

// A collision that takes the arm ends the running and the queued trajectory, both aborted naming the event
// (before: the queued one was discarded by the stop with no verdict of its own).
TEST(GoalResults, ACollisionEndsTheRunningAndTheQueuedTrajectoryUnderTheirIds) {
  Rig rig(true, CollisionReaction::kStop);
  rig.loop->run(200);
  std::uint64_t id_a = 0, id_b = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(0.2, 1.0), &id_a).ok);
  rig.loop->run(1);
  JointTrajectory b = rig.move(-0.1, 1.0);
  b.start_time = rig.feedback().t + 3.0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(b, &id_b).ok);
  rig.loop->run(200);
  ArmFeedback f = rig.pushUntilLatched();
  ASSERT_TRUE(f.collision);
  for (const std::uint64_t id : {id_a, id_b}) {
    const GoalResult r = f.resultOf(id);
    EXPECT_EQ(r.state, GoalState::kAborted) << id << ": " << r.reason;
    EXPECT_EQ(r.fault, GoalFault::kStopped);
    EXPECT_NE(std::string(r.reason).find("collision"), std::string::npos) << r.reason;
  }
  EXPECT_EQ(f.collision_aborted_id, id_a);
}

// Two trajectories sent before the loop's next cycle: the newer one runs, the older one, superseded in the
// channel, ends preempted under its own id (before: it never reached the follower and had no verdict).
TEST(GoalResults, ATrajectorySupersededInItsCycleEndsPreemptedUnderItsOwnId) {
  Rig rig(false);
  rig.loop->run(100);
  std::uint64_t id_a = 0, id_b = 0;
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(0.1, 1.0), &id_a).ok);
  ASSERT_TRUE(rig.runtime->sendTrajectory(rig.move(-0.1, 1.0), &id_b).ok);
  rig.loop->run(1);
  const ArmFeedback f = rig.feedback();
  EXPECT_EQ(f.trajectories_superseded, 1u);
  EXPECT_EQ(f.resultOf(id_b).state, GoalState::kActive);
  const GoalResult a = f.resultOf(id_a);
  EXPECT_EQ(a.state, GoalState::kPreempted);
  EXPECT_NE(std::string(a.reason).find("superseded"), std::string::npos) << a.reason;
}

}  // namespace
}  // namespace compliant
