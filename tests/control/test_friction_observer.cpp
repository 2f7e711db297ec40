// The friction observer against a 1-DoF joint with stick–slip friction between motor and link, and the
// pieces it is made of.
#include <gtest/gtest.h>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/control/sliding_window_integral.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

// One rigid joint about y carrying m at l (gravity load), rotor inertia B, Coulomb friction with sticking
// and viscous friction between motor and link; τ_J is the link-side torque a sensor would read.
class StickSlipJoint {
 public:
  double B = 0.4, m = 1.0, l = 0.3, coulomb = 3.0, viscous = 2.4, g = 9.81;
  double q = 0.0, v = 0.0, tau_J = 0.0;

  void step(double tau_m, double period, int substeps = 10) {
    const double h = period / substeps, inertia = B + m * l * l;
    for (int s = 0; s < substeps; ++s) {
      const double load = m * g * l * std::cos(q);  // gravity's generalised force on the joint
      const double drive = tau_m + load;
      double friction, acc;
      if (v == 0.0 && std::abs(drive) <= coulomb) {
        friction = drive;  // stuck: static friction holds whatever drives it
        acc = 0.0;
      } else {
        const double direction = v != 0.0 ? (v > 0 ? 1.0 : -1.0) : (drive > 0 ? 1.0 : -1.0);
        friction = coulomb * direction + viscous * v;
        acc = (drive - friction) / inertia;
        const double v_next = v + h * acc;
        if (v != 0.0 && v_next * v < 0.0) {  // crossing zero velocity: stick for now
          acc = -v / h;
        }
      }
      tau_J = tau_m - friction - B * acc;
      v += h * acc;
      if (std::abs(v) < 1e-12) v = 0.0;
      q += h * v;
    }
  }
};

ControllerOptions oneJointOptions(bool observer) {
  ControllerOptions o;
  o.rotor_inertia = Eigen::VectorXd::Constant(1, 0.3);  // the nominal model is off by 25 %, as on a robot
  o.observer_enabled = observer;
  o.torque_limit = Eigen::VectorXd::Constant(1, 50.0);
  return o;
}

GainSet oneJointGains(double integral) {
  GainSet g(1);
  g.joint_stiffness[0] = 30.0;
  g.joint_damping[0] = 3.0;
  g.observer_gain[0] = 75.0;
  g.observer_proportional[0] = 20.0;
  g.observer_integral[0] = integral;
  return g;
}

// Holds a target 0.3 rad away for 4 s; returns the final |q − q*|.
double steadyStateError(bool observer, double integral) {
  const RobotModel model = RobotModel::fromUrdfString(test::planarTwoLinkUrdf(0.3, 0.0, 1.0, 0.0), "base", "link1");
  CompliantController controller(model, oneJointOptions(observer), oneJointGains(integral));
  StickSlipJoint plant;
  JointState state(1);
  JointTarget target(1);
  target.q[0] = 0.3;
  const double dt = 0.001;
  for (int k = 0; k < 4000; ++k) {
    state.q[0] = plant.q;
    state.dq[0] = plant.v;
    state.tau_J[0] = plant.tau_J;
    const ControlOutput& out = controller.update(state, target, dt);
    EXPECT_EQ(out.status, ControlStatus::kOk);
    plant.step(out.tau[0], dt);
  }
  return std::abs(plant.q - target.q[0]);
}

TEST(FrictionObserver, CutsTheSteadyStateErrorOfStickingFrictionTenfold) {
  const double off = steadyStateError(false, 0.0);
  const double pd = steadyStateError(true, 0.0);
  const double pid = steadyStateError(true, 60.0);
  RecordProperty("error_off_rad", std::to_string(off));
  RecordProperty("error_pd_rad", std::to_string(pd));
  RecordProperty("error_pid_rad", std::to_string(pid));
  std::printf("steady-state error: off %.5f rad, PD %.5f rad, PID %.6f rad\n", off, pd, pid);
  EXPECT_GT(off, 0.01) << "the plant's friction must matter, or the test proves nothing";
  EXPECT_LT(pd, off);
  EXPECT_LT(pid * 10.0, off);
}

