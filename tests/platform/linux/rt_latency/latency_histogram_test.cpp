// LatencyHistogram: whole-us samples, percentiles by rank, overflow and merging.
#include "gimbal/tools/rt_latency/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace {

using gimbal::tools::rt_latency::LatencyHistogram;

TEST(LatencyHistogram, PercentilesByRank) {
  LatencyHistogram h(100);
  for (std::uint64_t v = 1; v <= 100; ++v) {
    h.add_us(v - 1);  // 0..99, one each
  }
  EXPECT_EQ(h.percentile_us(50.0), 49U);
  EXPECT_EQ(h.percentile_us(99.0), 98U);
  EXPECT_EQ(h.percentile_us(100.0), 99U);
  EXPECT_DOUBLE_EQ(h.mean_us(), 49.5);
}

TEST(LatencyHistogram, OverflowKeepsTheExactMax) {
  LatencyHistogram h(10);
  for (int i = 0; i < 9; ++i) {
    h.add_us(3);
  }
  h.add_us(4321);
  EXPECT_EQ(h.overflow, 1U);
  EXPECT_EQ(h.max_us, 4321U);
  EXPECT_EQ(h.percentile_us(90.0), 3U);
  EXPECT_EQ(h.percentile_us(91.0), 4321U);
}

TEST(LatencyHistogram, MergeAddsCountsAndKeepsExtremes) {
  LatencyHistogram a(10);
  LatencyHistogram b(20);
  a.add_us(5);
  b.add_us(2);
  b.add_us(15);
  a.merge(b);
  EXPECT_EQ(a.counts_us.size(), 20U);
  EXPECT_EQ(a.count, 3U);
  EXPECT_EQ(a.min_us, 2U);
  EXPECT_EQ(a.max_us, 15U);
  EXPECT_EQ(a.counts_us[15], 1U);
  LatencyHistogram empty;
  a.merge(empty);
  EXPECT_EQ(a.count, 3U);
  EXPECT_EQ(empty.percentile_us(50.0), 0U);
}

}  // namespace
