// LatencyHistogram: timing statistics of the loop (compute time, period, wake-up latency) without
// allocating in the loop. Fixed-width bins preallocated at construction; exact min, max and mean; values
// beyond the last bin fall into an overflow bin (their percentile is reported as the exact max).
#pragma once

#include "compliant/core/error.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace compliant {

// Summary in seconds, for reports.
struct TimingSummary {
  std::uint64_t count = 0;
  double mean = 0.0, p50 = 0.0, p99 = 0.0, max = 0.0, min = 0.0;  // [s]
};

class LatencyHistogram {
 public:
  // ---- Non-real-time ----
  // `bins` bins of `bin_width_ns` [ns] each from 0, plus an overflow bin. Throws InvalidArgument
  // for a non-positive width or zero bins.
  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000, std::size_t bins = 20000);

  // ---- Real-time safe ----
  // Adds one sample [ns]; negative values count as 0.
  void add(std::int64_t ns);
  void clear();

  // ---- Queries (not concurrently with add) ----
  std::uint64_t count() const { return count_; }
  std::int64_t max() const { return count_ ? max_ : 0; }                                                  // [ns]
  std::int64_t min() const { return count_ ? min_ : 0; }                                                  // [ns]
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }  // [ns]
  // The p-th percentile (p in [0, 100]) [ns]: the lower edge of the bin holding the sample of rank
  // ceil(p/100 · count) (rank ≥ 1), clamped to [min, max]. Exact for samples on bin edges.
  std::int64_t percentile(double p) const;
  std::int64_t binWidth() const { return width_; }
  std::uint64_t overflowCount() const { return counts_.back(); }
  TimingSummary summary() const;

 private:
  std::int64_t width_;
  std::vector<std::uint64_t> counts_;  // bins + 1 (overflow)
  std::uint64_t count_ = 0;
  std::int64_t sum_ = 0;
  std::int64_t max_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t min_ = std::numeric_limits<std::int64_t>::max();
};

}  // namespace compliant