TEST(SlidingWindowIntegral, IsATimeIntegralOverTheWindow) {
  SlidingWindowIntegral integral(2, 0.5, 0.001);
  const Eigen::Vector2d e(1.0, -2.0);
  for (int k = 0; k < 200; ++k) integral.push(e, 0.001);  // 0.2 s
  EXPECT_NEAR(integral.value()[0], 0.2, 1e-9);
  EXPECT_NEAR(integral.value()[1], -0.4, 1e-9);
  for (int k = 0; k < 2000; ++k) integral.push(e, 0.001);  // long past the window
  EXPECT_NEAR(integral.value()[0], 0.5, 1e-9);
  EXPECT_NEAR(integral.span(), 0.5, 1e-9);
  // Uneven periods: the same physical time gives the same integral.
  SlidingWindowIntegral uneven(1, 0.5, 0.001);
  for (int k = 0; k < 100; ++k) uneven.push(Eigen::VectorXd::Ones(1), k % 2 ? 0.0015 : 0.0005);
  EXPECT_NEAR(uneven.value()[0], 0.1, 1e-9);
  integral.reset();
  EXPECT_EQ(integral.value().norm(), 0.0);
}

TEST(FrictionObserver, ResetLeavesNoErrorAndContinuousJointsStayOnTheMeasuredBranch) {
  FrictionObserver observer(Eigen::Vector2d(0.3, 0.3), {true, false}, 1.0, 0.01, 0.001);
  GainSet g(2);
  g.observer_gain.setConstant(75);
  g.observer_proportional.setConstant(20);
  const Eigen::Vector2d q(3.1, 0.5), dq(0.2, -0.1);
  observer.reset(q, dq);
  observer.update(q, dq, g, 0.001);
  EXPECT_NEAR(observer.compensation().norm(), 0.0, 1e-12);
  // The measured angle of the continuous joint wraps from just below π to just above −π.
  const Eigen::Vector2d wrapped(3.1 + 0.1 - 2 * M_PI, 0.5);
  observer.update(wrapped, dq, g, 0.001);
  EXPECT_NEAR(observer.nominalPosition()[0] - wrapped[0], 3.1 - 3.2, 1e-9);
  EXPECT_LT(std::abs(observer.compensation()[0]), 0.3 * 75 * 20 * 0.11);
}

// The nominal motor alone under a soft spring (K = 3 N·m/rad, D = 1.8 N·m·s/rad: the combined profile's
// softest joint directions) with the real motor stuck at 0, while the torque sensor drifts at 0.004 N·m/s (2σ
// of the realistic plant) for 60 s and then, optionally, a 1 N·m push acts for 2 s. Returns θn at the end of
// the drift and after the push [rad].
Eigen::Vector2d nominalUnderDrift(bool rest_hold, bool push) {
  FrictionObserver observer(Eigen::VectorXd::Constant(1, 0.3), {false}, 0.5, 0.005, 0.001, rest_hold);
  GainSet g(1);
  g.observer_gain.setConstant(75);
  g.observer_proportional.setConstant(20);
  g.observer_integral.setConstant(60);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  observer.reset(zero, zero);
  const double dt = 0.001, K = 3.0, D = 1.8, rate = 0.004;
  Eigen::Vector2d out(0.0, 0.0);
  for (int k = 1; k <= 64000; ++k) {
    const double t = k * dt, push_torque = push && t > 60.0 && t <= 62.0 ? 1.0 : 0.0;
    const Eigen::VectorXd u =
        Eigen::VectorXd::Constant(1, -K * observer.nominalPosition()[0] - D * observer.nominalVelocity()[0]);
    const Eigen::VectorXd tau_link = Eigen::VectorXd::Constant(1, rate * std::min(t, 60.0) - push_torque);
    observer.integrate(u, tau_link, dt);
    observer.update(zero, zero, g, dt);
    if (k == 60000) out[0] = observer.nominalPosition()[0];
    if (k == 62000) out[1] = observer.nominalPosition()[0];
  }
  return out;
}

TEST(FrictionObserver, RestHoldKeepsTheNominalMotorFromFollowingSensorDriftButYieldsToAPush) {
  const Eigen::Vector2d free = nominalUnderDrift(false, true), held = nominalUnderDrift(true, true);
  std::printf(
      "θn after 60 s of 0.004 N·m/s drift: %.2f mrad free, %.3f mrad held; after a 1 N·m push for 2 s: "
      "%.1f / %.1f mrad\n",
      1e3 * free[0], 1e3 * held[0], 1e3 * free[1], 1e3 * held[1]);
  EXPECT_LT(free[0], -0.05) << "the drift must move the free nominal (0.24 N·m / 3 N·m/rad), or this proves nothing";
  EXPECT_LT(std::abs(held[0]), 1e-3);
  // The push (1 N·m / 3 N·m/rad ≈ 0.33 rad at steady state) moves the held nominal as far as the free one.
  EXPECT_GT(held[1] - held[0], 0.9 * (free[1] - free[0]));
  EXPECT_LT(held[1] - held[0], 1.1 * (free[1] - free[0]));
}

}  // namespace
}  // namespace compliant
