// MetricSet: the values the metric families record, run by run, and the rule each one declares for
// combining the repetitions / variants of a scenario into the one reported number.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "compliant/sim/run_report.hpp"

namespace compliant {

enum class OverRuns {
  kMean,       // a typical run (success rate, mean depth, a prediction that varies with the seed)
  kMax,        // the worst run (peaks, steps, errors)
  kMin,        // the worst run when smaller is worse (insertion depth)
  kSum,        // a count over runs (searches)
  kPooledRms,  // √(Σ e² / Σ n) over every sample of every run
};

// The direction that is bad for a value (Worse, run_report.hpp) unless a family says otherwise:
// kMin → lower, every other rule → higher (errors, peaks, counts).
Worse defaultWorse(OverRuns rule);

class MetricSet {
 public:
  // One run's value. A name keeps the rule it was first recorded with (a different one is a bug: throws
  // std::logic_error). `worse`: the direction that is bad for it (seed aggregation: NAME_p95, NAME_worst).
  void add(const std::string& name, OverRuns rule, double value);
  void add(const std::string& name, OverRuns rule, Worse worse, double value);
  // One run's Σ e² and number of terms, for a kPooledRms metric (higher is worse).
  void addSquares(const std::string& name, double sum_squares, double count);
  // Every metric combined over the runs so far, in the order they were first recorded; with `worse`, each
  // one's bad direction is recorded there too.
  Metrics combined(std::map<std::string, Worse>* worse = nullptr) const;

 private:
  struct Entry {
    std::string name;
    OverRuns rule;
    Worse worse;
    std::vector<double> values;             // one per run (all rules but kPooledRms)
    double sum_squares = 0.0, count = 0.0;  // kPooledRms
  };
  Entry& entry(const std::string& name, OverRuns rule, Worse worse);
  std::vector<Entry> entries_;
};

// √(sum_squares / count), 0 without terms.
double rms(double sum_squares, double count);

}  // namespace compliant
