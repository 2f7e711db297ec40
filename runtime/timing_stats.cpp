#include "compliant/runtime/timing_stats.hpp"

#include "compliant/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace compliant {

LatencyHistogram::LatencyHistogram(std::int64_t bin_width_ns, std::size_t bins) : width_(bin_width_ns) {
  if (bin_width_ns <= 0) {
    throw InvalidArgument("LatencyHistogram: bin width: expected > 0 ns, got " + std::to_string(bin_width_ns));
  }
  if (bins == 0) throw InvalidArgument("LatencyHistogram: bins: expected >= 1, got 0");
  counts_.assign(bins + 1, 0);
}

void LatencyHistogram::add(std::int64_t ns) {
  ns = std::max<std::int64_t>(ns, 0);
  const auto bin = static_cast<std::size_t>(ns / width_);
  ++counts_[std::min(bin, counts_.size() - 1)];
  ++count_;
  sum_ += ns;
  max_ = std::max(max_, ns);
  min_ = std::min(min_, ns);
}

void LatencyHistogram::clear() {
  std::fill(counts_.begin(), counts_.end(), 0);
  count_ = 0;
  sum_ = 0;
  max_ = std::numeric_limits<std::int64_t>::min();
  min_ = std::numeric_limits<std::int64_t>::max();
}

std::int64_t LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0;
  p = std::clamp(p, 0.0, 100.0);
  const auto rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count_) - 1e-9)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b + 1 < counts_.size(); ++b) {
    seen += counts_[b];
    if (seen >= rank) return std::clamp(static_cast<std::int64_t>(b) * width_, min_, max_);
  }
  return max_;  // in the overflow bin
}

TimingSummary LatencyHistogram::summary() const {
  TimingSummary s;
  s.count = count_;
  s.mean = mean() * 1e-9;
  s.p50 = static_cast<double>(percentile(50.0)) * 1e-9;
  s.p99 = static_cast<double>(percentile(99.0)) * 1e-9;
  s.max = static_cast<double>(max()) * 1e-9;
  s.min = static_cast<double>(min()) * 1e-9;
  return s;
}

}  // namespace compliant
