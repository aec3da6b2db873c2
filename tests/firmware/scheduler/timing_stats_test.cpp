// TimingStats: min/max/mean, histogram buckets, overflow and percentiles.
#include "gimbal/firmware/scheduler/timing_stats.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace {

using gimbal::fw::kHistogramBuckets;
using gimbal::fw::TimingStats;

TEST(TimingStats, EmptyReportsZeros) {
  TimingStats s;
  s.set_bucket_width(100);
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.min_ns, 0U);
  EXPECT_EQ(s.max_ns, 0U);
  EXPECT_EQ(s.mean_ns(), 0.0);
  EXPECT_EQ(s.percentile_ns(50.0), 0U);
}

TEST(TimingStats, MinMaxMeanAndBuckets) {
  TimingStats s;
  s.set_bucket_width(100);
  s.add(250);
  s.add(50);
  s.add(199);
  s.add(100);
  EXPECT_EQ(s.count, 4U);
  EXPECT_EQ(s.min_ns, 50U);
  EXPECT_EQ(s.max_ns, 250U);
  EXPECT_EQ(s.sum_ns, 599U);
  EXPECT_DOUBLE_EQ(s.mean_ns(), 599.0 / 4.0);
  EXPECT_EQ(s.histogram[0], 1U);  // 50
  EXPECT_EQ(s.histogram[1], 2U);  // 100, 199
  EXPECT_EQ(s.histogram[2], 1U);  // 250
  EXPECT_EQ(s.overflow, 0U);
}

TEST(TimingStats, ValuesFromTheLastBucketEdgeOverflow) {
  TimingStats s;
  s.set_bucket_width(10);
  s.add(kHistogramBuckets * 10 - 1);
  s.add(kHistogramBuckets * 10);
  s.add(1'000'000);
  EXPECT_EQ(s.histogram[kHistogramBuckets - 1], 1U);
  EXPECT_EQ(s.overflow, 2U);
  EXPECT_EQ(s.max_ns, 1'000'000U);
}

TEST(TimingStats, PercentileIsTheUpperEdgeOfTheBucketOfTheRank) {
  TimingStats s;
  s.set_bucket_width(1000);
  for (int i = 0; i < 90; ++i) {
    s.add(1500);  // bucket 1
  }
  for (int i = 0; i < 9; ++i) {
    s.add(7200);  // bucket 7
  }
  s.add(9100);  // bucket 9
  EXPECT_EQ(s.percentile_ns(50.0), 2000U);
  EXPECT_EQ(s.percentile_ns(90.0), 2000U);
  EXPECT_EQ(s.percentile_ns(90.5), 8000U);
  EXPECT_EQ(s.percentile_ns(99.0), 8000U);
  EXPECT_EQ(s.percentile_ns(99.5), 9100U);  // bucket 9's edge 10000 is above the exact max
  EXPECT_EQ(s.percentile_ns(100.0), 9100U);
}

TEST(TimingStats, PercentileInTheOverflowIsTheExactMax) {
  TimingStats s;
  s.set_bucket_width(1);
  for (int i = 0; i < 98; ++i) {
    s.add(3);
  }
  s.add(100'000);
  s.add(123'456);
  EXPECT_EQ(s.percentile_ns(98.0), 4U);
  EXPECT_EQ(s.percentile_ns(99.0), 123'456U);
  EXPECT_EQ(s.percentile_ns(100.0), 123'456U);
}

TEST(TimingStats, PercentileClampsItsArgument) {
  TimingStats s;
  s.set_bucket_width(10);
  s.add(5);
  s.add(55);
  EXPECT_EQ(s.percentile_ns(-3.0), 10U);
  EXPECT_EQ(s.percentile_ns(0.0), 10U);
  EXPECT_EQ(s.percentile_ns(250.0), 55U);
  EXPECT_EQ(s.percentile_ns(std::numeric_limits<double>::quiet_NaN()), 10U);
}

TEST(TimingStats, ResetKeepsTheWidthAndZeroWidthIsOne) {
  TimingStats s;
  s.set_bucket_width(0);
  EXPECT_EQ(s.bucket_width_ns, 1U);
  s.set_bucket_width(500);
  s.add(700);
  s.reset();
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.histogram[1], 0U);
  EXPECT_EQ(s.bucket_width_ns, 500U);
  s.add(20);
  EXPECT_EQ(s.min_ns, 20U);  // min restarts after reset
}

}  // namespace
