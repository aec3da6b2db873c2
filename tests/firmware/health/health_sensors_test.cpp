// DTG and encoder faults (flag, events, N consecutive -> fatal, latch, acknowledgement),
// scheduler overruns and torque saturation.
#include <gtest/gtest.h>

#include "health_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::good_inner;
using test::good_slow;
using test::kMs;

InnerHealthSample dtg_bad(std::uint64_t now_ns, std::uint32_t driver_run = 0) {
  InnerHealthSample s = good_inner(now_ns);
  s.dtg_valid = false;
  s.dtg_consecutive_invalid = driver_run;
  return s;
}

InnerHealthSample enc_bad(std::uint64_t now_ns) {
  InnerHealthSample s = good_inner(now_ns);
  s.encoders_valid = false;
  return s;
}

TEST(HealthDtg, AnInvalidSampleRaisesTheFlagOnceAndItIsHeld) {
  HealthMonitor h;
  h.on_inner(dtg_bad(1 * kMs));
  h.on_inner(dtg_bad(2 * kMs));
  EXPECT_TRUE(h.flags().dtg_fault);
  EXPECT_EQ(h.counters().dtg_fault_events, 1U);
  EXPECT_FALSE(h.reactions().fatal);
  h.on_inner(good_inner(3 * kMs));
  EXPECT_TRUE(h.flags().dtg_fault);
  h.on_inner(good_inner(1001 * kMs));
  EXPECT_TRUE(h.flags().dtg_fault);
  h.on_inner(good_inner(1002 * kMs));
  EXPECT_FALSE(h.flags().dtg_fault);
  h.on_inner(dtg_bad(1003 * kMs));
  EXPECT_EQ(h.counters().dtg_fault_events, 2U);
}

TEST(HealthDtg, TenConsecutiveInvalidSamplesAreFatalAtOnce) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 9; ++i) {
    h.on_inner(dtg_bad(i * kMs));
  }
  EXPECT_FALSE(h.reactions().fatal);
  h.on_inner(dtg_bad(10 * kMs));
  EXPECT_TRUE(h.reactions().fatal);
  EXPECT_STREQ(h.reactions().fatal_reason, kFatalDtg);
  EXPECT_EQ(h.counters().dtg_fatal_events, 1U);
  EXPECT_TRUE(h.fatal_cause_active());
  h.on_inner(dtg_bad(11 * kMs));
  EXPECT_EQ(h.counters().dtg_fatal_events, 1U);
}

TEST(HealthDtg, TheDriversConsecutiveCountAlsoDecides) {
  HealthMonitor h;
  h.on_inner(dtg_bad(1 * kMs, 9));
  EXPECT_FALSE(h.reactions().fatal);
  h.on_inner(dtg_bad(2 * kMs, 10));  // the driver rejected frames between our ticks
  EXPECT_TRUE(h.reactions().fatal);
}

TEST(HealthDtg, AValidSampleRestartsTheRun) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 9; ++i) {
    h.on_inner(dtg_bad(i * kMs));
  }
  h.on_inner(good_inner(10 * kMs));
  for (std::uint64_t i = 11; i <= 19; ++i) {
    h.on_inner(dtg_bad(i * kMs));
  }
  EXPECT_FALSE(h.reactions().fatal);
}

TEST(HealthDtg, FatalStaysLatchedUntilAcknowledgedWithTheCauseGone) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 10; ++i) {
    h.on_inner(dtg_bad(i * kMs));
  }
  h.acknowledge_fatal();  // cause still present: kept
  EXPECT_TRUE(h.reactions().fatal);
  h.on_inner(good_inner(11 * kMs));
  EXPECT_TRUE(h.reactions().fatal);  // latched
  EXPECT_FALSE(h.fatal_cause_active());
  h.acknowledge_fatal();
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_EQ(h.reactions().fatal_reason, nullptr);
  EXPECT_EQ(h.counters().fatal_acknowledged, 1U);
}

TEST(HealthDtg, SamplesWhileDriversAreNotReadyAreNotJudged) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 50; ++i) {
    InnerHealthSample s = dtg_bad(i * kMs, static_cast<std::uint32_t>(i));
    s.encoders_valid = false;
    s.drivers_ready = false;
    h.on_inner(s);
  }
  EXPECT_FALSE(h.flags().dtg_fault || h.flags().encoder_fault || h.reactions().fatal);
  EXPECT_EQ(h.counters().dtg_fault_events, 0U);
}

TEST(HealthDtg, FaultsTheDriverCountedWithoutAnInvalidTickRaiseAnEvent) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  s.dtg_faults_total = 5;  // the first sample only sets the base
  h.on_inner(good_inner(99 * kMs));
  h.on_slow(s);
  EXPECT_FALSE(h.flags().dtg_fault);
  s.now_ns = 200 * kMs;
  s.dtg_faults_total = 7;
  h.on_slow(s);
  EXPECT_TRUE(h.flags().dtg_fault);
  EXPECT_EQ(h.counters().dtg_fault_events, 1U);
  // Seen by the inner tick as well: not counted twice.
  h.on_inner(dtg_bad(250 * kMs));
  s.now_ns = 300 * kMs;
  s.dtg_faults_total = 8;
  h.on_slow(s);
  EXPECT_EQ(h.counters().dtg_fault_events, 1U);  // one episode, not counted twice
}

