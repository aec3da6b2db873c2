// Estimator divergence (NIS run, covariance, attitude sigma, bad values) and its realign
// one-shot; CAN bus-off with rate-limited recovery; CAN receive errors; rejected commands.
#include <gtest/gtest.h>

#include <limits>

#include "health_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::good_est;
using test::good_slow;
using test::kMs;

EstimatorHealthSample high_nis(std::uint64_t now_ns, double nis = 31.0) {
  EstimatorHealthSample s = good_est(now_ns);
  s.nis = nis;
  return s;
}

TEST(HealthDivergence, TenConsecutiveHighNisFusionsAskForOneRealign) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 9; ++i) {
    h.on_estimator(high_nis(i * kMs));
    EXPECT_FALSE(h.reactions().estimator_realign);
  }
  EXPECT_FALSE(h.flags().est_divergence);
  h.on_estimator(high_nis(10 * kMs));
  EXPECT_TRUE(h.reactions().estimator_realign);
  EXPECT_TRUE(h.flags().est_divergence);
  EXPECT_EQ(h.counters().divergence_events, 1U);
  EXPECT_FALSE(h.reactions().fatal);  // realign, not SAFE
  h.on_estimator(high_nis(11 * kMs));
  EXPECT_FALSE(h.reactions().estimator_realign);  // one-shot; the run starts again
  EXPECT_TRUE(h.flags().est_divergence);          // held
  for (std::uint64_t i = 12; i <= 20; ++i) {
    h.on_estimator(high_nis(i * kMs));
  }
  EXPECT_TRUE(h.reactions().estimator_realign);  // still diverging after the realign: again
  EXPECT_EQ(h.counters().divergence_events, 2U);
}

TEST(HealthDivergence, AGoodFusionRestartsTheRunAndTicksWithoutFusionDoNot) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 9; ++i) {
    h.on_estimator(high_nis(i * kMs));
  }
  h.on_estimator(good_est(10 * kMs, /*fused=*/false));  // coasting tick: no attempt
  h.on_estimator(high_nis(11 * kMs));
  EXPECT_TRUE(h.reactions().estimator_realign);
  h.reset();
  for (std::uint64_t i = 1; i <= 9; ++i) {
    h.on_estimator(high_nis(i * kMs));
  }
  h.on_estimator(good_est(10 * kMs));
  for (std::uint64_t i = 11; i <= 19; ++i) {
    h.on_estimator(high_nis(i * kMs));
  }
  EXPECT_EQ(h.counters().divergence_events, 0U);
}

TEST(HealthDivergence, GatedAttemptsAndNaNNisCountAsBadFusions) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 10; ++i) {
    EstimatorHealthSample s = good_est(i * kMs, /*fused=*/false);
    s.gated = true;
    s.nis = (i % 2 == 0) ? std::numeric_limits<double>::quiet_NaN() : 50.0;
    h.on_estimator(s);
  }
  EXPECT_EQ(h.counters().divergence_events, 1U);
  h.reset();
  for (std::uint64_t i = 1; i <= 10; ++i) {
    h.on_estimator(high_nis(i * kMs, std::numeric_limits<double>::quiet_NaN()));
  }
  EXPECT_EQ(h.counters().divergence_events, 1U);
}

TEST(HealthDivergence, UnhealthyCovarianceIsAtOnce) {
  HealthMonitor h;
  EstimatorHealthSample s = good_est(1 * kMs, false);
  s.covariance_healthy = false;
  h.on_estimator(s);
  EXPECT_TRUE(h.reactions().estimator_realign);
  EXPECT_TRUE(h.flags().est_divergence);
  s.now_ns = 2 * kMs;
  h.on_estimator(s);  // still unhealthy: the same episode, no second request
  EXPECT_FALSE(h.reactions().estimator_realign);
  EXPECT_EQ(h.counters().divergence_events, 1U);
  h.on_estimator(good_est(3 * kMs));
  h.on_estimator(good_est(1001 * kMs));
  EXPECT_TRUE(h.flags().est_divergence);  // held 1 s after 2 ms
  h.on_estimator(good_est(1002 * kMs));
  EXPECT_FALSE(h.flags().est_divergence);
}

TEST(HealthDivergence, AttitudeSigmaAboveTheLimitOrNotFiniteIsDivergence) {
  const double bad[] = {0.051, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(), -0.01};
  for (double sigma : bad) {
    for (int axis = 0; axis < 3; ++axis) {
      HealthMonitor h;
      EstimatorHealthSample s = good_est(kMs, false);
      s.attitude_sigma_rad(axis) = sigma;
      h.on_estimator(s);
      EXPECT_TRUE(h.reactions().estimator_realign) << sigma << " axis " << axis;
    }
  }
  HealthMonitor h;
  EstimatorHealthSample s = good_est(kMs, false);
  s.attitude_sigma_rad = est::Vec3(0.05, 0.05, 0.05);  // at the limit: fine
  h.on_estimator(s);
  EXPECT_FALSE(h.flags().est_divergence);
}

