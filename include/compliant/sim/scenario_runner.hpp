// Scenario runner: every repetition / variant of a scenario as a ScenarioRun (sim/scenario_run.hpp), the
// metrics over them and, with an output directory, DIR/metrics.json, DIR/log.csv and DIR/notes.txt.
// The library prints nothing: progress goes to RunnerOptions::progress, plots are the app's business
// (apps/compliant_sim.cpp calls tools/plot_run.py).
//
// Metrics: each family (sim/metrics/) declares how a value combines over repetitions (mean, max, min,
// sum or pooled RMS). After the scenario's requested metrics come the ones every run reports:
//   realtime_factor = simulated s / wall s (a reported figure, not a target: it depends on the machine);
//   controller_us_p50/p99 = time inside the two controllers' update() per cycle
//   (ArmRuntime::lastControllerSeconds); cycle_us_p50/p99 = the loop's compute time per cycle without the
//   physics and the hook (read → reference sources / followers → both controllers → write → fault log,
//   CycleSample::compute_time); physics_us_per_cycle = the rest of the loop's wall time minus the hook,
//   i.e. MuJoCo's advance(); loop_us_per_cycle = all of it; simulated_s, runs, controller_faults,
//   plant_warnings.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "compliant/sim/scenario.hpp"
#include "compliant/sim/scenario_run.hpp"

namespace compliant {

struct RunProgress {
  const Scenario* scenario = nullptr;
  std::size_t run = 0;    // 0-based index of the run in progress
  std::size_t runs = 0;   // repetitions × variants
  double fraction = 0.0;  // share of all runs' simulated time done, 0..1
};

struct RunnerOptions {
  std::string out_dir;  // empty: write no files; created if missing
  // Called every few hundred cycles from the runner's thread; empty: no progress reports.
  std::function<void(const RunProgress&)> progress;
};

using Metrics = std::vector<std::pair<std::string, double>>;

struct RunReport {
  Metrics metrics;                              // in output order
  std::vector<std::string> notes;               // human-readable remarks (per-run outcomes)
  double value(const std::string& name) const;  // throws ScenarioError if absent
  bool has(const std::string& name) const;
};

// Throws ScenarioError (scenario, output files), ConfigError / ModelError (controller set-up), SimError (plant).
RunReport runScenario(const Scenario& scenario, const RunnerOptions& options);

// Writes `metrics` as one flat JSON object (non-finite values as null).
void writeMetricsJson(const std::string& path, const Metrics& metrics);

}  // namespace compliant
