// The simulated loop allocates nothing (issue 3 / DESIGN.md: "nothing in the controller's path allocates").
// Each case builds one run of a scenario — MuJoCo plant, a CompliantController and an ArmRuntime per arm,
// the scenario's ReferenceSources (Cartesian front-end, pin-insertion state machine, mirroring), the
// ControlLoop and the recording cycle hook — and counts every heap allocation of the loop thread (operator
// new and malloc, tests/support/allocation_counter.cpp) while the loop runs cycles that exercise the
// interesting parts: the first cycle, a disturbance starting, a gain-schedule event ramping in, the pin's
// contact with the block, the spiral search.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "compliant/sim/scenario_runner.hpp"
#include "support/allocation_counter.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

// Runs `skip` cycles uncounted, then counts the allocations of the next `cycles` cycles.
struct Counted {
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<ScenarioRun> run;
  std::size_t allocations = 0;
};
Counted allocationsDuring(const std::string& name, std::size_t skip, std::size_t cycles,
                          PlantPreset preset = PlantPreset::kIdeal) {
  Counted c;
  c.scenario = std::make_unique<Scenario>(test::loadRepoScenario(name));
  if (preset != PlantPreset::kIdeal) applyPlantPreset(c.scenario->plant, preset);
  c.run = std::make_unique<ScenarioRun>(*c.scenario, 0);
  EXPECT_EQ(c.run->advance(skip), skip);
  std::size_t ran = 0;
  {
    test::ScopedAllocationCount count;
    ran = c.run->advance(cycles);
    c.allocations = count.count();
  }
  EXPECT_EQ(ran, cycles);
  EXPECT_EQ(c.run->loop().stats().controller_faults, 0u);
  return c;
}

TEST(SimulatedLoop, TheCounterSeesAllocations) {
  test::ScopedAllocationCount count;
  auto v = std::make_unique<std::vector<double>>(100);
  EXPECT_GE(count.count(), 2u);
  EXPECT_EQ(v->size(), 100u);
}

TEST(SimulatedLoop, HumanPushFromTheFirstCycleAllocatesNothing) {
  // Cycles 0-1999: start-up, both arms (follower hold + mirror through the Cartesian front-end), the push
  // on the left tool switching on at 1.0 s.
  const Counted c = allocationsDuring("human_push", 0, 2000);
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_TRUE(c.run->loop().arm(1).status().reference_source_active);  // the mirror drove the right arm
}

TEST(SimulatedLoop, GainScheduleEventsAllocateNothing) {
  // mode_blend cycles 2900-3099: the hook sends the "combined" gain set at 3.0 s, the controllers ramp it in.
  const Counted c = allocationsDuring("mode_blend", 2900, 200);
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_TRUE(c.run->loop().arm(0).controller().gainSchedule().ramping());  // the 3.0 s event is ramping in
}

TEST(SimulatedLoop, PinContactAndSearchAllocateNothing) {
  // pin_insertion cycles 4000-5999: the descent, the first contact (≈ 4.3 s), the spiral search.
  const Counted c = allocationsDuring("pin_insertion", 4000, 2000);
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_GE(c.run->pinPhase(), 3);  // contact was detected: searching or inserting by now
}

TEST(SimulatedLoop, TheRealisticPlantAllocatesNothing) {
  // The same pin cycles on the realistic plant: latency, jitter, lost cycles, sensor model, stiction,
  // load-dependent friction, flexible joints.
  const Counted c = allocationsDuring("pin_insertion", 4000, 2000, PlantPreset::kRealistic);
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_GT(c.scenario->plant.lost_cycle_rate * 2000, 1.0);  // a couple of lost cycles among them
}

}  // namespace
}  // namespace compliant
