// A held arm stays still on the realistic plant (issue 19 item 5): scenarios/hold.yaml, both arms holding the
// home pose with the shipped config for 60 s, on several robots. Before the friction observer's rest hold, the
// torque sensors' drift (0.002 N·m/s per joint) moved the nominal motor's equilibrium by b/K and the observer
// dragged each joint after it, against stick/slip friction in jumps of 1-6 mrad: 20 / 17 mrad of drift and 21
// / 16 slipping 1-s windows per arm (means over 8 robots).
#include <gtest/gtest.h>

#include "compliant/sim/scenario_runner.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

TEST(HoldScenario, AHeldArmNeitherCreepsNorSlipsOnStickSlipFriction) {
  const Scenario s = test::loadRepoScenario("hold");
  ASSERT_EQ(s.plant.preset, "stick_slip");  // the stress preset: the calibrated plant with stick/slip friction
  // The plant this is about: stick/slip friction and a drifting torque sensor, or the test proves nothing.
  ASSERT_TRUE(s.plant.stiction && s.plant.elastic_joints);
  ASSERT_GT(s.plant.torque_drift_std, 0.0);
  RunnerOptions o;  // no files, no progress
  const RunReport r = runSeeds(s, 4, o);
  for (const auto& m : r.metrics) std::printf("  %-36s %g\n", m.first.c_str(), m.second);
  EXPECT_EQ(r.value("controller_faults"), 0.0);
  EXPECT_EQ(r.value("false_positives"), 0.0);
  for (const char* arm : {"left", "right"}) {
    const std::string a = arm;
    EXPECT_LE(r.value(a + "_hold_drift_mrad_worst"), 1.0) << arm;
    EXPECT_LE(r.value(a + "_hold_excursion_mrad_worst"), 1.0) << arm;
    EXPECT_EQ(r.value(a + "_slip_events_worst"), 0.0) << arm;
    // A compliant arm rests off q* (the model's gravity and the sensor offsets over soft springs); the hold
    // must not make that worse than before it (0.090 / 0.066 rad over 8 robots).
    EXPECT_LE(r.value(a + "_rest_error_rad_worst"), 0.1) << arm;
  }
}

}  // namespace
}  // namespace compliant
