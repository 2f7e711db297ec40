// The flexible-joint plant (models/frank_flexible.xml, PlantOptions::flexible_joints): a rotor hinge per
// joint coupled to the link hinge by a spring tendon. Properties:
//   - it loads as flexible, with the motors on the rotors and the links' names and kinematics unchanged;
//   - the torque sensor reads the spring, cross-checked against MuJoCo's own tendon length and the passive
//     force the spring puts on the link;
//   - at rest under gravity (from an unloaded spring, motors at g(q)), θ − q settles to K_s⁻¹·g(q);
//   - the compliant controller of config/frank.yaml, with options.flexible_joint_offset on, holds both arms
//     still on the flexible plant.
#include <gtest/gtest.h>

#include <memory>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

using test::FrankPlant;

PlantOptions flexibleOptions() {
  PlantOptions po = test::frankPlantOptions();
  po.flexible_joints = true;  // → models/frank_flexible.xml
  return po;
}

TEST(PlantFlexible, LoadsWithRotorsSpringsAndMotorsOnTheRotors) {
  EXPECT_EQ(plantModelPath(flexibleOptions()), test::repoPath("models/frank_flexible.xml"));
  const FrankPlant f(flexibleOptions());
  const MujocoPlant& p = *f.plant;
  ASSERT_TRUE(p.flexible());
  const mjModel* m = p.model();
  EXPECT_EQ(m->nv, 28);
  EXPECT_EQ(m->nu, 14);
  EXPECT_EQ(m->ntendon, 14);
  for (std::size_t i = 0; i < 2; ++i) {
    const PlantArm& a = p.arm(i);
    ASSERT_EQ(a.rotor_joint_id.size(), 7u);
    for (std::size_t j = 0; j < 7; ++j) {
      EXPECT_EQ(m->actuator_trnid[2 * a.actuator_id[j]], a.rotor_joint_id[j]);
      EXPECT_NE(a.motor_dof_adr[j], a.dof_adr[j]);
      EXPECT_DOUBLE_EQ(m->dof_armature[a.dof_adr[j]], 0.0);  // the link hinge carries no rotor inertia
      EXPECT_DOUBLE_EQ(a.armature[j], j < 4 ? 0.40 : 0.22);  // the rotor does
      EXPECT_DOUBLE_EQ(a.stiffness[j], j < 4 ? 4000.0 : 3500.0);
    }
  }
  // Rigid is still the default, and asking for flexible on a rigid MJCF is an error naming the key.
  PlantOptions rigid_as_flexible = flexibleOptions();
  rigid_as_flexible.flexible_model_path = test::repoPath("models/frank.xml");
  try {
    const FrankPlant bad(rigid_as_flexible);
    FAIL() << "expected a SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.flexible_joints"), std::string::npos) << e.what();
  }
}

TEST(PlantFlexible, KinematicsAndGravityOfTheLinksMatchTheUrdf) {
  const FrankPlant f(flexibleOptions());
  const MujocoPlant& p = *f.plant;
  for (std::size_t i = 0; i < 2; ++i) {
    const std::vector<JointState> s = f.read();
    KinematicsData kin(f.models[i]);
    kin.compute(s[i].q);
    const Eigen::Isometry3d tool = f.models[i].basePoseInRoot() * kin.tipPose();
    const int site = p.siteId(i == 0 ? "left_tool" : "right_tool");
    EXPECT_LT((tool.translation() - p.sitePosition(site)).norm(), 1e-9);
    for (int j = 0; j < 7; ++j) {
      // The massless rotor bodies (1e-9 kg) change gravity by < 1e-7 N·m.
      EXPECT_NEAR(kin.gravityTorque()[j], p.data()->qfrc_bias[p.arm(i).dof_adr[j]], 1e-6) << i << " " << j;
      // reset() pre-loads the springs: the sensor carries gravity from the first cycle on.
      EXPECT_NEAR(-s[i].tau_J[j], kin.gravityTorque()[j], 1e-6);
    }
  }
}

