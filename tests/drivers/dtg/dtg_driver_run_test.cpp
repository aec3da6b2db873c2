// DtgDriver in run against scripted frames: scaling and the correction matrix, every fault
// kind rejected and counted, counter wrap and skips, no good sample lost, recovery after N
// consecutive faults.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "scripted_spi.hpp"

namespace gimbal::drivers::dtg {
namespace {

using testing::bytes;
using testing::nop;
using testing::sample;
using testing::ScriptedSpi;

constexpr std::uint64_t kPeriodNs = 500'000;

struct Rig {
  explicit Rig(const DtgDriverConfig& config = {}) : driver(spi, config) {
    t_ns = testing::start_up(spi, driver, 0, 100);
  }
  DtgSample feed(const testing::Bytes& rx, bool bus_error = false) {
    spi.expect({nop(), rx, bus_error});
    t_ns += kPeriodNs;
    return driver.poll(t_ns);
  }
  DtgSample feed(const DataFrame& f) { return feed(bytes(f)); }
  ScriptedSpi spi;
  DtgDriver driver;
  std::uint64_t t_ns = 0;
};

TEST(DtgDriverRun, AppliesScaleAndCorrectionMatrix) {
  DtgDriverConfig config;
  config.correction = {1.001, 0.002, -0.003, 0.999};
  Rig rig(config);
  const DtgSample s = rig.feed(sample(101, 1'000'000, -500'000));
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.counter, 101);
  EXPECT_EQ(s.time_ns, rig.t_ns);
  EXPECT_DOUBLE_EQ(s.dtheta_y_rad, 1.001e-3 - 0.002 * 0.5e-3);
  EXPECT_DOUBLE_EQ(s.dtheta_z_rad, -0.003e-3 - 0.999 * 0.5e-3);
  EXPECT_DOUBLE_EQ(s.rate_y_rad_s, s.dtheta_y_rad / 5e-4);
  EXPECT_DOUBLE_EQ(s.rate_z_rad_s, s.dtheta_z_rad / 5e-4);
  EXPECT_DOUBLE_EQ(s.temperature_c, 25.5);
  EXPECT_EQ(s.samples_lost, 0);
}

struct FaultCase {
  std::string name;
  std::function<void(Rig&)> inject;  // feeds the faulty frame (sample 102's slot)
  std::function<std::uint32_t(const DtgHealth&)> counter;
  std::uint16_t lost_before_103;  // samples_lost reported by the good frame after it
};

testing::Bytes corrupted(DataFrame f) {
  testing::Bytes b = bytes(f);
  b[9] ^= 0x04;
  return b;
}

TEST(DtgDriverRun, EveryFaultKindIsRejectedAndCounted) {
  const std::vector<FaultCase> cases = {
      {"crc", [](Rig& r) { r.feed(corrupted(sample(102, 5))); },
       [](const DtgHealth& h) { return h.crc_errors; }, 1},
      {"all-zero", [](Rig& r) { r.feed(testing::Bytes{}); },
       [](const DtgHealth& h) { return h.all_zero_frames; }, 1},
      {"all-one",
       [](Rig& r) {
         testing::Bytes b{};
         b.fill(0xFF);
         r.feed(b);
       },
       [](const DtgHealth& h) { return h.all_one_frames; }, 1},
      {"marker",
       [](Rig& r) {
         DataFrame f = sample(102);
         f.status = static_cast<std::uint16_t>(f.status & 0x0FFFU);
         r.feed(f);
       },
       [](const DtgHealth& h) { return h.marker_errors; }, 1},
      {"bus", [](Rig& r) { r.feed(bytes(sample(102)), true); },
       [](const DtgHealth& h) { return h.bus_errors; }, 1},
      {"repeated", [](Rig& r) { r.feed(sample(101, 5)); },
       [](const DtgHealth& h) { return h.repeated_samples; }, 1},
      {"not-ready",
       [](Rig& r) {
         DataFrame f = sample(102);
         f.status = static_cast<std::uint16_t>(f.status & ~status::kDataValid);
         r.feed(f);
       },
       [](const DtgHealth& h) { return h.not_ready; }, 0},
      {"over-range", [](Rig& r) { r.feed(sample(102, 5, 0, status::kOverRangeZ)); },
       [](const DtgHealth& h) { return h.over_range; }, 0},
      {"temperature", [](Rig& r) { r.feed(sample(102, 5, 0, status::kTemperatureFault)); },
       [](const DtgHealth& h) { return h.temperature_faults; }, 0},
      {"self-test", [](Rig& r) { r.feed(sample(102, 5, 0, status::kSelfTestFail)); },
       [](const DtgHealth& h) { return h.self_test_failures; }, 0},
      {"config", [](Rig& r) { r.feed(sample(102, 5, 0, status::kConfigMismatch)); },
       [](const DtgHealth& h) { return h.config_mismatches; }, 0},
  };
  for (const FaultCase& c : cases) {
    SCOPED_TRACE(c.name);
    Rig rig;
    ASSERT_TRUE(rig.feed(sample(101, 42, 43)).valid);
    const std::uint32_t before = c.counter(rig.driver.health());
    c.inject(rig);
    EXPECT_EQ(c.counter(rig.driver.health()), before + 1);
    EXPECT_EQ(rig.driver.health().consecutive_faults, 1U);
    EXPECT_EQ(rig.driver.last_good().counter, 101);  // not replaced by the bad frame
    EXPECT_DOUBLE_EQ(rig.driver.last_good().dtheta_y_rad, 42e-9);
    const DtgSample next = rig.feed(sample(103, 7));
    ASSERT_TRUE(next.valid);
    EXPECT_EQ(next.samples_lost, c.lost_before_103);
    EXPECT_EQ(rig.driver.health().consecutive_faults, 0U);
    EXPECT_EQ(rig.driver.state(), DtgState::kRun);
    EXPECT_TRUE(rig.spi.done());
  }
}

TEST(DtgDriverRun, InvalidFrameReturnsAnInvalidSampleWithZeroData) {
  Rig rig;
  const DtgSample s = rig.feed(corrupted(sample(101, 1000, 1000)));
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.dtheta_y_rad, 0.0);
  EXPECT_EQ(s.dtheta_z_rad, 0.0);
}

TEST(DtgDriverRun, CounterWrapIsNotAFault) {
  Rig rig;
  // Skip to 0xFFFE (counted as a skip once), then wrap through 0xFFFF -> 0 -> 1 cleanly.
  ASSERT_TRUE(rig.feed(sample(0xFFFE)).valid);
  const std::uint32_t skipped = rig.driver.health().skipped_samples;
  for (std::uint16_t c : {std::uint16_t{0xFFFF}, std::uint16_t{0}, std::uint16_t{1}}) {
    const DtgSample s = rig.feed(sample(c));
    ASSERT_TRUE(s.valid);
    EXPECT_EQ(s.counter, c);
    EXPECT_EQ(s.samples_lost, 0);
  }
  EXPECT_EQ(rig.driver.health().skipped_samples, skipped);
}

TEST(DtgDriverRun, SkippedSamplesAreCountedAndTheSampleKept) {
  Rig rig;
  const DtgSample s = rig.feed(sample(104, 9));
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.samples_lost, 3);
  EXPECT_EQ(rig.driver.health().skipped_samples, 3U);
  EXPECT_EQ(rig.driver.health().consecutive_faults, 0U);
}

TEST(DtgDriverRun, GarbledCommandIsCountedButTheSampleKept) {
  Rig rig;
  DataFrame f = sample(101, 9);
  f.status = static_cast<std::uint16_t>(f.status | status::kCommandError);
  f.reply_cmd = 0;
  const DtgSample s = rig.feed(f);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(rig.driver.health().command_errors, 1U);
}

TEST(DtgDriverRun, NoGoodSampleIsLostAroundFaults) {
  Rig rig;
  // Good frames carry y = counter; bad ones in between. Every good one must come out once.
  std::int64_t sum_in = 0;
  std::int64_t sum_out = 0;
  std::uint32_t good = 0;
  std::uint16_t c = 101;
  for (int i = 0; i < 60; ++i, ++c) {
    DtgSample s;
    if (i % 3 == 1) {
      s = rig.feed(corrupted(sample(c, c)));
      EXPECT_FALSE(s.valid);
      --c;  // the device re-sends this sample number next time (as if re-read)
    } else {
      s = rig.feed(sample(c, c));
      ASSERT_TRUE(s.valid);
      sum_in += c;
      ++good;
      EXPECT_EQ(s.samples_lost, 0);
    }
    sum_out += s.valid ? std::llround(s.dtheta_y_rad * 1e9) : 0;
  }
  EXPECT_EQ(sum_out, sum_in);
  EXPECT_EQ(rig.driver.health().good_samples, good + 1);  // + the start-up sample
  EXPECT_EQ(rig.driver.health().crc_errors, 20U);
  EXPECT_EQ(rig.driver.state(), DtgState::kRun);
}

TEST(DtgDriverRun, RecoversThroughResetAfterNConsecutiveFaults) {
  DtgDriverConfig config;
  config.max_consecutive_faults = 3;
  Rig rig(config);
  rig.feed(corrupted(sample(101)));
  rig.feed(corrupted(sample(102)));
  ASSERT_TRUE(rig.feed(sample(103)).valid);  // two faults, then good: still running
  EXPECT_EQ(rig.driver.state(), DtgState::kRun);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.driver.state(), DtgState::kRun);
    rig.feed(sample(103));  // the device is stuck on sample 103
  }
  EXPECT_EQ(rig.driver.state(), DtgState::kReset);
  EXPECT_EQ(rig.driver.health().repeated_samples, 3U);
  EXPECT_EQ(rig.driver.health().resets, 1U);
  const std::uint32_t good = rig.driver.health().good_samples;
  rig.t_ns = testing::start_up(rig.spi, rig.driver, rig.t_ns + kPeriodNs, 0);
  EXPECT_EQ(rig.driver.health().good_samples, good + 1);
  ASSERT_TRUE(rig.feed(sample(1, 11)).valid);
  EXPECT_EQ(rig.driver.health().resets, 1U);
}

}  // namespace
}  // namespace gimbal::drivers::dtg