TEST(HealthBusOff, RecoversAtOnceThenEveryRetryPeriodAndCountsOneEvent) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  h.on_slow(s);
  s.bus_state = hal::BusState::kBusOff;
  s.bus_off_events = 1;
  s.now_ns = 200 * kMs;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().can_bus_off);
  EXPECT_TRUE(h.reactions().can_recover);
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_EQ(h.counters().bus_off_events, 1U);
  s.now_ns = 250 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.reactions().can_recover);  // 50 ms < bus_off_retry_ns
  s.now_ns = 300 * kMs;
  h.on_slow(s);
  EXPECT_TRUE(h.reactions().can_recover);
  EXPECT_EQ(h.counters().bus_recover_requests, 2U);
  EXPECT_EQ(h.counters().bus_off_events, 1U);
  s.bus_state = hal::BusState::kErrorActive;
  s.now_ns = 400 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.reactions().can_recover);
  EXPECT_TRUE(h.flags().can_bus_off);  // held
  s.now_ns = 1300 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().can_bus_off);
}

TEST(HealthBusOff, ABusOffThatRecoveredBetweenSamplesIsStillAnEvent) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  s.bus_off_events = 4;
  h.on_slow(s);
  s.now_ns = 200 * kMs;
  s.bus_off_events = 5;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().can_bus_off);
  EXPECT_EQ(h.counters().bus_off_events, 1U);
  EXPECT_FALSE(h.reactions().can_recover);  // already error-active again
}

TEST(HealthCanRx, GrowingRejectTotalsOrErrorPassiveRaiseTheFlag) {
  for (int cause = 0; cause < 3; ++cause) {
    HealthMonitor h;
    SlowHealthSample s = good_slow(100 * kMs);
    s.ins_rejected_total = 10;
    s.can_rx_rejected_total = 20;
    h.on_slow(s);
    EXPECT_FALSE(h.flags().can_rx_errors);
    s.now_ns = 200 * kMs;
    s.ins_last_rx_ns = 195 * kMs;
    if (cause == 0) {
      s.ins_rejected_total = 11;
    } else if (cause == 1) {
      s.can_rx_rejected_total = 25;
    } else {
      s.bus_state = hal::BusState::kErrorPassive;
    }
    h.on_slow(s);
    EXPECT_TRUE(h.flags().can_rx_errors) << cause;
    EXPECT_EQ(h.counters().can_rx_error_events, 1U);
    EXPECT_FALSE(h.reactions().estimator_coast || h.reactions().fatal);
    s = good_slow(1200 * kMs);  // totals unchanged, bus error-active again: recovered
    s.ins_rejected_total = cause == 0 ? 11 : 10;
    s.can_rx_rejected_total = cause == 1 ? 25 : 20;
    h.on_slow(s);
    EXPECT_FALSE(h.flags().can_rx_errors) << cause;
  }
}

TEST(HealthCanRx, ATotalGoingDownIsANewBaseNotAFault) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  s.can_rx_rejected_total = 1000;
  s.commands_rejected_total = 9;
  h.on_slow(s);
  s.now_ns = 200 * kMs;
  s.can_rx_rejected_total = 0;
  s.commands_rejected_total = 0;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().can_rx_errors || h.flags().cmd_rejected);
  s.now_ns = 300 * kMs;
  s.can_rx_rejected_total = 1;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().can_rx_errors);
}

TEST(HealthCmdRejected, EachEpisodeOfRejectionsIsOneEventWithAHeldFlag) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  h.on_slow(s);
  for (std::uint64_t i = 2; i <= 3; ++i) {
    s.now_ns = i * 100 * kMs;
    ++s.commands_rejected_total;
    h.on_slow(s);
  }
  EXPECT_TRUE(h.flags().cmd_rejected);
  EXPECT_EQ(h.counters().cmd_rejected_events, 1U);
  EXPECT_FALSE(h.reactions().fatal);
  s.now_ns = 1299 * kMs;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().cmd_rejected);
  s.now_ns = 1300 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().cmd_rejected);
  s.now_ns = 1400 * kMs;
  ++s.commands_rejected_total;
  h.on_slow(s);
  EXPECT_EQ(h.counters().cmd_rejected_events, 2U);
}

}  // namespace
}  // namespace gimbal::fw