TEST(PlantFlexible, SensorReadsTheSpringTorque) {
  const FrankPlant f(flexibleOptions());
  MujocoPlant& p = *f.plant;
  const mjModel* m = p.model();
  mjData* d = p.data();
  std::vector<JointState> s(2, JointState(7));
  std::vector<Eigen::VectorXd> u(2);
  double worst = 0.0, worst_passive = 0.0, largest = 0.0;
  for (int k = 0; k < 600; ++k) {
    p.read(s);
    for (std::size_t i = 0; i < 2; ++i) {
      // Gravity held by the spring plus a swept torque, so the springs wind and unwind.
      u[i] = -s[i].tau_J;
      for (int j = 0; j < 7; ++j) u[i][j] += (j < 4 ? 4.0 : 1.0) * std::sin(0.02 * k + j);
    }
    p.write(u);
    p.advance(0.001);
    p.read(s);
    mj_forward(m, d);  // MuJoCo's own tendon length/velocity and passive forces at this state (no step)
    for (std::size_t i = 0; i < 2; ++i) {
      const PlantArm& a = p.arm(i);
      for (int j = 0; j < 7; ++j) {
        const int t = a.tendon_id[j];
        const double spring = m->tendon_stiffness[t] * d->ten_length[t] + m->tendon_damping[t] * d->ten_velocity[t];
        const double theta_minus_q = d->qpos[a.rotor_qpos_adr[j]] - d->qpos[a.qpos_adr[j]];
        EXPECT_NEAR(d->ten_length[t], theta_minus_q, 1e-12);
        worst = std::max(worst, std::abs(-s[i].tau_J[j] - spring));  // Kinova sign: τ_J = −τ_link
        worst_passive = std::max(worst_passive, std::abs(d->qfrc_passive[a.dof_adr[j]] - spring));
        largest = std::max(largest, std::abs(spring));
      }
    }
  }
  EXPECT_LT(worst, 1e-9);          // [N·m]
  EXPECT_LT(worst_passive, 1e-9);  // the spring is the only passive force on a link hinge
  EXPECT_GT(largest, 5.0);         // and the test did load the springs
  EXPECT_EQ(p.warnings(), 0u);
}

TEST(PlantFlexible, AtRestUnderGravityTheDeflectionIsGravityOverStiffness) {
  const FrankPlant f(flexibleOptions());
  MujocoPlant& p = *f.plant;
  const mjModel* m = p.model();
  mjData* d = p.data();
  // Unload the springs (θ = q) and hold the motors at g(q₀): the links sag until the springs carry them.
  std::vector<Eigen::VectorXd> u(2, Eigen::VectorXd(7));
  for (std::size_t i = 0; i < 2; ++i) {
    const PlantArm& a = p.arm(i);
    for (int j = 0; j < 7; ++j) {
      d->qpos[a.rotor_qpos_adr[j]] = d->qpos[a.qpos_adr[j]];
      u[i][j] = d->qfrc_bias[a.dof_adr[j]];
    }
  }
  mj_forward(m, d);
  for (int k = 0; k < 3000; ++k) {
    p.write(u);
    p.advance(0.001);
  }
  const std::vector<JointState> s = f.read();
  for (std::size_t i = 0; i < 2; ++i) {
    const PlantArm& a = p.arm(i);
    KinematicsData kin(f.models[i]);
    kin.compute(s[i].q);  // the controller's model, at where the links came to rest
    for (int j = 0; j < 7; ++j) {
      const double deflection = d->qpos[a.rotor_qpos_adr[j]] - d->qpos[a.qpos_adr[j]];
      const double expected = kin.gravityTorque()[j] / a.stiffness[j];
      EXPECT_NEAR(deflection, expected, 1e-6 + 1e-3 * std::abs(expected)) << "arm " << i << " joint " << j;
      EXPECT_LT(std::abs(s[i].dq[j]), 1e-4);
    }
  }
  // The shoulder springs do carry a load (a few mrad), so the check is not trivially 0 = 0.
  EXPECT_GT(std::abs(d->qpos[p.arm(1).rotor_qpos_adr[0]] - d->qpos[p.arm(1).qpos_adr[0]]), 1e-3);
}

