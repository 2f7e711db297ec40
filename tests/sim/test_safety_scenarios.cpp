// The safety features measured on the realistic plant (sim/README.md "Safety features, measured"), a few
// robots each: the direction of every effect. The full measurement is
// `build/compliant_sim run scenarios/NAME.yaml --seeds 8 --out DIR`.
#include <gtest/gtest.h>

#include <cstdio>

#include "compliant/sim/scenario_runner.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

RunReport runRobots(const std::string& name, int seeds) {
  const RunReport r = runSeeds(test::loadRepoScenario(name), seeds, RunnerOptions{});
  for (const auto& m : r.metrics) std::printf("  %-40s %g\n", m.first.c_str(), m.second);
  EXPECT_EQ(r.value("controller_faults"), 0.0);
  EXPECT_EQ(r.value("false_positives"), 0.0);
  return r;
}

TEST(SafetyScenario, FeedForwardLowersTheTrackingError) {
  const RunReport r = runRobots("tracking_feedforward", 2);
  // 8 robots: 10.1 → 7.5 mm (sim/README.md); a clear margin, not just a difference.
  EXPECT_LT(r.value("rmse_mm_feedforward_1"), 0.85 * r.value("rmse_mm_feedforward_0"));
  EXPECT_LT(r.value("joint_rmse_rad_feedforward_1"), r.value("joint_rmse_rad_feedforward_0"));
}

TEST(SafetyScenario, DesignedDampingLowersTheStepOvershoot) {
  const RunReport r = runRobots("step_push", 2);
  EXPECT_LT(r.value("left_overshoot_ratio_zeta_10"), r.value("left_overshoot_ratio_paper"));
  EXPECT_LT(r.value("left_overshoot_ratio_zeta_10"), r.value("left_overshoot_ratio_zeta_07"));
  EXPECT_GT(r.value("left_overshoot_ratio_paper"), 1.0);  // the fixed damping does overshoot
}

// Issue 19: the paper's D_x is ζ ≈ 0.03 against the tool's ~7 kg; a fixed D_x at ζ ≈ 0.7 for the home pose
// (step_push's fixed_07) removes the overshoot. 8 robots: the paper's D peaks at 1.13 x the static deflection,
// fixed_07 at 1.004 x (worst 1.018). (The settle time is stiction's, bimodal at its 2 mm band: 0.97 against 1.01 s over
// 8 robots.)
TEST(SafetyScenario, FixedDampingAtZeta07DoesNotOvershootAStepPush) {
  const RunReport r = runRobots("step_push", 2);
  EXPECT_LT(r.value("left_overshoot_ratio_fixed_07"), 1.05);
  EXPECT_LT(r.value("left_overshoot_ratio_fixed_07"), r.value("left_overshoot_ratio_paper"));
}

TEST(SafetyScenario, RetractEndsFartherFromTheObstacleThanStop) {
  const RunReport r = runRobots("collision", 3);
  EXPECT_GT(r.value("backoff_mm_retract"), r.value("backoff_mm_reaction") + 1.0);
  EXPECT_LT(r.value("backoff_mm_no_reaction"), 0.0);  // ignore pushes on into the forearm
  EXPECT_LT(r.value("peak_force_n_retract"), r.value("peak_force_n_no_reaction"));
}

}  // namespace
}  // namespace compliant
