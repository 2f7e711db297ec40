// Scenario runner: the simulated Frank driven by the runtime's own loop, as a robot would be.
//
// Per run (repetition / variant) it builds the MuJoCo plant (a HardwareInterface), one CompliantController
// and one ArmRuntime per arm, and one ControlLoop on the plant's simulated clock. The scenario's targets
// are ReferenceSources (sim/scenario_targets.hpp) attached to the ArmRuntimes and computed inside the
// loop every cycle; an arm whose target is "hold" keeps its follower, which holds the measured start. What
// is not the robot's business runs in the loop's cycle hook, after the torques are written and before the
// physics advances:
//   * gain / blend schedule events, sent through ArmRuntime::sendGains / sendBlend (wait-free; the hook is
//     those channels' only producer) so that they apply from the cycle at or after their time;
//   * disturbances (forces on named bodies) for the coming physics step;
//   * the per-cycle record for the metrics and log.csv.
// Nothing in a cycle allocates (tests/sim/test_sim_allocations.cpp proves it): the record, the schedule's
// gain sets and every workspace are sized before the first cycle; files are written between runs.
//
// Timing metrics: controller_us_p50/p99 = time inside the two controllers' update() per cycle
// (ArmRuntime::lastControllerSeconds); cycle_us_p50/p99 = the loop's compute time per cycle without the
// physics and the hook (read → reference sources / followers → both controllers → write → fault log,
// CycleSample::compute_time); physics_us_per_cycle = the rest of the loop's wall time minus the hook, i.e.
// MuJoCo's advance(); loop_us_per_cycle = all of it.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "compliant/runtime/control_loop.hpp"
#include "compliant/sim/scenario.hpp"

namespace compliant {

struct RunnerOptions {
  std::string out_dir;       // empty: write no files
  std::string root;          // repository root (tools/plot_run.py); empty: COMPLIANT_SOURCE_DIR
  bool progress = false;     // progress bar on stderr (only if stderr is a terminal)
  bool plots = true;         // call tools/plot_run.py after the run
  bool render = false;       // --render: PNG snapshots (not implemented; prints a notice)
  std::string python = "/usr/bin/python3";
};

using Metrics = std::vector<std::pair<std::string, double>>;

struct RunReport {
  Metrics metrics;                 // in output order
  std::vector<std::string> notes;  // human-readable remarks (per-run outcomes, skipped plots)
  double value(const std::string& name) const;  // throws ScenarioError if absent
  bool has(const std::string& name) const;
};

// Throws ScenarioError (scenario), ConfigError / ModelError (controller set-up), SimError (plant).
RunReport runScenario(const Scenario& scenario, const RunnerOptions& options);

// Writes `metrics` as one flat JSON object (non-finite values as null).
void writeMetricsJson(const std::string& path, const Metrics& metrics);

// One run of a scenario (what runScenario does per repetition / variant), for tests and tools that step
// the simulated loop themselves.
class ScenarioRun {
 public:
  // Non-real-time: builds plant, controllers, runtimes, sources, loop and recorder. `run` selects the
  // noise seed and the hole perturbation of a repetition. The scenario and variant must outlive this.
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

  struct Impl;  // defined in scenario_runner.cpp
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace compliant