// Runs both arms' controllers from config/frank.yaml on the plant for `seconds`, holding the start pose.
struct Hold {
  double excursion = 0.0;   // largest |q − q0| over the run [rad]
  double late_range = 0.0;  // largest peak-to-peak of any joint over the last second [rad]
  double speed = 0.0;       // largest |q̇| at the end [rad/s]
  double predicted = 0.0;   // largest K_s⁻¹·g(q0) [rad]
  int faults = 0;
};

// Frank in the (flexible or rigid) plant at its home keyframe, with one controller per arm from
// config/frank.yaml in `profile`, without its flexible-joint options (the link angle fed back, no offset) and
// `options` changed by `tweak`, which turns on what a test compares; `s` holds the state read at the start.
struct ControlledFrank {
  ControlledFrank(bool flexible, const std::string& profile, void (*tweak)(ControllerOptions&, bool), bool flag)
      : f(plantOptions(flexible)), setup(loadControllerSetup(test::repoPath("config/frank.yaml"))), s(f.read()) {
    for (std::size_t i = 0; i < 2; ++i) {
      const ArmSetup& arm = setup.arm(f.plant->arms()[i].name);
      options.push_back(arm.options);
      tweak(options.back(), flag);
      ctl.push_back(std::make_unique<CompliantController>(arm.model, options.back(), arm.profile(profile)));
    }
  }
  static PlantOptions plantOptions(bool flexible) {
    PlantOptions po = test::frankPlantOptions();
    po.flexible_joints = flexible;
    po.torque_noise_std = 0.02;
    return po;
  }
  FrankPlant f;
  ControllerSetup setup;
  std::vector<ControllerOptions> options;
  std::vector<std::unique_ptr<CompliantController>> ctl;
  std::vector<JointState> s;
};

