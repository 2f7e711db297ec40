// One run of a scenario: the simulated Frank driven by the runtime's own loop, as a robot would be.
//
// It builds the MuJoCo plant (a HardwareInterface), one CompliantController and one ArmRuntime per arm,
// and one ControlLoop on the plant's simulated clock. The scenario's targets are ReferenceSources
// (sim/scenario_targets.hpp) attached to the ArmRuntimes and computed inside the loop every cycle; an arm
// whose target is "hold" keeps its follower, which holds the measured start. What is not the robot's
// business runs in the loop's cycle hook, after the torques are written and before the physics advances:
//   * gain / blend schedule events, sent through ArmRuntime::sendGains / sendBlend (wait-free; the hook is
//     those channels' only producer) so that they apply from the cycle at or after their time;
//   * disturbances (forces on named bodies) for the coming physics step;
//   * the per-cycle record for the metrics and log.csv.
// Nothing in a cycle allocates (tests/sim/test_sim_allocations.cpp proves it): the record, the schedule's
// gain sets and every workspace are sized before the first cycle.
#pragma once

#include <cstddef>
#include <memory>

#include "compliant/runtime/control_loop.hpp"
#include "compliant/sim/scenario.hpp"

namespace compliant {

class ScenarioRun {
 public:
  // Non-real-time: builds plant, controllers, runtimes, sources, loop and recorder. `run` selects the
  // noise seed and the hole perturbation of a repetition. The scenario and variant must outlive this.
  // Throws ScenarioError (scenario), ConfigError / ModelError (controller set-up), SimError (plant).
  explicit ScenarioRun(const Scenario& scenario, int run = 0, const VariantSpec* variant = nullptr);
  ~ScenarioRun();
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;

  std::size_t totalCycles() const;  // duration / control period
  std::size_t cyclesDone() const;
  // Real-time part: runs min(n, remaining) cycles of the ControlLoop; returns how many ran. Allocates
  // nothing.
  std::size_t advance(std::size_t n);
  const ControlLoop& loop() const;
  // Phase of the pin-insertion routine (PinInsertionSource::Phase), −1 without one.
  int pinPhase() const;

  struct Impl;  // sim/scenario_run_state.hpp
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace compliant
