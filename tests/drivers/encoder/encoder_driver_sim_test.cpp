// The driver decoding the simulated disks at the encoders' maximum speed: angle within the
// count quantization, rate from edge timestamps, every index consistent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "encoder_sim_harness.hpp"

namespace gimbal::drivers::encoder::testing {
namespace {

TEST(EncoderDriverSim, MaxSpeedTrajectoryDecodesWithinHalfACount) {
  Harness h;
  std::array<double, 3> max_err_counts{};
  std::array<double, 3> max_rate_err{};
  int checked = 0;
  h.run_until(h.t_ns() + 2'000'000'000, [&] {
    ASSERT_TRUE(h.last_poll().has_value());
    for (const Joint j : kJoints) {
      const auto i = static_cast<std::size_t>(j);
      const EncoderReading& r = h.driver().reading(j);
      EXPECT_FALSE(r.storm);
      if (!r.valid) {
        continue;  // before this joint's first index
      }
      ++checked;
      max_err_counts[i] = std::max(max_err_counts[i], std::abs(h.error_counts(j)));
      // The rate is the mean over the last poll window: compare with the rate at its middle.
      const double truth = max_speed_rates(h.t_s() - 250e-6)[i];
      // Near a reversal edges are a count apart in time: the rate lags by up to a count over
      // that interval (about 0.2 rad/s here); elsewhere it follows within 0.02 rad/s.
      const double err = std::abs(r.rate_rad_s - truth);
      EXPECT_LT(err, std::abs(truth) > 1.0 ? 0.02 : 0.2) << i << " at " << h.t_s();
      max_rate_err[i] = std::max(max_rate_err[i], err);
    }
  });
  EXPECT_GT(checked, 3000);
  for (const Joint j : kJoints) {
    const auto i = static_cast<std::size_t>(j);
    const EncoderReading& r = h.driver().reading(j);
    EXPECT_TRUE(r.valid) << i;
    EXPECT_TRUE(r.index_seen) << i;
    EXPECT_FALSE(r.fault_since_index) << i;
    // At most one edge is held back (pairing window): half a count of quantization plus it.
    EXPECT_LE(max_err_counts[i], 1.5) << i;
    EXPECT_LT(max_rate_err[i], 0.2) << i;
    const ChannelCounters& c = h.driver().counters(j);
    EXPECT_EQ(c.illegal_no_change + c.illegal_both_lines + c.glitches + c.storms, 0U) << i;
    EXPECT_EQ(c.index_mismatches, 0U) << i;
    EXPECT_GE(c.index_pulses, 2U) << i;
  }
  EXPECT_EQ(h.driver().counters().source_overflows, 0U);
  // 4 revolutions of the base at 40000 counts each.
  EXPECT_GE(h.driver().counters(Joint::kBase).counts_forward, 4U * 40000U - 1U);
}

TEST(EncoderDriverSim, ReportsZeroRateAtStandstillAndWrapsTheBaseAngle) {
  // Base turns half a revolution in 0.25 s (through +-pi), then stops.
  Harness h([](double t_s) -> std::array<double, 3> {
    const double t = std::min(t_s - 1.0, 0.25);
    return {0.3 + 4.0 * kPi * std::max(t, 0.0) - 1e-6, -1.0, 0.2};
  });
  // No index crossed before the start: rotate through the index first.
  h.run_until(h.t_ns() + 150'000'000);
  const EncoderReading& r = h.driver().reading(Joint::kBase);
  EXPECT_TRUE(r.index_seen);
  EXPECT_GT(r.rate_rad_s, 12.0);
  h.run_until(h.t_ns() + 200'000'000);
  EXPECT_EQ(h.driver().reading(Joint::kBase).rate_rad_s, 0.0);
  EXPECT_NEAR(h.error_counts(Joint::kBase), 0.0, 0.5);
  EXPECT_LT(h.driver().reading(Joint::kBase).angle_rad, -kPi + 0.3 + 0.01);
}

TEST(EncoderDriverSim, InitRejectsABadConfigAndPollNeedsInit) {
  sim::SimEncoderSource sim(sim_config());
  EncoderDriverConfig bad = driver_config();
  bad.encoders[1].line_a = bad.encoders[0].line_b;  // one line used twice
  EncoderDriver d1(sim, bad);
  EXPECT_EQ(d1.poll(0).error(), hal::Error::kNotConfigured);
  EXPECT_EQ(d1.init(0).error(), hal::Error::kInvalidArgument);
  EncoderDriverConfig fast = driver_config();
  fast.encoders[2].max_speed_rad_s = 1000.0;  // 1 us pairing window no longer below half an edge
  EncoderDriver d2(sim, fast);
  EXPECT_EQ(d2.init(0).error(), hal::Error::kInvalidArgument);
  EncoderDriverConfig high_line = driver_config();
  high_line.encoders[2].line_index = 9;  // the source has lines 0..8
  EncoderDriver d3(sim, high_line);
  EXPECT_EQ(d3.init(0).error(), hal::Error::kInvalidArgument);
}

}  // namespace
}  // namespace gimbal::drivers::encoder::testing
