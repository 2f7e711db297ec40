// The runner: every run of a scenario, its metric families, its files.
#include "compliant/sim/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "metrics/metric_families.hpp"
#include "run_output.hpp"

namespace compliant {

namespace {

constexpr MetricFamily kFamilies[] = {&trackingMetrics, &pinInsertionMetrics, &pinPickMetrics, &pushMetrics,
                                      &blendingMetrics, &collisionMetrics,    &holdMetrics};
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
  MetricSet metrics, always;
  RunTiming timing;
  std::uint64_t lost = 0;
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
    vibrationMetrics(done, always, notes);
    falsePositiveMetrics(done, always, notes);
    lost += done.plant->lostCycles();
    if (output) output->appendLog(done);
  }

  RunReport report;
  Metrics all = metrics.combined(&report.worse);
  appendObserverRatios(all);
  for (const auto& m : all)
    if (m.first.rfind("observer_rmse_ratio_", 0) == 0) report.worse[m.first] = Worse::kLower;
  report.metrics = requested(scenario, all);
  for (const auto& m : always.combined(&report.worse)) report.metrics.push_back(m);
  timing.appendTo(report.metrics, scenario.plant.control_period, &report.worse);
  report.metrics.emplace_back("lost_cycles", static_cast<double>(lost));
  report.notes = std::move(notes);
  if (output) output->writeReport(report);
  return report;
}

namespace {

// The p-th percentile (linear interpolation) of v, taken in the direction bad for the metric: for a metric
// where lower is worse, the value that 95 % of the seeds are no worse than is the 5th percentile.
double percentileWorse(std::vector<double> v, double p, Worse worse) {
  std::sort(v.begin(), v.end());
  if (worse == Worse::kLower) p = 100.0 - p;
  const double x = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

RunReport aggregateSeeds(const std::vector<RunReport>& per_seed) {
  if (per_seed.empty()) throw ScenarioError("aggregateSeeds: no seeds");
  RunReport out;
  out.worse = per_seed.front().worse;
  for (const auto& m : per_seed.front().metrics) {
    std::vector<double> v;
    for (const RunReport& r : per_seed)
      if (r.has(m.first)) v.push_back(r.value(m.first));
    const Worse w = per_seed.front().worseOf(m.first);
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    const double worst =
        w == Worse::kLower ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
    out.metrics.emplace_back(m.first, mean);
    out.metrics.emplace_back(m.first + "_p95", percentileWorse(v, 95.0, w));
    out.metrics.emplace_back(m.first + "_worst", worst);
  }
  out.metrics.emplace_back("seeds", static_cast<double>(per_seed.size()));
  for (std::size_t k = 0; k < per_seed.size(); ++k)
    for (const auto& n : per_seed[k].notes) out.notes.push_back("seed " + std::to_string(k + 1) + ": " + n);
  return out;
}

RunReport runSeeds(const Scenario& scenario, int seeds, const RunnerOptions& options) {
  if (seeds < 1) throw ScenarioError("--seeds: expected >= 1, got " + std::to_string(seeds));
  std::vector<RunReport> reports;
  for (int k = 1; k <= seeds; ++k) {
    Scenario s = scenario;
    s.plant.draw_seed = static_cast<std::uint32_t>(k);
    s.plant.seed = scenario.plant.seed + 1000u * static_cast<std::uint32_t>(k - 1);
    RunnerOptions o;
    if (!options.out_dir.empty()) o.out_dir = options.out_dir + "/seed_" + std::to_string(k);
    if (options.progress) {
      o.progress = [&options, k, seeds](const RunProgress& p) {
        RunProgress q = p;
        q.seed = static_cast<std::size_t>(k);
        q.seeds = static_cast<std::size_t>(seeds);
        q.fraction = (static_cast<double>(k - 1) + p.fraction) / static_cast<double>(seeds);
        options.progress(q);
      };
    }
    reports.push_back(runScenario(s, o));
  }
  RunReport out = aggregateSeeds(reports);
  if (!options.out_dir.empty()) {
    RunOutput::writeSummary(options.out_dir, out);
  }
  return out;
}

}  // namespace compliant
