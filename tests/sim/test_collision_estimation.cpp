// The momentum observer (control/momentum_observer.hpp) on the MuJoCo Frank plant, both arms held at home by
// the CompliantController of config/frank.yaml. Properties, on the ideal (rigid) plant and on the realistic
// one (elastic joints, model mismatch, sensor offsets and drift, latency, jitter), the shipped config on both:
//   - a constant 15 N at the tool: at steady state r matches Jᵀ·F (the controller's model, tool Jacobian) and
//     the tool wrench estimate F̂ matches F, each within 10 % (realistic: the change from the rest residual,
//     which carries the sensor offsets and the gravity mismatch; the raw values are printed);
//   - a constant 15 N on the forearm: r matches the forearm point's Jacobianᵀ·F (a RobotModel chain to the
//     forearm link) within 10 % the same way, joints 5–7 see nothing;
//   - the detector with gen3CollisionDefaults() latches both pushes within 50 ms;
//   - a fast free motion (0.5 Hz, a 0.6 rad swing on every joint of the left arm, 1.2 rad/s) without contact:
//     the residual's band (max |r_i| per joint, max ‖F̂‖) is printed and stays below the default moving
//     thresholds, at rest below the rest ones, and the detector stays quiet; three robots of the realistic
//     plant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "compliant/control/collision_detector.hpp"
#include "compliant/control/compliant_controller.hpp"
#include "compliant/control/momentum_observer.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

constexpr double kGain = 50.0;  // K_O [1/s] on every joint: 20 ms time constant
// The proposed defaults (gen3CollisionDefaults): the band must stay below them.
const CollisionDetectorOptions kDefaults = gen3CollisionDefaults();
const Eigen::VectorXd& kRestJoint = kDefaults.rest.joint;
const Eigen::VectorXd& kMovingJoint = kDefaults.moving.joint;
const double kRestForce = kDefaults.rest.force, kRestTorque = kDefaults.rest.torque;
const double kMovingForce = kDefaults.moving.force, kMovingTorque = kDefaults.moving.torque;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Both arms under their controller, an observer on each, optional forces, the real dt from the plant clock.
struct Rig {
  ControllerSetup setup = loadControllerSetup(test::repoPath("config/frank.yaml"));
  std::unique_ptr<test::FrankPlant> frank;
  std::vector<std::unique_ptr<CompliantController>> controllers;
  std::vector<std::unique_ptr<MomentumObserver>> observers;
  std::vector<KinematicsData> kin;
  CollisionDetector detector{7, gen3CollisionDefaults()};  // on the left arm
  std::vector<JointState> s;
  std::vector<JointTarget> targets;
  std::vector<Eigen::VectorXd> home, u;
  double last_time = 0.0;

  explicit Rig(bool realistic, std::uint32_t draw_seed = 1) {
    PlantOptions po = test::frankPlantOptions();
    if (realistic) applyPlantPreset(po, PlantPreset::kRealistic);
    po.draw_seed = draw_seed;  // which robot (mismatch, offsets, drift rates)
    frank = std::make_unique<test::FrankPlant>(po);
    s = frank->read();
    for (std::size_t i = 0; i < 2; ++i) {
      const ArmSetup& a = setup.arms[i];
      const ControllerOptions& o = a.options;  // the shipped config on either plant: nothing tells it which
      controllers.push_back(std::make_unique<CompliantController>(a.model, o, a.profile(a.initial_profile)));
      MomentumObserverOptions mo;
      mo.gain = Eigen::VectorXd::Constant(7, kGain);
      mo.torque_sensor_sign = o.torque_sensor_sign;
      observers.push_back(std::make_unique<MomentumObserver>(frank->models[i], mo));
      kin.emplace_back(frank->models[i]);
      JointTarget t(7);
      t.q = s[i].q;
      targets.push_back(t);
      home.push_back(s[i].q);
    }
    u.resize(2);
    last_time = frank->plant->time();
  }

