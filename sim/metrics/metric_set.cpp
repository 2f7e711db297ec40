#include "metrics/metric_set.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace compliant {

double rms(double sum_squares, double count) { return count > 0 ? std::sqrt(sum_squares / count) : 0.0; }

Worse defaultWorse(OverRuns rule) { return rule == OverRuns::kMin ? Worse::kLower : Worse::kHigher; }

MetricSet::Entry& MetricSet::entry(const std::string& name, OverRuns rule, Worse worse) {
  for (Entry& e : entries_) {
    if (e.name != name) continue;
    if (e.rule != rule) throw std::logic_error("metric '" + name + "' recorded with two aggregation rules");
    return e;
  }
  entries_.push_back(Entry{name, rule, worse, {}, 0.0, 0.0});
  return entries_.back();
}

void MetricSet::add(const std::string& name, OverRuns rule, double value) {
  add(name, rule, defaultWorse(rule), value);
}

void MetricSet::add(const std::string& name, OverRuns rule, Worse worse, double value) {
  if (rule == OverRuns::kPooledRms) throw std::logic_error("metric '" + name + "': pooled RMS takes addSquares");
  entry(name, rule, worse).values.push_back(value);
}

void MetricSet::addSquares(const std::string& name, double sum_squares, double count) {
  Entry& e = entry(name, OverRuns::kPooledRms, Worse::kHigher);
  e.sum_squares += sum_squares;
  e.count += count;
}

Metrics MetricSet::combined(std::map<std::string, Worse>* worse) const {
  Metrics out;
  for (const Entry& e : entries_) {
    if (worse) (*worse)[e.name] = e.worse;
    const std::vector<double>& v = e.values;
    double value = 0.0;
    switch (e.rule) {
      case OverRuns::kMean: value = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); break;
      case OverRuns::kMax: value = *std::max_element(v.begin(), v.end()); break;
      case OverRuns::kMin: value = *std::min_element(v.begin(), v.end()); break;
      case OverRuns::kSum: value = std::accumulate(v.begin(), v.end(), 0.0); break;
      case OverRuns::kPooledRms: value = rms(e.sum_squares, e.count); break;
    }
    out.emplace_back(e.name, value);
  }
  return out;
}

}  // namespace compliant
