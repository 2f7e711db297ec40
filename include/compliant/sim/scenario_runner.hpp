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
//   plant_warnings, lost_cycles (commands the realistic plant dropped). Before them, after the requested
//   ones: fast_torque_rms_nm (RMS of τ_J above 10 Hz, sim/metrics/vibration.cpp), in every scenario.
//
// Seeds (runSeeds): N plant draws of one scenario, seed k = 1..N each a robot of its own (plant.draw_seed = k,
// plant.seed = the file's + 1000·(k − 1) for the noise), DIR/seed_<k>/ each a full run's files, DIR/metrics.json
// every metric's mean over the seeds under its own name, NAME_p95 (the 95th percentile in the direction bad
// for it) and NAME_worst (the worst seed), and `seeds`.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "compliant/sim/run_report.hpp"
#include "compliant/sim/scenario.hpp"
#include "compliant/sim/scenario_run.hpp"

namespace compliant {

struct RunProgress {
  const Scenario* scenario = nullptr;
  std::size_t seed = 0, seeds = 0;  // runSeeds: the draw in progress (1-based) of how many; 0 otherwise
  std::size_t run = 0;              // 0-based index of the run in progress
  std::size_t runs = 0;             // repetitions × variants
  double fraction = 0.0;            // share of all runs' simulated time done, 0..1
};

struct RunnerOptions {
  std::string out_dir;  // empty: write no files; created if missing
  // Called every few hundred cycles from the runner's thread; empty: no progress reports.
  std::function<void(const RunProgress&)> progress;
};

// Throws ScenarioError (scenario, output files), ConfigError / ModelError (controller set-up), SimError (plant).
RunReport runScenario(const Scenario& scenario, const RunnerOptions& options);

// N plant draws (see the top of this file). Throws what runScenario throws; ScenarioError for seeds < 1.
RunReport runSeeds(const Scenario& scenario, int seeds, const RunnerOptions& options);
// Over per-seed reports (same metrics): mean under NAME, NAME_p95, NAME_worst, then `seeds`.
RunReport aggregateSeeds(const std::vector<RunReport>& per_seed);

}  // namespace compliant
