// parse_cyclictest_histogram() on output captured from cyclictest 2.40 on this machine:
// data/cyclictest_t1_p80_i500_l2000_h400.txt (cyclictest -t1 -p80 -i500 -l2000 -m -q -h 400
// -a 0) and data/cyclictest_t2_p80_i500_l300_h50.txt (-t2 ... -l300 -h 50, two columns).
#include "gimbal/tools/rt_latency/cyclictest_output.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace {

using gimbal::tools::rt_latency::parse_cyclictest_histogram;

std::string read_data(const std::string& name) {
  std::ifstream f(std::string(GIMBAL_RT_LATENCY_DATA) + "/" + name);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(CyclictestOutput, ParsesTheCapturedSingleThreadRun) {
  const std::string text = read_data("cyclictest_t1_p80_i500_l2000_h400.txt");
  ASSERT_FALSE(text.empty());
  const auto r = parse_cyclictest_histogram(text);
  ASSERT_TRUE(r.has_value()) << r.error();
  ASSERT_EQ(r->size(), 1U);
  const auto& h = r->front();
  EXPECT_EQ(h.counts_us.size(), 400U);
  EXPECT_EQ(h.count, 2000U);  // # Total 1991 + 9 overflows = -l2000
  EXPECT_EQ(h.overflow, 9U);
  EXPECT_EQ(h.min_us, 11U);
  EXPECT_EQ(h.max_us, 9901U);
  EXPECT_DOUBLE_EQ(h.mean_us(), 49.0);
  EXPECT_EQ(h.counts_us[11], 1U);
  EXPECT_EQ(h.counts_us[17], 2U);
  EXPECT_EQ(h.percentile_us(0.0), 11U);
  EXPECT_EQ(h.percentile_us(100.0), 9901U);  // in the overflow: the exact max
  EXPECT_LE(h.percentile_us(50.0), h.percentile_us(99.0));
}

TEST(CyclictestOutput, ParsesOneHistogramPerThread) {
  const auto r = parse_cyclictest_histogram(read_data("cyclictest_t2_p80_i500_l300_h50.txt"));
  ASSERT_TRUE(r.has_value()) << r.error();
  ASSERT_EQ(r->size(), 2U);
  EXPECT_EQ((*r)[0].count, 300U);
  EXPECT_EQ((*r)[1].count, 300U);
  EXPECT_EQ((*r)[0].overflow, 5U);
  EXPECT_EQ((*r)[1].overflow, 28U);
  EXPECT_EQ((*r)[0].max_us, 287U);
  EXPECT_EQ((*r)[1].min_us, 30U);
}

const char* const kSmall =
    "# /dev/cpu_dma_latency set to 0us\n"
    "# Histogram\n"
    "000000 000000\n"
    "000001 000003\n"
    "000002 000001\n"
    "# Total: 000000004\n"
    "# Min Latencies: 00001\n"
    "# Avg Latencies: 00002\n"
    "# Max Latencies: 00007\n"
    "# Histogram Overflows: 00001\n"
    "# Histogram Overflow at cycle number:\n"
    "# Thread 0: 00004\n";

TEST(CyclictestOutput, WorkedSmallExample) {
  const auto r = parse_cyclictest_histogram(kSmall);
  ASSERT_TRUE(r.has_value()) << r.error();
  const auto& h = r->front();
  EXPECT_EQ(h.count, 5U);
  EXPECT_EQ(h.percentile_us(50.0), 1U);  // rank 3 of 0,1,1,1,2,(7)
  EXPECT_EQ(h.percentile_us(80.0), 2U);  // rank 4
  EXPECT_EQ(h.percentile_us(99.0), 7U);  // rank 5: the overflowed sample
  EXPECT_DOUBLE_EQ(h.sum_us, 10.0);
}

TEST(CyclictestOutput, RefusesOutputWithoutAHistogramOrWithBrokenLines) {
  const std::string summary_only =
      "T: 0 ( 1234) P:80 I:500 C:   2000 Min:     11 Act:   40 Avg:   49 Max:    9901\n";
  EXPECT_FALSE(parse_cyclictest_histogram(summary_only).has_value());
  EXPECT_FALSE(parse_cyclictest_histogram("").has_value());
  std::string gap = kSmall;
  gap.replace(gap.find("000001 000003"), 6, "000005");  // buckets out of order
  EXPECT_FALSE(parse_cyclictest_histogram(gap).has_value());
  std::string wrong_total = kSmall;
  wrong_total.replace(wrong_total.find("000000004"), 9, "000000009");
  const auto r = parse_cyclictest_histogram(wrong_total);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("# Total says 9"), std::string::npos) << r.error();
  std::string no_max = kSmall;
  no_max.erase(no_max.find("# Max"), std::string("# Max Latencies: 00007\n").size());
  EXPECT_FALSE(parse_cyclictest_histogram(no_max).has_value());
}

}  // namespace
