// Issue 20 item 4: one shipped config (config/frank.yaml, as it is) on Gen3s whose joint stiffness it is not
// told: the pin insertion (ten repetitions) and the tracking sweep on the calibrated plant with every joint's
// K_s fixed at 2000, 4000, 16 000, 64 000, 256 000 N·m/rad, and on rigid joints. Each: every pin in, no
// sustained ringing (fast_torque_rms_nm ≤ 0.5 N·m), no false collision latch, and no cycle at the torque-rate
// limit in free motion. One robot (seed 1) per stiffness; the 20-robot figures are sim/stiffness_sweep.sh's.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "compliant/sim/scenario_runner.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

// The scenario on the calibrated plant with K_s fixed (0: rigid joints).
Scenario onStiffness(const std::string& name, double k_s) {
  Scenario s = test::loadRepoScenario(name);
  EXPECT_EQ(s.plant.preset, "realistic");
  EXPECT_EQ(s.controller_config, test::repoPath("config/frank.yaml"));
  if (k_s > 0.0) {
    s.plant.joint_stiffness_high = 0.0;  // not drawn: this K_s on every joint
    s.plant.joint_stiffness_variation = 0.0;
    s.plant.joint_stiffness = Eigen::VectorXd::Constant(7, k_s);
  } else {
    s.plant.elastic_joints = false;
  }
  return s;
}

void expectQuietAndUnlimited(const RunReport& r) {
  EXPECT_EQ(r.value("controller_faults"), 0.0);
  EXPECT_EQ(r.value("plant_warnings"), 0.0);
  EXPECT_LE(r.value("fast_torque_rms_nm"), 0.5);
  EXPECT_EQ(r.value("false_positives"), 0.0);
  EXPECT_EQ(r.value("rate_limited_free_cycles"), 0.0);
}

class StiffnessSweep : public ::testing::TestWithParam<double> {};

TEST_P(StiffnessSweep, ThePinGoesInEveryTime) {
  const RunReport r = runScenario(onStiffness("pin_insertion", GetParam()), RunnerOptions{});
  std::printf("  K_s %g: success %g, fast torque %.3g N·m, max contact %.3g N, stiffness moves %g\n", GetParam(),
              r.value("success_rate"), r.value("fast_torque_rms_nm"), r.value("max_contact_force_n"),
              r.value("stiffness_moves"));
  EXPECT_EQ(r.value("success_rate"), 1.0);
  expectQuietAndUnlimited(r);
}

TEST_P(StiffnessSweep, TrackingIsQuietAndNeverAtTheRateLimit) {
  const RunReport r = runScenario(onStiffness("tracking", GetParam()), RunnerOptions{});
  std::printf("  K_s %g: tool RMSE %.3g mm, fast torque %.3g N·m, stiffness moves %g\n", GetParam(),
              r.value("tool_rmse_mm"), r.value("fast_torque_rms_nm"), r.value("stiffness_moves"));
  EXPECT_LT(r.value("tool_rmse_mm"), 15.0);
  expectQuietAndUnlimited(r);
}

INSTANTIATE_TEST_SUITE_P(Gen3, StiffnessSweep, ::testing::Values(2000.0, 4000.0, 16000.0, 64000.0, 256000.0, 0.0),
                         [](const ::testing::TestParamInfo<double>& p) {
                           return p.param > 0.0 ? "Ks" + std::to_string(static_cast<int>(p.param))
                                                : std::string("Rigid");
                         });

}  // namespace
}  // namespace compliant
