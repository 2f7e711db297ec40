// The controller's model (models/frank.urdf through KDL) and the plant (models/frank.xml in MuJoCo) are two
// files; these tests prove they describe the same robot: tool-frame FK and gravity torques agree at random
// configurations of both arms. The pin in the right gripper is massless in the MJCF (the URDF has no pin),
// so no mass offset is needed: the gravity comparison is with the pin's (zero) mass included.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "compliant/model/kinematics.hpp"
#include "compliant/model/robot_model.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#include "compliant/sim/scenario.hpp"

namespace compliant {
namespace {

const std::string kRoot = COMPLIANT_SOURCE_DIR;

std::vector<ArmDescription> frankArms(std::vector<RobotModel>& models) {
  std::vector<ArmDescription> arms;
  for (const char* side : {"left", "right"}) {
    models.push_back(RobotModel::fromUrdfFile(kRoot + "/models/frank.urdf", std::string(side) + "_base_link",
                                              std::string(side) + "_tool_frame"));
    arms.push_back({side, models.back().jointNames()});
  }
  return arms;
}

TEST(SimConsistency, FkAndGravityAgreeAtRandomConfigurations) {
  std::vector<RobotModel> models;
  models.reserve(2);
  PlantOptions po;
  po.model_path = kRoot + "/models/frank.xml";
  MujocoPlant plant(po, frankArms(models));
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::VectorXd> q(2);
    for (std::size_t i = 0; i < 2; ++i) {
      q[i].resize(7);
      for (int j = 0; j < 7; ++j) {
        const double lo = std::isfinite(models[i].lowerLimits()[j]) ? models[i].lowerLimits()[j] : -M_PI;
        const double hi = std::isfinite(models[i].upperLimits()[j]) ? models[i].upperLimits()[j] : M_PI;
        q[i][j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    }
    plant.reset("", q);  // zero velocity, mj_forward
    for (std::size_t i = 0; i < 2; ++i) {
      KinematicsData kin(models[i]);
      kin.compute(q[i]);
      const Eigen::Isometry3d tool = models[i].basePoseInRoot() * kin.tipPose();
      const int site = plant.siteId(i == 0 ? "left_tool" : "right_tool");
      EXPECT_LT((tool.translation() - plant.sitePosition(site)).norm(), 1e-6) << "arm " << i << " trial " << trial;
      EXPECT_LT((tool.linear() - plant.siteRotation(site)).norm(), 1e-6) << "arm " << i << " trial " << trial;
      // Gravity: qfrc_bias at zero velocity is g(q) in MuJoCo's joint space, the same torques as KDL's.
      for (int j = 0; j < 7; ++j) {
        const int dof = plant.arm(i).dof_adr[j];
        EXPECT_NEAR(kin.gravityTorque()[j], d->qfrc_bias[dof], 1e-3) << "arm " << i << " joint " << j;
      }
    }
  }
  (void)m;
}

TEST(SimPlant, SensorReportsKinovaSignAndHoldsUnderGravityCompensation) {
  std::vector<RobotModel> models;
  models.reserve(2);
  PlantOptions po;
  po.model_path = kRoot + "/models/frank.xml";
  MujocoPlant plant(po, frankArms(models));
  plant.reset("home", {});
  std::vector<JointState> s(2, JointState(7));
  std::vector<Eigen::VectorXd> tau(2);
  ASSERT_TRUE(plant.read(s));
  for (std::size_t i = 0; i < 2; ++i) {
    KinematicsData kin(models[i]);
    kin.compute(s[i].q);
    tau[i] = kin.gravityTorque();
    // At rest the link-side torque is the gravity load; Kinova reports its negative.
    EXPECT_LT((s[i].tau_J + kin.gravityTorque()).norm(), 1e-6);
  }
  const Eigen::VectorXd q0 = s[1].q;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(plant.write(tau));
    plant.advance(0.001);
  }
  ASSERT_TRUE(plant.read(s));
  EXPECT_LT((s[1].q - q0).norm(), 1e-3);  // pure gravity compensation holds the arm
  EXPECT_NEAR(plant.time(), 0.5, 1e-9);
  EXPECT_EQ(plant.warnings(), 0u);
}

TEST(SimPlant, FrictionResistsAConstantTorqueBelowCoulomb) {
  std::vector<RobotModel> models;
  models.reserve(2);
  PlantOptions po;
  po.model_path = kRoot + "/models/frank.xml";
  MujocoPlant plant(po, frankArms(models));
  plant.reset("home", {});
  std::vector<JointState> s(2, JointState(7));
  plant.read(s);
  std::vector<Eigen::VectorXd> tau(2);
  for (std::size_t i = 0; i < 2; ++i) {
    KinematicsData kin(models[i]);
    kin.compute(s[i].q);
    tau[i] = kin.gravityTorque();
  }
  tau[1][0] += 2.0;  // below J1's 3 N·m Coulomb level: the tanh model lets it creep only slowly
  const double q_start = s[1].q[0];
  for (int k = 0; k < 1000; ++k) {
    plant.write(tau);
    plant.advance(0.001);
  }
  plant.read(s);
  const double creep = std::abs(s[1].q[0] - q_start);
  EXPECT_LT(creep, 0.01);  // [rad] in 1 s; a frictionless joint would move ~1 rad
  // The link-side sensor does not see the motor friction: it reads (minus) the torque that reaches the link.
  EXPECT_LT(std::abs(-s[1].tau_J[0] - tau[1][0]), 2.0);
}

TEST(SimScenarioFile, BadKeyIsNamedWithItsLine) {
  const std::string path = "/tmp/compliant_bad_scenario.yaml";
  {
    std::ofstream f(path);
    f << "name: bad\nduration: 1.0\nplant:\n  friction_scale: abc\n";
  }
  try {
    loadScenario(path, kRoot);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(":4: plant.friction_scale"), std::string::npos) << what;
  }
  {
    std::ofstream f(path);
    f << "name: bad\nduration: 1.0\narms:\n  left: {target: hold, speed: 3}\n";
  }
  try {
    loadScenario(path, kRoot);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(":4: arms.left.speed: unknown key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace compliant