  // One cycle: read, observe, control, write, then `force` [N] (world) on `body` at `point_world`, advance.
  void cycle(int body = -1, const Eigen::Vector3d& force = Eigen::Vector3d::Zero(),
             const Eigen::Vector3d& point_world = Eigen::Vector3d::Zero()) {
    MujocoPlant& p = *frank->plant;
    p.read(s);
    const double now = p.time();
    const double dt = now > last_time ? now - last_time : 0.001;
    last_time = now;
    for (std::size_t i = 0; i < 2; ++i) {
      observers[i]->update(s[i], dt);
      kin[i].compute(s[i].q, KinematicsData::kJacobian);
      observers[i]->estimateWrench(kin[i].jacobian());
      u[i] = controllers[i]->update(s[i], targets[i], dt).tau;
    }
    detector.update(now, observers[0]->residual(), observers[0]->wrench(), s[0].dq, targets[0].dq);
    p.write(u);
    p.clearForces();
    if (body >= 0) p.applyForce(body, force, point_world);
    p.advance(0.001);
  }

  // World → the left arm's base frame (the Jacobians' frame).
  Eigen::Vector3d toBase(const Eigen::Vector3d& v) const {
    return frank->models[0].basePoseInRoot().linear().transpose() * v;
  }
};

const Eigen::Vector3d kForce = Eigen::Vector3d(10.0, -5.0, -10.0).normalized() * 15.0;  // [N], world

struct Estimate {
  Eigen::VectorXd r_mean, expected;
  Eigen::VectorXd bias;  // r just before the push: at rest, the model and sensor errors
  Vector6d wrench_mean;
  Vector6d wrench_bias;  // F̂ just before the push
  Eigen::Vector3d force_base;
};

// Settles, then pushes with kForce for 3 s; r and F̂ averaged over the last 0.5 s, Jᵀ·F at the final q.
// tool: at the tool site (gripper body); else on the forearm at a point off its axis.
Estimate push(Rig& rig, bool tool) {
  MujocoPlant& p = *rig.frank->plant;
  const int body = p.bodyId(tool ? "left_robotiq_2f85" : "left_forearm_link");
  const Eigen::Vector3d offset(0.04, -0.12, 0.0);  // on the forearm's surface, halfway to the wrist [m]
  auto point = [&]() -> Eigen::Vector3d {
    if (tool) return p.sitePosition(p.siteId("left_tool"));
    Eigen::Matrix3d R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R(a, b) = p.data()->xmat[9 * body + 3 * a + b];
    return p.bodyPosition(body) + R * offset;
  };
  for (int k = 0; k < 1000; ++k) rig.cycle();
  Estimate e;
  e.bias = rig.observers[0]->residual();
  e.wrench_bias = rig.observers[0]->wrench();
  e.r_mean = Eigen::VectorXd::Zero(7);
  e.wrench_mean.setZero();
  const int n = 3000, avg = 500;
  for (int k = 0; k < n; ++k) {
    rig.cycle(body, kForce, point());
    if (k >= n - avg) {
      e.r_mean += rig.observers[0]->residual() / avg;
      e.wrench_mean += rig.observers[0]->wrench() / avg;
    }
  }
  e.force_base = rig.toBase(kForce);
  const Eigen::VectorXd& q = rig.s[0].q;
  e.expected = Eigen::VectorXd::Zero(7);
  if (tool) {
    KinematicsData kin(rig.frank->models[0]);
    kin.compute(q, KinematicsData::kJacobian);
    e.expected = kin.jacobian().topRows<3>().transpose() * e.force_base;
  } else {
    // The forearm point's Jacobian from a chain to the forearm link (joints 1–4): v_p = v_o + ω × (p − o).
    const RobotModel forearm =
        RobotModel::fromUrdfFile(test::repoPath("models/frank.urdf"), "left_base_link", "left_forearm_link");
    KinematicsData kin(forearm);
    kin.compute(q.head(4), KinematicsData::kJacobian);
    const Eigen::Vector3d lever = kin.tipPose().linear() * offset;
    const Eigen::Matrix<double, 3, Eigen::Dynamic> Jp =
        kin.jacobian().topRows<3>() - skew(lever) * kin.jacobian().bottomRows<3>();
    e.expected.head(4) = Jp.transpose() * e.force_base;
  }
  return e;
}

