// The runner: every run of a scenario, its metric families, its files.
#include "compliant/sim/scenario_runner.hpp"

#include <algorithm>
#include <memory>

#include "metrics/metric_families.hpp"
#include "run_output.hpp"

namespace compliant {

double RunReport::value(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return m.second;
  throw ScenarioError("metric '" + name + "' was not produced");
}

bool RunReport::has(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return true;
  return false;
}

namespace {

constexpr MetricFamily kFamilies[] = {&trackingMetrics, &pinInsertionMetrics, &pushMetrics, &blendingMetrics};
constexpr std::size_t kCyclesPerProgress = 200;

// Every repetition of every variant (nullptr: the scenario as written).
std::vector<const VariantSpec*> plannedRuns(const Scenario& s) {
  std::vector<const VariantSpec*> runs;
  if (s.variants.empty()) return std::vector<const VariantSpec*>(static_cast<std::size_t>(s.repetitions), nullptr);
  for (const auto& v : s.variants)
    for (int r = 0; r < s.repetitions; ++r) runs.push_back(&v);
  return runs;
}

// The scenario's requested metrics, in the file's order (all of them without a request).
Metrics requested(const Scenario& s, const Metrics& all) {
  if (s.metrics.empty()) return all;
  Metrics out;
  for (const auto& name : s.metrics) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const auto& m) { return m.first == name; });
    if (it == all.end()) {
      std::string have;
      for (const auto& m : all) have += (have.empty() ? "" : ", ") + m.first;
      throw ScenarioError(s.source + ": metrics: '" + name +
                          "' is not produced by this scenario (it produces: " + have + ")");
    }
    out.push_back(*it);
  }
  return out;
}

}  // namespace

RunReport runScenario(const Scenario& scenario, const RunnerOptions& options) {
  const std::vector<const VariantSpec*> runs = plannedRuns(scenario);
  std::unique_ptr<RunOutput> output;
  if (!options.out_dir.empty()) output = std::make_unique<RunOutput>(options.out_dir);
  MetricSet metrics;
  RunTiming timing;
  Notes notes;
  RunProgress progress;
  progress.scenario = &scenario;
  progress.runs = runs.size();
  const double total_s = scenario.duration * static_cast<double>(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ScenarioRun run(scenario, static_cast<int>(i), runs[i]);
    while (run.cyclesDone() < run.totalCycles()) {
      if (run.advance(kCyclesPerProgress) == 0) break;  // the loop ended early (never on the simulated plant)
      if (options.progress) {
        progress.run = i;
        progress.fraction = (static_cast<double>(i) * scenario.duration +
                             static_cast<double>(run.cyclesDone()) * scenario.plant.control_period) /
                            total_s;
        options.progress(progress);
      }
    }
    const ScenarioRun::Impl& done = run.impl();
    timing.add(done);
    notes.insert(notes.end(), done.notes.begin(), done.notes.end());
    for (MetricFamily family : kFamilies) family(done, metrics, notes);
    if (output) output->appendLog(done);
  }

  Metrics all = metrics.combined();
  appendObserverRatios(all);
  RunReport report;
  report.metrics = requested(scenario, all);
  timing.appendTo(report.metrics, scenario.plant.control_period);
  report.notes = std::move(notes);
  if (output) output->writeReport(report);
  return report;
}

}  // namespace compliant
