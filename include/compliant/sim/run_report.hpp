// RunReport: what a scenario's runs produced — its metrics in output order, the direction that is bad for each,
// and the notes — and writeMetricsJson, which writes them; both defined in sim/run_output.cpp with the other
// files of a run. The runner (scenario_runner.hpp) returns one; the metric families (sim/metrics/) fill one.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace compliant {

using Metrics = std::vector<std::pair<std::string, double>>;

// The direction that is bad for a metric: what NAME_worst picks over seeds (kNeither: a prediction or a count
// of the set-up; its "worst" is the largest).
enum class Worse { kHigher, kLower, kNeither };

struct RunReport {
  Metrics metrics;                     // in output order
  std::map<std::string, Worse> worse;  // per metric name; missing = kHigher
  Worse worseOf(const std::string& name) const;
  std::vector<std::string> notes;               // human-readable remarks (per-run outcomes)
  double value(const std::string& name) const;  // throws ScenarioError if absent
  bool has(const std::string& name) const;
};

// Writes `metrics` as one flat JSON object (non-finite values as null).
void writeMetricsJson(const std::string& path, const Metrics& metrics);

}  // namespace compliant