TEST(HealthEncoder, NotJudgedUntilValidOnceThenTwentyConsecutiveAreFatal) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 100; ++i) {
    h.on_inner(enc_bad(i * kMs));  // waiting for the index
  }
  EXPECT_FALSE(h.flags().encoder_fault || h.reactions().fatal);
  h.on_inner(good_inner(101 * kMs));
  for (std::uint64_t i = 1; i <= 19; ++i) {
    h.on_inner(enc_bad((101 + i) * kMs));
  }
  EXPECT_TRUE(h.flags().encoder_fault);
  EXPECT_EQ(h.counters().encoder_fault_events, 1U);
  EXPECT_FALSE(h.reactions().fatal);
  h.on_inner(enc_bad(121 * kMs));
  EXPECT_TRUE(h.reactions().fatal);
  EXPECT_STREQ(h.reactions().fatal_reason, kFatalEncoder);
  EXPECT_EQ(h.counters().encoder_fatal_events, 1U);
  h.on_inner(good_inner(122 * kMs));
  h.acknowledge_fatal();
  EXPECT_FALSE(h.reactions().fatal);
  EXPECT_TRUE(h.flags().encoder_fault);  // held 1 s after the last invalid sample (121 ms)
  h.on_inner(good_inner(1121 * kMs));
  EXPECT_FALSE(h.flags().encoder_fault);
}

TEST(HealthFatal, TheFirstCauseIsTheReason) {
  HealthMonitor h;
  InnerHealthSample stalled = good_inner(100 * kMs);
  stalled.loop_stalled = true;
  h.on_inner(stalled);
  for (std::uint64_t i = 1; i <= 10; ++i) {
    h.on_inner(dtg_bad(100 * kMs + i));
  }
  EXPECT_STREQ(h.reactions().fatal_reason, kFatalOverrun);
  EXPECT_EQ(h.counters().dtg_fatal_events, 1U);
}

TEST(HealthOverrun, AGrowingTotalIsOneEventPerEpisodeAndTheVerdictIsFatal) {
  HealthMonitor h;
  SlowHealthSample s = good_slow(100 * kMs);
  s.overruns_total = 3;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().overrun);  // the base
  for (std::uint64_t i = 2; i <= 4; ++i) {
    s.now_ns = i * 100 * kMs;
    s.overruns_total += 2;
    h.on_slow(s);
  }
  EXPECT_TRUE(h.flags().overrun);
  EXPECT_EQ(h.counters().overrun_events, 1U);
  EXPECT_FALSE(h.reactions().fatal);
  s.now_ns = 500 * kMs;
  h.on_slow(s);                    // no growth
  EXPECT_TRUE(h.flags().overrun);  // held
  s.now_ns = 1400 * kMs;
  h.on_slow(s);
  EXPECT_FALSE(h.flags().overrun);  // 1 s after the last growth (400 ms)
  s.now_ns = 1500 * kMs;
  s.overruns_total += 1;
  h.on_slow(s);
  EXPECT_EQ(h.counters().overrun_events, 2U);
  EXPECT_FALSE(h.reactions().fatal);  // overruns alone are not fatal
}

TEST(HealthOverrun, TheStallVerdictIsFatalAtTheInnerTickThatSeesItAndClearsWithIt) {
  HealthMonitor h;
  InnerHealthSample s = good_inner(1600 * kMs);
  s.loop_stalled = true;
  h.on_inner(s);  // no slow sample needed: a stalled loop may never reach the health task
  EXPECT_TRUE(h.reactions().fatal);
  EXPECT_STREQ(h.reactions().fatal_reason, kFatalOverrun);
  EXPECT_EQ(h.counters().overrun_fatal_events, 1U);
  h.acknowledge_fatal();
  EXPECT_TRUE(h.reactions().fatal);  // the scheduler still says so
  s.now_ns = 1601 * kMs;
  h.on_inner(s);
  EXPECT_EQ(h.counters().overrun_fatal_events, 1U);  // one episode
  s.now_ns = 1602 * kMs;
  s.loop_stalled = false;
  h.on_inner(s);
  h.acknowledge_fatal();
  EXPECT_FALSE(h.reactions().fatal);
}

TEST(HealthTorqueSaturation, CountsTicksAndHoldsTheFlagPerAxis) {
  HealthMonitor h;
  for (std::uint64_t i = 1; i <= 5; ++i) {
    InnerHealthSample s = good_inner(i * kMs);
    s.torque_sat_az = true;
    s.torque_sat_el = i <= 2;
    h.on_inner(s);
  }
  EXPECT_EQ(h.counters().torque_sat_az_ticks, 5U);
  EXPECT_EQ(h.counters().torque_sat_el_ticks, 2U);
  EXPECT_TRUE(h.flags().torque_sat_az && h.flags().torque_sat_el);
  EXPECT_FALSE(h.reactions().fatal);
  h.on_inner(good_inner(1002 * kMs));  // el last saturated at 2 ms, az at 5 ms
  EXPECT_FALSE(h.flags().torque_sat_el);
  EXPECT_TRUE(h.flags().torque_sat_az);
  h.on_inner(good_inner(1005 * kMs));
  EXPECT_FALSE(h.flags().torque_sat_az);
}

}  // namespace
}  // namespace gimbal::fw
