#include "tune_capture.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <limits>
#include <sstream>
#include <string>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"

namespace gimbal::tunecli {
namespace {

namespace can = drivers::can;

/// A candump line of a sample frame (counter given) at time_us.
template <class M>
std::string line(std::uint64_t time_us, std::uint8_t counter, double value) {
  M m;
  m.excitation_N_m = value * 0.001;
  m.torque_N_m = value * 0.01;
  m.gyro_rate_rad_s = value * 1e-3;
  m.joint_rate_rad_s = 0.0;
  const can::RawFrame f = can::encode(m, counter);
  std::string hex;
  for (std::uint8_t b : f.data) {
    hex += fmt::format("{:02X}", b);
  }
  return fmt::format("({}.{:06}) can0 {:03X}#{}\n", time_us / 1000000, time_us % 1000000, M::kId,
                     hex);
}

/// n samples of the elevation at 2 kHz from t0, value k at sample k, skipping `skip`.
std::string el_run(std::uint64_t t0_us, int n, int skip_from = -1, int skip_count = 0) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    if (k >= skip_from && k < skip_from + skip_count) {
      continue;
    }
    s += line<can::TuneSampleEl>(t0_us + 500U * static_cast<std::uint64_t>(k),
                                 static_cast<std::uint8_t>(k % 15), static_cast<double>(k));
  }
  return s;
}

TEST(TuneCapture, GathersOneAxisRunInOrder) {
  std::istringstream in(el_run(1'000'000, 200));
  auto c = read_tune_capture(in);
  ASSERT_TRUE(c.has_value()) << c.error();
  ASSERT_EQ(c->runs.size(), 1U);
  const TuneSeries& r = c->runs[0];
  EXPECT_EQ(r.axis, TuneAxisName::kElevation);
  ASSERT_EQ(r.size(), 200U);
  EXPECT_EQ(r.lost, 0U);
  EXPECT_NEAR(r.torque_N_m[150], 1.5, 0.002);
  EXPECT_NEAR(r.start_s, 1.0, 1e-9);
}

TEST(TuneCapture, LostFramesAreFilledAndCounted) {
  std::istringstream in(el_run(0, 200, 100, 3));
  auto c = read_tune_capture(in);
  ASSERT_TRUE(c.has_value()) << c.error();
  const TuneSeries& r = c->runs.at(0);
  ASSERT_EQ(r.size(), 200U);  // the three lost ones filled: the sampling stays uniform
  EXPECT_EQ(r.lost, 3U);
  EXPECT_NEAR(r.torque_N_m[101], 1.01, 0.003);  // on the line between samples 99 and 103
  EXPECT_NEAR(r.torque_N_m[150], 1.5, 0.002);   // and after them in step again
}

// A loop stall of 20 ticks (the counter shows 20 mod 15 = 5): the time stamps, given the inner
// period, add the 15 the counter's modulus hides, so the samples after it stay on the grid.
TEST(TuneCapture, AStallLongerThanTheCounterIsPlacedByTheTimeStamps) {
  const std::string s = el_run(0, 200, 100, 20);
  std::istringstream with_period(s);
  auto c = read_tune_capture(with_period, {.sample_period_s = 500e-6});
  ASSERT_TRUE(c.has_value()) << c.error();
  const TuneSeries& r = c->runs.at(0);
  ASSERT_EQ(r.size(), 200U);
  EXPECT_EQ(r.lost, 20U);
  EXPECT_NEAR(r.torque_N_m[150], 1.5, 0.002);
  // Without the period the counters alone cannot see the 15: 5 fewer samples, and the ones
  // after the stall 15 places early (what the period is there to prevent).
  std::istringstream counters_only(s);
  auto d = read_tune_capture(counters_only);
  ASSERT_TRUE(d.has_value()) << d.error();
  EXPECT_EQ(d->runs.at(0).lost, 5U);
  EXPECT_EQ(d->runs.at(0).size(), 185U);
}

