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

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "compliant/runtime/control_loop.hpp"
#include "compliant/sim/scenario.hpp"

namespace compliant {

class MujocoPlant;

// How a run is assembled. The defaults are the scenario as written (compliant_sim, the runner).
struct ScenarioRunOptions {
  // Attach the scenario's arm targets as reference sources. false: every arm's follower holds its measured
  // start and the arm takes commands from outside (ArmRuntime's channels, e.g. from Python); the schedule
  // and the disturbances still run.
  bool targets = true;
  // Keep the per-cycle record the metrics and log.csv read (sized for the scenario's duration, so the run
  // ends there). false: nothing is recorded and advance() is not bounded by the duration.
  bool record = true;
};

class ScenarioRun {
 public:
  // Non-real-time: builds plant, controllers, runtimes, sources, loop and recorder. `run` selects the
  // noise seed and the hole perturbation of a repetition. The scenario and variant must outlive this.
  // Throws ScenarioError (scenario), ConfigError / ModelError (controller set-up), SimError (plant).
  explicit ScenarioRun(const Scenario& scenario, int run = 0, const VariantSpec* variant = nullptr,
                       const ScenarioRunOptions& options = ScenarioRunOptions());
  ~ScenarioRun();
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;

  std::size_t totalCycles() const;  // duration / control period
  std::size_t cyclesDone() const;
  // Real-time part: runs min(n, remaining) cycles of the ControlLoop (n without the record); returns how
  // many ran. Allocates nothing.
  std::size_t advance(std::size_t n);
  const ControlLoop& loop() const;
  // The loop's arms take commands through their ArmRuntime channels from any one thread per channel, also
  // while advance() runs in another thread (loop().arm(i).sendSetpoint(...)).
  ControlLoop& loop();
  // The plant: not while advance() runs.
  MujocoPlant& plant();
  const MujocoPlant& plant() const;
  // Non-real-time, not while advance() runs: a force [N] (world frame) on MuJoCo body `body` at `offset`
  // [m] in the body's frame, applied in every cycle from the next one on, like a scenario disturbance,
  // until it is replaced (same body) or cleared. Throws SimError for an unknown body.
  void setExternalForce(const std::string& body, const Eigen::Vector3d& force, const Eigen::Vector3d& offset);
  void clearExternalForces();
  // Phase of the pin-insertion routine (PinInsertionSource::Phase), −1 without one.
  int pinPhase() const;

  struct Impl;  // sim/scenario_run_state.hpp
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace compliant