void checkPushes(bool realistic) {
  const char* plant = realistic ? "realistic" : "ideal";
  for (const bool tool : {true, false}) {
    Rig rig(realistic);
    const Estimate e = push(rig, tool);
    const Eigen::VectorXd& bias = e.bias;
    const double err = (e.r_mean - e.expected).norm() / e.expected.norm();
    const double err_bias = (e.r_mean - bias - e.expected).norm() / e.expected.norm();
    std::printf("[%s, %s] Jᵀ·F   = [", plant, tool ? "tool" : "forearm");
    for (int j = 0; j < 7; ++j) std::printf(" %6.3f", e.expected[j]);
    std::printf(" ] N·m\n[%s, %s] r      = [", plant, tool ? "tool" : "forearm");
    for (int j = 0; j < 7; ++j) std::printf(" %6.3f", e.r_mean[j]);
    std::printf(" ]\n[%s, %s] r at rest before = [", plant, tool ? "tool" : "forearm");
    for (int j = 0; j < 7; ++j) std::printf(" %6.3f", bias[j]);
    std::printf(" ]\n[%s, %s] ‖r − JᵀF‖/‖JᵀF‖ = %.2f %% (%.2f %% with the rest bias removed)\n", plant,
                tool ? "tool" : "forearm", 100 * err, 100 * err_bias);
    const double f_err = (e.wrench_mean.head<3>() - e.force_base).norm() / e.force_base.norm();
    const double f_err_bias =
        (e.wrench_mean.head<3>() - e.wrench_bias.head<3>() - e.force_base).norm() / e.force_base.norm();
    std::printf(
        "[%s, %s] F̂ = (%.2f %.2f %.2f) N (%.2f %.2f %.2f) N·m, F = (%.2f %.2f %.2f) N: %.2f %% off (%.2f %% with the "
        "rest bias removed)\n",
        plant, tool ? "tool" : "forearm", e.wrench_mean[0], e.wrench_mean[1], e.wrench_mean[2], e.wrench_mean[3],
        e.wrench_mean[4], e.wrench_mean[5], e.force_base[0], e.force_base[1], e.force_base[2], 100 * f_err,
        100 * f_err_bias);
    const CollisionEvent& ev = rig.detector.event();
    std::printf("[%s, %s] detector (defaults): %s %d, %.2f > %.2f at %.3f s (push from 1.000 s)\n", plant,
                tool ? "tool" : "forearm", toString(ev.kind), ev.joint, ev.magnitude, ev.threshold, ev.time);
    EXPECT_TRUE(rig.detector.detected());
    EXPECT_GT(ev.time, 0.999);  // not before the push
    EXPECT_LT(ev.time, 1.05);   // within ~2.5 time constants of it
    EXPECT_EQ(rig.frank->plant->warnings(), 0u);
    if (realistic) {
      // Offsets, drift and mismatch are in r whatever the contact: the test holds on the change.
      EXPECT_LT(err_bias, 0.10) << plant << " " << tool;
      if (tool) {
        EXPECT_LT(err, 0.25);
      }
    } else {
      EXPECT_LT(err, 0.10) << plant << " " << tool;
    }
    if (tool) {
      EXPECT_LT(realistic ? f_err_bias : f_err, 0.10) << plant;
      EXPECT_LT(f_err, 0.15) << plant;
      EXPECT_LT(e.wrench_mean.tail<3>().norm(), realistic ? 2.0 : 0.5);  // no torque at the tool point [N·m]
    } else {
      EXPECT_LT(e.r_mean.tail(3).cwiseAbs().maxCoeff(), realistic ? 1.0 : 0.05);  // the wrist feels nothing
    }
  }
}

TEST(CollisionEstimation, ResidualAndWrenchMatchAPushIdealPlant) { checkPushes(false); }
TEST(CollisionEstimation, ResidualAndWrenchMatchAPushRealisticPlant) { checkPushes(true); }