// Frames held in a queue and sent together (samples 100..106 stamped at 106's time: 7 periods
// after 99, then none): within half the counter's modulus the counter decides, so no sample
// moves.
TEST(TuneCapture, FramesSentInABurstStayInPlace) {
  std::string s;
  for (int k = 0; k < 200; ++k) {
    const int sent_at = (k >= 100 && k <= 106) ? 106 : k;
    s += line<can::TuneSampleEl>(10'000 + 500U * static_cast<std::uint64_t>(sent_at),
                                 static_cast<std::uint8_t>(k % 15), static_cast<double>(k));
  }
  std::istringstream in(s);
  auto c = read_tune_capture(in, {.sample_period_s = 500e-6});
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->runs.at(0).lost, 0U);
  ASSERT_EQ(c->runs.at(0).size(), 200U);
  EXPECT_NEAR(c->runs.at(0).torque_N_m[103], 1.03, 0.002);
}

TEST(TuneCapture, ABadSamplePeriodIsRefused) {
  for (double p :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::istringstream in(el_run(0, 100));
    EXPECT_FALSE(read_tune_capture(in, {.sample_period_s = p}).has_value()) << p;
  }
}

TEST(TuneCapture, ADuplicateFrameIsDroppedAndCounted) {
  std::string s = el_run(0, 100);
  s += line<can::TuneSampleEl>(50'000, 99 % 15, 99.0);  // sample 99 again
  s += line<can::TuneSampleEl>(50'500, 100 % 15, 100.0);
  std::istringstream in(s);
  auto c = read_tune_capture(in);
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->runs.at(0).duplicates, 1U);
  EXPECT_EQ(c->runs.at(0).size(), 101U);
}

TEST(TuneCapture, ACorruptFrameCountsAsLostNotAsData) {
  std::string s = el_run(0, 100);
  std::string bad = line<can::TuneSampleEl>(50'000, 100 % 15, 100.0);
  bad[bad.find('#') + 5] = bad[bad.find('#') + 5] == '0' ? '1' : '0';  // a data bit: CRC fails
  s += bad;
  s += line<can::TuneSampleEl>(50'500, 101 % 15, 101.0);
  std::istringstream in(s);
  auto c = read_tune_capture(in);
  ASSERT_TRUE(c.has_value()) << c.error();
  const TuneSeries& r = c->runs.at(0);
  EXPECT_EQ(r.bad_frames, 1U);
  EXPECT_EQ(r.lost, 1U);
  EXPECT_EQ(r.size(), 102U);
}

TEST(TuneCapture, ASilenceSplitsRunsAndAxesAreKeptApart) {
  std::string s = el_run(0, 100) + el_run(1'000'000, 100);
  for (int k = 0; k < 80; ++k) {
    s += line<can::TuneSampleAz>(3'000'000 + 500U * static_cast<std::uint64_t>(k),
                                 static_cast<std::uint8_t>(k % 15), 1.0);
  }
  std::istringstream in(s);
  auto c = read_tune_capture(in);
  ASSERT_TRUE(c.has_value()) << c.error();
  ASSERT_EQ(c->runs.size(), 3U);
  EXPECT_EQ(c->runs[2].axis, TuneAxisName::kAzimuth);
  EXPECT_EQ(c->runs[2].size(), 80U);
}

TEST(TuneCapture, ACaptureWithoutTuningFramesIsRefusedWithWhatItHeld) {
  std::istringstream in(
      "(1.000000) can0 300#0011223344556677\n(1.000500) can0 301#0011223344556677\nnot a line\n");
  auto c = read_tune_capture(in);
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("no tuning run in the capture: 2 data frames, 0 of them"),
            std::string::npos)
      << c.error();
}

TEST(TuneCapture, AMissingFileIsAnError) {
  auto c = read_tune_capture_file("/nonexistent/capture.log");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("cannot be opened"), std::string::npos);
}

}  // namespace
}  // namespace gimbal::tunecli
