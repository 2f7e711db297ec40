// LatencyHistogram: percentiles, max, mean and overflow of known samples.
#include <gtest/gtest.h>

#include "compliant/runtime/timing_stats.hpp"

namespace compliant {
namespace {

TEST(LatencyHistogram, PercentilesOfKnownSamples) {
  LatencyHistogram h(1000, 5000);                       // 1 µs bins up to 5 ms
  for (int us = 1000; us >= 1; --us) h.add(us * 1000);  // 1..1000 µs, in reverse order
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.percentile(50), 500'000);
  EXPECT_EQ(h.percentile(99), 990'000);
  EXPECT_EQ(h.percentile(100), 1'000'000);
  EXPECT_EQ(h.percentile(0), 1000);  // rank 1: the smallest
  EXPECT_EQ(h.max(), 1'000'000);
  EXPECT_EQ(h.min(), 1000);
  EXPECT_DOUBLE_EQ(h.mean(), 500'500.0);
  const TimingSummary s = h.summary();
  EXPECT_DOUBLE_EQ(s.p50, 500e-6);
  EXPECT_DOUBLE_EQ(s.p99, 990e-6);
  EXPECT_DOUBLE_EQ(s.max, 1000e-6);
}

TEST(LatencyHistogram, SkewedDistribution) {
  LatencyHistogram h(1000, 100);
  for (int i = 0; i < 98; ++i) h.add(10'000);
  h.add(50'000);
  h.add(70'000);
  EXPECT_EQ(h.percentile(50), 10'000);
  EXPECT_EQ(h.percentile(98), 10'000);
  EXPECT_EQ(h.percentile(99), 50'000);
  EXPECT_EQ(h.max(), 70'000);
}

TEST(LatencyHistogram, OverflowReportsTheExactMax) {
  LatencyHistogram h(1000, 10);  // range 10 µs
  h.add(5'000);
  h.add(123'456);
  EXPECT_EQ(h.overflowCount(), 1u);
  EXPECT_EQ(h.percentile(100), 123'456);
  EXPECT_EQ(h.percentile(50), 5'000);
  EXPECT_EQ(h.max(), 123'456);
}

TEST(LatencyHistogram, SubBinValuesAreClampedToTheObservedRange) {
  LatencyHistogram h(1000, 10);
  h.add(1'700);
  EXPECT_EQ(h.percentile(50), 1'700);  // bin edge 1000 clamped to min
  h.add(-5);                           // counts as 0
  EXPECT_EQ(h.min(), 0);
}

TEST(LatencyHistogram, EmptyAndClear) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(99), 0);
  EXPECT_EQ(h.max(), 0);
  h.add(42'000);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.max(), 0);
  EXPECT_THROW(LatencyHistogram(0, 10), compliant::InvalidArgument);
  EXPECT_THROW(LatencyHistogram(1000, 0), compliant::InvalidArgument);
}

}  // namespace
}  // namespace compliant