void checkFreeMotion(bool realistic, std::uint32_t draw_seed) {
  char plant[32];
  std::snprintf(plant, sizeof plant, "%s, draw %u", realistic ? "realistic" : "ideal", draw_seed);
  Rig rig(realistic, draw_seed);
  for (int k = 0; k < 500; ++k) rig.cycle();
  const double w = 2.0 * M_PI * 0.5, A = 0.3;  // [rad/s], [rad]
  Eigen::VectorXd band = Eigen::VectorXd::Zero(7), rest_band = band;
  double force_band = 0.0, torque_band = 0.0, fastest = 0.0, rest_force = 0.0, rest_torque = 0.0;
  for (int k = 0; k < 500; ++k) {  // at rest first
    rig.cycle();
    rest_band = rest_band.cwiseMax(rig.observers[0]->residual().cwiseAbs());
    rest_force = std::max(rest_force, rig.observers[0]->wrench().head<3>().norm());
    rest_torque = std::max(rest_torque, rig.observers[0]->wrench().tail<3>().norm());
  }
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 0.001;
    // q* = home ± A·(1 − cos ωt): starts at rest, swings 2A = 0.6 rad and back, 0.94 rad/s peak on every joint.
    JointTarget& tg = rig.targets[0];
    for (int j = 0; j < 7; ++j) {
      const double dir = rig.home[0][j] > 0.0 ? -1.0 : 1.0;  // away from the nearer limit (J4 is 0.36 rad off)
      tg.q[j] = rig.home[0][j] + dir * A * (1.0 - std::cos(w * t));
      tg.dq[j] = dir * A * w * std::sin(w * t);
      tg.ddq[j] = dir * A * w * w * std::cos(w * t);
    }
    rig.cycle();
    if (k < 20) continue;  // the first 20 ms: the controller's step in q̈* (cos starts at 1)
    band = band.cwiseMax(rig.observers[0]->residual().cwiseAbs());
    force_band = std::max(force_band, rig.observers[0]->wrench().head<3>().norm());
    torque_band = std::max(torque_band, rig.observers[0]->wrench().tail<3>().norm());
    fastest = std::max(fastest, rig.s[0].dq.cwiseAbs().maxCoeff());
  }
  std::printf("[%s] free motion (0.5 Hz, 0.3 rad, max |q̇| %.2f rad/s): max |r_i| = [", plant, fastest);
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", band[j]);
  std::printf(" ] N·m; max ‖F̂‖ %.2f N, %.2f N·m\n[%s] at rest: max |r_i| = [", force_band, torque_band, plant);
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", rest_band[j]);
  std::printf(" ] N·m; max ‖F̂‖ %.2f N, %.2f N·m\n", rest_force, rest_torque);
  for (int j = 0; j < 7; ++j) EXPECT_LT(rest_band[j], kRestJoint[j]) << plant << " joint " << j;
  EXPECT_LT(rest_force, kRestForce) << plant;
  EXPECT_LT(rest_torque, kRestTorque) << plant;
  EXPECT_FALSE(rig.detector.detected()) << plant << " " << toString(rig.detector.event().kind) << " "
                                        << rig.detector.event().joint;
  EXPECT_GT(fastest, 0.7);
  EXPECT_EQ(rig.frank->plant->warnings(), 0u);
  for (int j = 0; j < 7; ++j) EXPECT_LT(band[j], kMovingJoint[j]) << plant << " joint " << j;
  EXPECT_LT(force_band, kMovingForce) << plant;
  EXPECT_LT(torque_band, kMovingTorque) << plant;
}

TEST(CollisionEstimation, FreeMotionStaysInsideTheMovingThresholdsIdealPlant) { checkFreeMotion(false, 1); }
// Three robots of the realistic plant: each its own mismatch and sensor offsets.
TEST(CollisionEstimation, FreeMotionStaysInsideTheMovingThresholdsRealisticPlant) {
  for (const std::uint32_t draw : {1u, 2u, 3u}) checkFreeMotion(true, draw);
}

}  // namespace
}  // namespace compliant
