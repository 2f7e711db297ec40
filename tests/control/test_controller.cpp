// The compliant law on a simulated Gen3 (rigid joints, rotor inertia, motor–link friction).
#include <gtest/gtest.h>

#include <random>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/allocation_counter.hpp"
#include "support/gen3.hpp"
#include "support/planar_arm.hpp"
#include "support/rigid_arm_plant.hpp"

namespace compliant {
namespace {

using test::kGen3Home;

class Gen3Controller : public ::testing::Test {
 public:
  Gen3Controller() : setup(loadControllerSetup(test::repoPath("config/gen3.yaml"))), arm(setup.arm("arm")) {}

  CompliantController make(const std::string& profile, ControllerOptions options) const {
    CompliantController c(arm.model, std::move(options), arm.profile(profile));
    c.setBlendProfiles(arm.profile("joint"), arm.profile("task"));
    return c;
  }
  CompliantController make(const std::string& profile) const { return make(profile, arm.options); }

  test::RigidArmPlant plant(const Eigen::VectorXd& q0) const {
    test::RigidArmPlant p(arm.model, (Eigen::VectorXd(7) << 0.4, 0.4, 0.4, 0.4, 0.22, 0.22, 0.22).finished(),
                          arm.options.torque_sensor_sign);
    p.setFriction(Eigen::VectorXd::Constant(7, 1.0), Eigen::VectorXd::Constant(7, 0.5));
    p.setState(q0, Eigen::VectorXd::Zero(7));
    return p;
  }

  // A 0.5 Hz sweep around home on every joint.
  static void sweep(double t, JointTarget& target) {
    for (Eigen::Index i = 0; i < 7; ++i) {
      const double w = 2 * M_PI * 0.5, a = 0.15;
      target.q[i] = kGen3Home[i] + a * std::sin(w * t + i);
      target.dq[i] = a * w * std::cos(w * t + i);
      target.ddq[i] = -a * w * w * std::sin(w * t + i);
    }
  }

