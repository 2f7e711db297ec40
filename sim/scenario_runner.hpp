// Scenario runner: builds the MuJoCo plant and one CompliantController per arm from a Scenario, runs the
// 1 kHz loop on simulated time (read → targets → controller.update → write → advance), repeats it for
// every repetition / variant, and computes the scenario's metrics. Optionally writes DIR/metrics.json,
// DIR/log.csv and calls tools/plot_run.py for the PNG plots.
//
// The loop itself allocates nothing: targets, IK, the force estimate and the per-cycle record use buffers
// sized before the first cycle; files are written between runs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/scenario.hpp"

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

}  // namespace compliant