Hold holdStill(bool flexible, bool offset, const std::string& profile, double seconds = 3.0) {
  ControlledFrank rig(
      flexible, profile, [](ControllerOptions& o, bool on) { o.flexible_joint_offset = on; }, offset);
  MujocoPlant& p = *rig.f.plant;
  std::vector<JointState>& s = rig.s;
  const auto& ctl = rig.ctl;
  std::vector<JointTarget> target(2, JointTarget(7));
  Hold h;
  for (std::size_t i = 0; i < 2; ++i) {
    target[i].q = s[i].q;
    h.predicted =
        std::max(h.predicted, (s[i].tau_J.cwiseQuotient(rig.options[i].joint_stiffness)).cwiseAbs().maxCoeff());
  }
  const std::vector<JointState> s0 = s;
  std::vector<Eigen::VectorXd> tau(2), lo(2), hi(2);
  const int n = static_cast<int>(seconds * 1000);
  for (int k = 0; k < n; ++k) {
    p.read(s);
    for (std::size_t i = 0; i < 2; ++i) {
      const ControlOutput& out = ctl[i]->update(s[i], target[i], 0.001);
      if (isFault(out.status)) ++h.faults;
      tau[i] = out.tau;
      h.excursion = std::max(h.excursion, (s[i].q - s0[i].q).cwiseAbs().maxCoeff());
      if (k == n - 1000) lo[i] = hi[i] = s[i].q;
      if (k > n - 1000) {
        lo[i] = lo[i].cwiseMin(s[i].q);
        hi[i] = hi[i].cwiseMax(s[i].q);
      }
    }
    p.write(tau);
    p.advance(0.001);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    h.late_range = std::max(h.late_range, (hi[i] - lo[i]).maxCoeff());
    h.speed = std::max(h.speed, s[i].dq.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(p.warnings(), 0u);
  return h;
}

// "Still": no fault, the springs do not ring (over the last second the joints move no more than 0.5 mrad
// beyond what the rigid plant's do, which is the observer still settling and the sensor noise), and the arm
// stays within a few mrad of where it started.
// Note on the offset: the controller's flexible_joint_offset regulates q_fb − K_s⁻¹·g to q*, which is right
// when q_fb is the motor angle θ. Here q_fb is θn, the observer's nominal motor, and the observer pulls it to
// the only position the plant reports, the link's q. So with a stiff joint profile the link settles about
// K_s⁻¹·g(q) off q* (≈ 3 mrad at the shoulders), a static offset, not a motion; without the offset the flexible
// plant holds as well as the rigid one. (A motor-side encoder in JointState would remove the difference.)
TEST(PlantFlexible, ControllerWithTheFlexibleOffsetHoldsTheArmsStill) {
  for (const char* profile : {"joint", "combined", "task"}) {
    const Hold flex = holdStill(true, true, profile);
    const Hold nooff = holdStill(true, false, profile);
    const Hold rigid = holdStill(false, false, profile);
    std::printf(
        "[hold] %-8s max |q - q0| / last-second range [rad]: flexible + offset %.2e / %.1e, flexible %.2e / "
        "%.1e, rigid %.2e / %.1e; max K_s^-1 g %.2e\n",
        profile, flex.excursion, flex.late_range, nooff.excursion, nooff.late_range, rigid.excursion, rigid.late_range,
        flex.predicted);
    for (const Hold* h : {&flex, &nooff}) {
      EXPECT_EQ(h->faults, 0) << profile;
      EXPECT_LT(h->late_range, rigid.late_range + 5e-4) << profile;
      EXPECT_LT(h->speed, 5e-3) << profile;
    }
    EXPECT_LT(flex.excursion, 1.5 * flex.predicted + 1e-3) << profile;
    EXPECT_LT(nooff.excursion, rigid.excursion + 5e-4) << profile;
  }
}

// Tracks a 0.5 Hz sweep on the flexible plant for 4 s and returns the RMS of the joint torques' fast part
// (τ_J minus its 25 ms moving average, over the last 2 s, all joints of both arms) [N·m], and the joint
// tracking RMS [rad] over the same window.
std::pair<double, double> sweepOnFlexiblePlant(bool motor_angle_from_torque) {
  ControlledFrank rig(
      true, "combined", [](ControllerOptions& o, bool on) { o.flexible_joint_offset = o.motor_angle_from_torque = on; },
      motor_angle_from_torque);
  MujocoPlant& p = *rig.f.plant;
  std::vector<JointState>& s = rig.s;
  const auto& ctl = rig.ctl;
  const std::vector<JointState> s0 = s;
  std::vector<JointTarget> target(2, JointTarget(7));
  const int n = 4000, window = 25;
  std::vector<std::vector<Eigen::VectorXd>> history(2);
  double fast2 = 0.0, track2 = 0.0;
  int count = 0;
  std::vector<Eigen::VectorXd> tau(2);
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.001, w = 2 * M_PI * 0.5, a = 0.1 * std::min(1.0, t);
    p.read(s);
    for (std::size_t i = 0; i < 2; ++i) {
      target[i].q = s0[i].q.array() + a * std::sin(w * t);
      target[i].dq = Eigen::VectorXd::Constant(7, a * w * std::cos(w * t));
      tau[i] = ctl[i]->update(s[i], target[i], 0.001).tau;
      history[i].push_back(s[i].tau_J);
      if (k >= n - 2000) {
        Eigen::VectorXd mean = Eigen::VectorXd::Zero(7);
        for (int j = 0; j < window; ++j) mean += history[i][static_cast<std::size_t>(k - j)];
        mean /= window;
        fast2 += (s[i].tau_J - mean).squaredNorm();
        track2 += (s[i].q - target[i].q).squaredNorm();
        count += 7;
      }
    }
    p.write(tau);
    p.advance(0.001);
  }
  return {std::sqrt(fast2 / count), std::sqrt(track2 / count)};
}

TEST(PlantFlexible, MotorAngleFromTheTorqueSensorKeepsTheObserverFromRingingTheSprings) {
  // Fed the link angle, the observer closes its loop around the joint springs and excites them when the
  // arm moves; fed θ = q + K_s⁻¹·τ_J (what a flexible joint's motor really does), it does not.
  const auto [link_fast, link_track] = sweepOnFlexiblePlant(false);
  const auto [motor_fast, motor_track] = sweepOnFlexiblePlant(true);
  std::printf(
      "[sweep, flexible plant] fast torque RMS %.3f N·m (link angle) vs %.3f N·m (motor angle); "
      "tracking RMS %.4f vs %.4f rad\n",
      link_fast, motor_fast, link_track, motor_track);
  EXPECT_LT(motor_fast, 0.25 * link_fast);
  EXPECT_LT(motor_track, 0.02);
}

}  // namespace
}  // namespace compliant
