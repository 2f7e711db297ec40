// DynamicsData (the controller's model: models/frank.urdf through KDL, gripper lumped into the last link)
// against the plant (models/frank.xml in MuJoCo): the joint-space inertia against mj_fullM minus the
// armature MuJoCo adds to each arm dof's diagonal (the rotor inertia B, which the controller's model does
// not carry), and C·q̇ + g against qfrc_bias, for each arm at random positions and velocities of both arms.
// Frank's torso is fixed (the MJCF's only dofs are the 14 arm hinges), so the arms are separate chains: the
// inter-arm block of MuJoCo's M is exactly zero and the other arm's motion does not enter an arm's bias.
// The MJCF inertials are the URDF's tensors (generated from the same numbers, pos/quat to 16 digits; the
// gripper is one body with the URDF gripper link's inertial, the pin massless), so no lumping difference
// remains: one would show at ~1e-2 (the 0.9 kg gripper ~0.1 m out). What is left is MuJoCo's compiler: it
// stores each fullinertia diagonalised (body_inertia, body_iquat), and rebuilt those tensors differ from the
// MJCF's numbers by up to 7e-10 kg·m² (right_shoulder_link's iyz: 0.00044800070 for 0.000448; relative
// ~1e-7 on the first three links, ~1e-9 further out). Measured: |ΔM| ≤ 5e-10 kg·m², |Δ(C·q̇ + g)| ≤
// 1.2e-9 N·m (J1–J3; J4–J7 agree to ~1e-12), against a tolerance of 1e-8.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <random>

#include "compliant/model/dynamics.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

TEST(DynamicsMujoco, MassMatrixAndBiasMatchMujocoForBothArms) {
  const test::FrankPlant f;
  const mjModel* m = f.plant->model();
  ASSERT_EQ(m->nv, 14) << "expected Frank's 14 arm dofs and nothing else (a fixed torso)";
  mjData* d = mj_makeData(m);
  std::vector<mjtNum> M_full(static_cast<std::size_t>(m->nv * m->nv));
  std::mt19937 rng(42);
  double worst_M = 0.0, worst_bias = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::VectorXd> q(2, Eigen::VectorXd(7)), dq(2, Eigen::VectorXd(7));
    for (std::size_t i = 0; i < 2; ++i) {
      const RobotModel& model = f.models[i];
      for (int j = 0; j < 7; ++j) {
        const double lo = std::isfinite(model.lowerLimits()[j]) ? model.lowerLimits()[j] : -M_PI;
        const double hi = std::isfinite(model.upperLimits()[j]) ? model.upperLimits()[j] : M_PI;
        q[i][j] = std::uniform_real_distribution<double>(lo, hi)(rng);
        dq[i][j] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
        d->qpos[f.plant->arm(i).qpos_adr[static_cast<std::size_t>(j)]] = q[i][j];
        d->qvel[f.plant->arm(i).dof_adr[static_cast<std::size_t>(j)]] = dq[i][j];
      }
    }
    mj_forward(m, d);
    mj_fullM(m, M_full.data(), d->qM);
    const Eigen::Map<const Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> M_mj(M_full.data(),
                                                                                                        m->nv, m->nv);
    for (std::size_t i = 0; i < 2; ++i) {
      const PlantArm& arm = f.plant->arm(i);
      DynamicsData dyn(f.models[i]);
      dyn.compute(q[i], dq[i], DynamicsData::kMass | DynamicsData::kCoriolis | DynamicsData::kGravity);
      for (std::size_t r = 0; r < 7; ++r) {
        const Eigen::Index a = static_cast<Eigen::Index>(r);
        const int dof_r = arm.dof_adr[r];
        for (std::size_t c = 0; c < 7; ++c) {
          const int dof_c = arm.dof_adr[c];
          const double armature = r == c ? m->dof_armature[dof_r] : 0.0;
          const double error =
              std::abs(M_mj(dof_r, dof_c) - armature - dyn.massMatrix()(a, static_cast<Eigen::Index>(c)));
          worst_M = std::max(worst_M, error);
          EXPECT_LT(error, 1e-8) << "arm " << i << " M(" << r << ", " << c << ") trial " << trial;
          // The other arm's dofs: no coupling at all.
          EXPECT_EQ(M_mj(dof_r, f.plant->arm(1 - i).dof_adr[c]), 0.0);
        }
        const double bias = dyn.coriolisTorque()[a] + dyn.gravityTorque()[a];
        const double error = std::abs(d->qfrc_bias[dof_r] - bias);
        worst_bias = std::max(worst_bias, error);
        EXPECT_LT(error, 1e-8) << "arm " << i << " joint " << r << " trial " << trial;
      }
    }
  }
  mj_deleteData(d);
  RecordProperty("worst_M_error", std::to_string(worst_M));
  RecordProperty("worst_bias_error", std::to_string(worst_bias));
}

}  // namespace
}  // namespace compliant