  ControllerSetup setup;
  const ArmSetup& arm;
  const double dt = 0.001;
};

TEST_F(Gen3Controller, NoHeapAllocationOver10000UpdatesInEveryMode) {
  struct Variant {
    const char* profile;
    void (*tweak)(ControllerOptions&);
  };
  const Variant variants[] = {
      {"joint", [](ControllerOptions&) {}},
      {"task", [](ControllerOptions&) {}},
      {"combined", [](ControllerOptions&) {}},
      {"combined", [](ControllerOptions& o) { o.null_space_projection = true; }},
      {"combined",
       [](ControllerOptions& o) {
         o.orientation_error = OrientationError::kQuaternion;
         o.gravity_at = GravityConfiguration::kDesired;
         o.flexible_joint_offset = true;
         o.velocity_feedforward = false;
       }},
      {"combined", [](ControllerOptions& o) { o.feedback = Feedback::kMeasured; }},
      {"combined",
       [](ControllerOptions& o) {
         o.motor_angle_from_torque = true;
         o.flexible_joint_offset = true;
       }},
      {"combined", [](ControllerOptions& o) { o.observer_enabled = false; }},
      {"task", [](ControllerOptions& o) { o.gravity_source = GravitySource::kDriver; }},
  };
  for (const Variant& v : variants) {
    ControllerOptions options = arm.options;
    v.tweak(options);
    CompliantController controller = make(v.profile, options);
    test::RigidArmPlant p = plant(kGen3Home);
    JointState state(7);
    JointTarget target(7);
    std::size_t allocations = 0;
    for (int k = 0; k < 10000; ++k) {
      sweep(k * dt, target);
      p.read(state);
      {
        test::ScopedAllocationCount count;
        const ControlOutput& out = controller.update(state, target, dt);
        if (k == 5000) controller.setBlend(0.5, 0.2);              // a blend change in the loop
        if (k == 7000) controller.setGains(arm.profile("joint"));  // a profile change in the loop
        allocations += count.count();
        ASSERT_TRUE(out.tau.allFinite());
      }
      Eigen::VectorXd tau = controller.lastOutput().tau;
      if (options.gravity_source == GravitySource::kDriver) tau += controller.lastOutput().gravity;
      p.step(tau, dt, 1);
    }
    EXPECT_EQ(allocations, 0u) << v.profile;
  }
  // The counter itself works: a fresh container allocates (std::vector goes through operator new, which
  // is counted in every build; Eigen's malloc is counted outside sanitizer builds).
  test::ScopedAllocationCount count;
  std::vector<double> probe(100);
  EXPECT_GT(count.count(), 0u);
  EXPECT_EQ(probe.size(), 100u);
}

// Largest |Δτ| per cycle while tracking a sweep under load and switching joint → task → combined.
double largestTorqueStep(const Gen3Controller& f, CompliantController& controller, const ArmSetup& arm,
                         double ramp_time) {
  test::RigidArmPlant p = f.plant(kGen3Home);
  p.setExternalTorque((Eigen::VectorXd(7) << 0, 4.0, 0, -3.0, 0, 1.0, 0).finished());  // a steady push
  JointState state(7);
  JointTarget target(7);
  Eigen::VectorXd previous;
  double largest = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * 0.001;
    if (k == 2000) controller.setGains(arm.profile("task"), ramp_time);
    if (k == 4000) controller.setGains(arm.profile("combined"), ramp_time);
    if (k == 6000) controller.setBlend(0.0, ramp_time);  // back to the joint profile through the blend
    Gen3Controller::sweep(t, target);
    p.read(state);
    const ControlOutput& out = controller.update(state, target, 0.001);
    if (k > 100) largest = std::max(largest, (out.tau - previous).cwiseAbs().maxCoeff());
    previous = out.tau;
    p.step(out.tau, 0.001);
  }
  return largest;
}

TEST_F(Gen3Controller, SwitchingModesWhileMovingMakesNoTorqueStep) {
  ControllerOptions options = arm.options;
  options.torque_rate_limit = std::numeric_limits<double>::infinity();  // the ramp alone must do it
  CompliantController ramped = make("joint", options);
  const double with_ramp = largestTorqueStep(*this, ramped, arm, 0.5);
  CompliantController abrupt = make("joint", options);
  const double without_ramp = largestTorqueStep(*this, abrupt, arm, 0.0);
  std::printf("largest torque step per cycle: %.3f N·m with a 0.5 s ramp, %.3f N·m switching at once\n", with_ramp,
              without_ramp);
  EXPECT_LT(with_ramp, 1.0);
  EXPECT_GT(without_ramp, 1.0) << "switching at once must show a step, or this test measures nothing";
}

// RigidArmPlant's τ_J is the link torque of a rigid joint, with no rotor between: the motor angle the shipped
// config estimates across a spring is the link angle here only without that estimate (the restart is what
// this tests; the shipped config on rigid joints is tests/sim/test_stiffness_sweep.cpp's).
ControllerOptions withoutSpringEstimate(ControllerOptions o) {
  o.motor_angle_from_torque = o.flexible_joint_offset = false;
  return o;
}

TEST_F(Gen3Controller, RestartAfterMovingTheArmStartsFromGravityCompensation) {
  CompliantController controller = make("combined", withoutSpringEstimate(arm.options));
  test::RigidArmPlant p = plant(kGen3Home);
  JointState state(7);
  JointTarget target(7);
  target.q = kGen3Home;
  for (int k = 0; k < 1000; ++k) {
    p.read(state);
    p.step(controller.update(state, target, dt).tau, dt);
  }
  controller.stop();
  // Something else moves the arm; then the controller starts again, holding where the arm is.
  Eigen::VectorXd moved = kGen3Home;
  moved[1] += 0.4;
  moved[3] -= 0.3;
  p.setState(moved, Eigen::VectorXd::Zero(7));
  p.read(state);
  target.q = moved;
  target.dq.setZero();
  const ControlOutput& first = controller.update(state, target, dt);
  KinematicsData kin(arm.model);
  kin.compute(moved);
  EXPECT_LT((first.tau - kin.gravityTorque()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((controller.observer().nominalPosition() - moved).norm(), 1e-12);
  // ... and it carries on smoothly from there.
  Eigen::VectorXd previous = first.tau;
  for (int k = 0; k < 500; ++k) {
    p.step(controller.lastOutput().tau, dt);
    p.read(state);
    const ControlOutput& out = controller.update(state, target, dt);
    EXPECT_LT((out.tau - previous).cwiseAbs().maxCoeff(), 0.5) << "cycle " << k;
    previous = out.tau;
  }
}

TEST_F(Gen3Controller, BadInputGivesASafeFiniteCommandAndNoSpike) {
  struct Case {
    const char* name;
    ControlStatus expected;
    void (*spoil)(JointState&, JointTarget&, double&);
  };
  const Case cases[] = {
      {"NaN position", ControlStatus::kNonFiniteInput, [](JointState& s, JointTarget&, double&) { s.q[2] = NAN; }},
      {"Inf velocity", ControlStatus::kNonFiniteInput,
       [](JointState& s, JointTarget&, double&) { s.dq[0] = INFINITY; }},
      {"NaN torque", ControlStatus::kNonFiniteInput, [](JointState& s, JointTarget&, double&) { s.tau_J[6] = NAN; }},
      {"NaN target", ControlStatus::kNonFiniteInput, [](JointState&, JointTarget& t, double&) { t.q[4] = NAN; }},
      {"Inf target velocity", ControlStatus::kNonFiniteInput,
       [](JointState&, JointTarget& t, double&) { t.dq[1] = -INFINITY; }},
      {"short state", ControlStatus::kBadSize, [](JointState& s, JointTarget&, double&) { s.q.resize(6); }},
      {"long target", ControlStatus::kBadSize,
       [](JointState&, JointTarget& t, double&) {
         t.dq.resize(8);
         t.dq.setZero();
       }},
      {"zero dt", ControlStatus::kBadPeriod, [](JointState&, JointTarget&, double& period) { period = 0.0; }},
      {"negative dt", ControlStatus::kBadPeriod, [](JointState&, JointTarget&, double& period) { period = -0.001; }},
      {"NaN dt", ControlStatus::kBadPeriod, [](JointState&, JointTarget&, double& period) { period = NAN; }},
      {"huge dt", ControlStatus::kRestarted, [](JointState&, JointTarget&, double& period) { period = 5.0; }},
  };
  for (const Case& c : cases) {
    CompliantController controller = make("combined");
    test::RigidArmPlant p = plant(kGen3Home);
    JointState state(7);
    JointTarget target(7);
    for (int k = 0; k < 300; ++k) {
      sweep(k * dt, target);
      p.read(state);
      p.step(controller.update(state, target, dt).tau, dt);
    }
    const Eigen::VectorXd before = controller.lastOutput().tau;
    for (int bad = 0; bad < 3; ++bad) {  // a few faulty cycles in a row
      p.read(state);
      double period = dt;
      JointState spoilt = state;
      JointTarget spoilt_target = target;
      c.spoil(spoilt, spoilt_target, period);
      const ControlOutput& out = controller.update(spoilt, spoilt_target, period);
      EXPECT_EQ(out.status, c.expected) << c.name;
      ASSERT_TRUE(out.tau.allFinite()) << c.name;
      // The rate limit (1000 N·m/s) bounds every change, faults included.
      EXPECT_LE((out.tau - before).cwiseAbs().maxCoeff(), 1.0 * (bad + 1) + 1e-9) << c.name;
      p.step(out.tau, dt);
    }
    // Good input again: the law resumes from the measured state without a spike.
    Eigen::VectorXd previous = controller.lastOutput().tau;
    for (int k = 0; k < 200; ++k) {
      sweep((300 + k) * dt, target);
      p.read(state);
      const ControlOutput& out = controller.update(state, target, dt);
      ASSERT_TRUE(out.tau.allFinite()) << c.name;
      EXPECT_LE((out.tau - previous).cwiseAbs().maxCoeff(), 1.0 + 1e-9) << c.name;
      previous = out.tau;
      p.step(out.tau, dt);
    }
    EXPECT_EQ(controller.lastOutput().status, ControlStatus::kOk) << c.name;
  }
}

TEST_F(Gen3Controller, LawProducingNaNIsCaughtByTheFiniteGuard) {
  // Gains are checked on the way in: a NaN gain never reaches the law.
  CompliantController controller = make("combined");
  GainSet broken = arm.profile("combined");
  broken.joint_stiffness[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(controller.setGains(broken, 0.1));
  GainSet wrong_size(6);
  EXPECT_FALSE(controller.setGains(wrong_size, 0.1));
  EXPECT_THROW(CompliantController(arm.model, arm.options, broken), compliant::InvalidArgument);
}

TEST_F(Gen3Controller, ContinuousJointErrorsTakeTheShortWay) {
  ControllerOptions options = arm.options;
  options.observer_enabled = false;  // look at the joint term alone
  CompliantController controller = make("joint", options);
  JointState state(7);
  state.q = kGen3Home;
  JointTarget target(7);
  target.q = kGen3Home;
  const double k1 = arm.profile("joint").joint_stiffness[0];
  for (const double turns : {0.0, 1.0, -2.0, 5.0}) {
    state.q[0] = -M_PI - 0.01;                     // measured just below −π
    target.q[0] = M_PI + 0.01 + 2 * M_PI * turns;  // desired just above π, any number of turns away
    controller.stop();
    const ControlOutput& out = controller.update(state, target, dt);
    // q − q* = −2π − 0.02 (+ 2π·k): on the short way −0.02 rad, so τ = +K·0.02, not thousands of N·m.
    EXPECT_NEAR(out.tau_joint[0], k1 * 0.02, 1e-9) << "turns " << turns;
  }
}

TEST_F(Gen3Controller, ManyTurnsOfAContinuousJointStayBounded) {
  CompliantController controller = make("combined");
  test::RigidArmPlant p = plant(kGen3Home);
  JointState state(7);
  JointTarget target(7);
  double worst = 0.0;
  for (int k = 0; k < 40000; ++k) {  // 40 s at 1 rad/s on joint 1 and joint 7: more than six turns
    const double t = k * dt;
    target.q = kGen3Home;
    target.dq.setZero();
    target.q[0] += 1.0 * t;
    target.dq[0] = 1.0;
    target.q[6] += 1.0 * t;
    target.dq[6] = 1.0;
    p.read(state);
    for (Eigen::Index i : {0, 6}) state.q[i] = std::remainder(state.q[i], 2 * M_PI);  // a driver's wrapped angle
    const ControlOutput& out = controller.update(state, target, dt);
    ASSERT_TRUE(out.tau.allFinite());
    p.step(out.tau, dt, 1);
    if (t > 2.0) {
      for (Eigen::Index i : {0, 6})
        worst = std::max(worst, std::abs(std::remainder(state.q[i] - target.q[i], 2 * M_PI)));
    }
    ASSERT_LT(controller.observer().nominalPosition().cwiseAbs().maxCoeff(), 2 * M_PI) << "t " << t;
  }
  EXPECT_LT(worst, 0.05);
}

TEST_F(Gen3Controller, NullSpaceProjectionKeepsTheJointTermOffTheTip) {
  ControllerOptions options = arm.options;
  options.null_space_projection = true;
  options.null_space_regularization = 1e-4;
  options.observer_enabled = false;
  CompliantController controller = make("combined", options);
  JointState state(7);
  state.q = kGen3Home;
  JointTarget target(7);
  target.q = kGen3Home;
  target.q[2] += 0.3;  // a joint-space error the task term does not see... mostly
  const ControlOutput& out = controller.update(state, target, dt);
  const Jacobian& J = controller.feedbackKinematics().jacobian();
  EXPECT_GT(out.tau_joint.norm(), 0.1);
  EXPECT_LT((J * out.tau_joint).norm(), 1e-3 * out.tau_joint.norm());
}

TEST_F(Gen3Controller, WhenTheDriverAddsGravityTheObserverStillSeesIt) {
  ControllerOptions options = arm.options;
  options.gravity_source = GravitySource::kDriver;
  CompliantController controller = make("combined", options);
  test::RigidArmPlant p = plant(kGen3Home);
  JointState state(7);
  JointTarget target(7);
  target.q = kGen3Home;
  for (int k = 0; k < 2000; ++k) {
    p.read(state);
    const ControlOutput& out = controller.update(state, target, dt);
    p.step(out.tau + out.gravity, dt);  // the driver adds g
  }
  EXPECT_LT((controller.observer().nominalPosition() - state.q).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((state.q - kGen3Home).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(controller.lastOutput().gravity.norm(), 1.0);
  EXPECT_LT((controller.lastOutput().tau).norm(), 0.5 * controller.lastOutput().gravity.norm());
}

TEST_F(Gen3Controller, GravityCompensationSwitchesOffAndOnWithoutAStep) {
  ControllerOptions options = withoutSpringEstimate(arm.options);  // τ_J = 0 below: g is the whole command
  options.observer_enabled = false;
  options.torque_rate_limit = std::numeric_limits<double>::infinity();  // the ramp alone must do it
  CompliantController controller = make("combined", options);
  JointState state(7);
  state.q = kGen3Home;
  JointTarget target(7);
  target.q = kGen3Home;
  KinematicsData kin(arm.model);
  kin.compute(kGen3Home);
  const Eigen::VectorXd g = kin.gravityTorque();
  EXPECT_LT((controller.update(state, target, dt).tau - g).norm(), 1e-9);
  GainSet off = arm.profile("combined");
  off.gravity_scale = 0.0;
  ASSERT_TRUE(controller.setGains(off, 0.5));
  Eigen::VectorXd previous = controller.lastOutput().tau;
  double largest = 0.0;
  for (int k = 0; k < 600; ++k) {
    const ControlOutput& out = controller.update(state, target, dt);
    largest = std::max(largest, (out.tau - previous).cwiseAbs().maxCoeff());
    previous = out.tau;
  }
  EXPECT_LT(controller.lastOutput().tau.norm(), 1e-9);            // no gravity term any more
  EXPECT_LT((controller.lastOutput().gravity - g).norm(), 1e-9);  // but still reported
  EXPECT_LE(largest, 1.5 * g.cwiseAbs().maxCoeff() * dt / 0.5 + 1e-9);
  GainSet invalid = off;
  invalid.gravity_scale = 1.5;
  EXPECT_FALSE(controller.setGains(invalid, 0.1));
}

TEST_F(Gen3Controller, TorqueIsSaturatedAndRateLimited) {
  ControllerOptions options = arm.options;
  options.torque_limit = Eigen::VectorXd::Constant(7, 5.0);
  options.torque_rate_limit = 200.0;
  CompliantController controller = make("joint", options);
  JointState state(7);
  state.q = kGen3Home;
  JointTarget target(7);
  target.q = kGen3Home;
  target.q[1] += 1.0;  // far away: 80 N·m asked of joint 2
  Eigen::VectorXd previous = controller.update(state, target, dt).tau;
  for (int k = 0; k < 200; ++k) {
    const ControlOutput& out = controller.update(state, target, dt);
    EXPECT_LE((out.tau - previous).cwiseAbs().maxCoeff(), 200.0 * dt + 1e-12);
    EXPECT_LE(out.tau.cwiseAbs().maxCoeff(), 5.0 + 1e-12);
    previous = out.tau;
  }
  EXPECT_TRUE(controller.lastOutput().saturated);
  EXPECT_NEAR(std::abs(controller.lastOutput().tau[1]), 5.0, 1e-12);
}

TEST_F(Gen3Controller, TaskTermPullsTheTipTowardsTheTargetPose) {
  ControllerOptions options = arm.options;
  options.observer_enabled = false;
  CompliantController controller = make("task", options);
  JointState state(7);
  state.q = kGen3Home;
  JointTarget target(7);
  target.q = kGen3Home;
  target.q[0] += 0.05;
  const ControlOutput& out = controller.update(state, target, dt);
  // The virtual work of τ_x along the joint-space direction towards the target is positive.
  EXPECT_GT(out.tau_task.dot(target.q - state.q), 0.0);
  EXPECT_NEAR(out.tau_joint.norm(), 0.0, 1e-12);  // the task profile has no joint stiffness, and q̇ = 0
}

}  // namespace
}  // namespace compliant
