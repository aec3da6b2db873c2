// INS silent and INS invalid: detection, flag (and its hold), event counter, the coast
// reaction and recovery; plus the config check, reset and time going backwards.
#include <gtest/gtest.h>

#include <limits>

#include "health_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::good_slow;
using test::kMs;

TEST(HealthConfigCheck, RefusesZeroCountsAndBadLimitsAndKeepsTheOldConfig) {
  HealthMonitor h;
  HealthConfig bad;
  bad.dtg_fatal_consecutive = 0;
  EXPECT_FALSE(h.configure(bad));
  bad = HealthConfig{};
  bad.divergence_nis = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(h.configure(bad));
  bad = HealthConfig{};
  bad.max_attitude_sigma_rad = 0.0;
  EXPECT_FALSE(h.configure(bad));
  bad = HealthConfig{};
  bad.ins_timeout_ns = 0;
  EXPECT_FALSE(h.configure(bad));
  EXPECT_EQ(h.config().dtg_fatal_consecutive, HealthConfig{}.dtg_fatal_consecutive);
  HealthConfig good;
  good.ins_timeout_ns = 20 * kMs;
  EXPECT_TRUE(h.configure(good));
  EXPECT_EQ(h.config().ins_timeout_ns, 20 * kMs);
}

TEST(HealthInsSilent, NoSampleSinceStartForTheTimeoutIsSilent) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(1000 * kMs);
  s.ins_seen = false;
  h.on_slow(s);  // the timeout starts here
  EXPECT_FALSE(h.flags().ins_silent);
  s.now_ns = 1100 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().ins_silent);  // exactly the timeout: not yet
  s.now_ns = 1101 * kMs;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().ins_silent);
  EXPECT_TRUE(h.reactions().estimator_coast);
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_EQ(h.counters().ins_silent_events, 1U);
}

TEST(HealthInsSilent, LastSampleOlderThanTheTimeoutIsOneEventAndRecoversWithAHeldFlag) {
  HealthMonitor h;
  h.on_slow(good_slow(100 * kMs));
  SlowHealthSample s = good_slow(200 * kMs);
  s.ins_last_rx_ns = 99 * kMs;  // 101 ms old
  h.on_slow(s);
  EXPECT_TRUE(h.flags().ins_silent);
  s.now_ns = 300 * kMs;
  h.on_slow(s);  // still silent: the same event
  EXPECT_EQ(h.counters().ins_silent_events, 1U);
  h.on_slow(good_slow(400 * kMs));  // a sample arrived
  EXPECT_FALSE(h.reactions().estimator_coast);
  EXPECT_TRUE(h.flags().ins_silent);  // held for flag_hold_ns after the last silent sample
  h.on_slow(good_slow(1299 * kMs));
  EXPECT_TRUE(h.flags().ins_silent);
  h.on_slow(good_slow(1300 * kMs));
  EXPECT_FALSE(h.flags().ins_silent);
  SlowHealthSample again = good_slow(1500 * kMs);
  again.ins_last_rx_ns = 1300 * kMs;
  h.on_slow(again);
  EXPECT_EQ(h.counters().ins_silent_events, 2U);
}

TEST(HealthInsSilent, AReceiveTimeAfterNowIsNotSilent) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(500 * kMs);
  s.ins_last_rx_ns = 900 * kMs;  // another time base or a bad caller: age taken as 0
  h.on_slow(s);
  s.now_ns = 501 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().ins_silent);
  EXPECT_FALSE(h.reactions().estimator_coast);
}

TEST(HealthInsInvalid, AttitudeOrRatesBitClearIsInvalidAndCoasts) {
  for (int which = 0; which < 2; ++which) {
    HealthMonitor h;
    h.on_slow(good_slow(100 * kMs));
    SlowHealthSample s = good_slow(200 * kMs);
    (which == 0 ? s.ins_attitude_valid : s.ins_rates_valid) = false;
    h.on_slow(s);
    EXPECT_TRUE(h.flags().ins_invalid) << which;
    EXPECT_FALSE(h.flags().ins_silent);
    EXPECT_TRUE(h.reactions().estimator_coast);
    EXPECT_FALSE(h.reactions().fatal);
    EXPECT_EQ(h.counters().ins_invalid_events, 1U);
    s.now_ns = 300 * kMs;
    h.on_slow(s);
    EXPECT_EQ(h.counters().ins_invalid_events, 1U);
    h.on_slow(good_slow(400 * kMs));
    EXPECT_FALSE(h.reactions().estimator_coast);
    EXPECT_TRUE(h.flags().ins_invalid);  // held
    h.on_slow(good_slow(1300 * kMs));
    EXPECT_FALSE(h.flags().ins_invalid);
  }
}

TEST(HealthInsInvalid, StaleBitsOfASilentInsAreNotReportedAsInvalid) {
  HealthMonitor h;
  h.on_slow(good_slow(100 * kMs));
  SlowHealthSample s = good_slow(400 * kMs);
  s.ins_last_rx_ns = 100 * kMs;
  s.ins_attitude_valid = false;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().ins_silent);
  EXPECT_FALSE(h.flags().ins_invalid);
}

TEST(HealthTime, GoingBackwardsIsCountedAndNeitherCrashesNorRaisesAFault) {
  HealthMonitor h;
  h.on_slow(good_slow(1000 * kMs));
  h.on_slow(good_slow(10 * kMs));  // INS rx 5 ms before a time earlier than the last
  EXPECT_EQ(h.time_regressions(), 1U);
  EXPECT_FALSE(h.flags().ins_silent);
  h.on_inner(test::good_inner(1000 * kMs));
  h.on_inner(test::good_inner(0));
  h.on_estimator(test::good_est(5 * kMs));
  h.on_estimator(test::good_est(4 * kMs));
  EXPECT_EQ(h.time_regressions(), 3U);
  EXPECT_FALSE(h.flags().dtg_fault || h.flags().est_divergence || h.reactions().fatal);
}

TEST(HealthReset, ClearsFlagsCountersAndTheLatchButKeepsTheConfig) {
  HealthMonitor h;
  HealthConfig cfg;
  cfg.dtg_fatal_consecutive = 2;
  ASSERT_TRUE(h.configure(cfg));
  InnerHealthSample s = test::good_inner(kMs);
  s.dtg_valid = false;
  h.on_inner(s);
  s.now_ns = 2 * kMs;
  h.on_inner(s);
  ASSERT_TRUE(h.reactions().fatal);
  h.reset();
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_FALSE(h.flags().dtg_fault);
  EXPECT_EQ(h.counters().dtg_fault_events, 0U);
  EXPECT_EQ(h.config().dtg_fatal_consecutive, 2U);
}

}  // namespace
}  // namespace gimbal::fw
