// Each fault the simulated disks can inject, through the driver: detected and counted, never
// turned into counts, flagged until the next index restores the count, and nothing that was
// good (the other encoders, the index reference) is lost.
#include <gtest/gtest.h>

#include <cmath>

#include "encoder_sim_harness.hpp"

namespace gimbal::drivers::encoder::testing {
namespace {

using sim::SimLine;

constexpr std::uint64_t kMs = 1'000'000;

// Runs long enough for every joint to cross its index (base 0.5 s, azimuth 0.29 s, elevation
// 0.25 s apart) and checks that the readings are good again.
void expect_recovered(Harness& h) {
  h.run_until(h.t_ns() + 600 * kMs);
  for (const Joint j : kJoints) {
    const EncoderReading& r = h.driver().reading(j);
    EXPECT_TRUE(r.valid) << static_cast<int>(j);
    EXPECT_TRUE(r.index_seen) << static_cast<int>(j);
    EXPECT_FALSE(r.fault_since_index) << static_cast<int>(j);
    EXPECT_LE(std::abs(h.error_counts(j)), 1.5) << static_cast<int>(j);
  }
}

void expect_untouched(Harness& h, Joint j) {
  const ChannelCounters& c = h.driver().counters(j);
  EXPECT_EQ(c.faults, 0U) << static_cast<int>(j);
  EXPECT_EQ(c.index_mismatches, 0U) << static_cast<int>(j);
  EXPECT_FALSE(h.driver().reading(j).fault_since_index) << static_cast<int>(j);
}

class EncoderDriverFault : public ::testing::Test {
 protected:
  void SetUp() override { h.run_until(h.t_ns() + 1000 * kMs); }
  void poll_once() { h.run_until(h.t_ns() + 500'000); }
  Harness h;
};

TEST_F(EncoderDriverFault, ShortGlitchIsFilteredAndCostsNothing) {
  h.sim().inject_glitch(0, SimLine::kA, 500);
  poll_once();
  EXPECT_EQ(h.driver().counters(Joint::kBase).glitches, 1U);
  EXPECT_LE(std::abs(h.error_counts(Joint::kBase)), 1.5);
  for (const Joint j : kJoints) expect_untouched(h, j);
}

TEST_F(EncoderDriverFault, WideGlitchIsDecodedAndCancels) {
  h.sim().inject_glitch(2, SimLine::kB, 3000, 37'000);  // clear of the disk's own edges
  poll_once();
  EXPECT_EQ(h.driver().counters(Joint::kElevation).glitches, 0U);
  EXPECT_LE(std::abs(h.error_counts(Joint::kElevation)), 1.5);
  for (const Joint j : kJoints) expect_untouched(h, j);
}

TEST_F(EncoderDriverFault, BothLinesAtOnceIsIllegalUntilTheNextIndex) {
  h.sim().inject_simultaneous(0);
  poll_once();
  ASSERT_EQ(h.sim().stats().simultaneous, 1U);
  const EncoderReading& r = h.driver().reading(Joint::kBase);
  EXPECT_EQ(h.driver().counters(Joint::kBase).illegal_both_lines, 1U);
  EXPECT_TRUE(r.fault_since_index);
  EXPECT_TRUE(r.valid);  // usable, but flagged: two counts were lost, not guessed
  EXPECT_NEAR(h.error_counts(Joint::kBase), -2.0, 1.5);
  expect_untouched(h, Joint::kAzimuth);
  expect_untouched(h, Joint::kElevation);
  expect_recovered(h);
  EXPECT_EQ(h.driver().counters(Joint::kBase).index_mismatches, 1U);
}

TEST_F(EncoderDriverFault, DroppedEdgeIsDetectedAndTheIndexRestoresTheCount) {
  h.sim().drop_edges(1, 1);
  poll_once();
  ASSERT_EQ(h.sim().stats().edges_dropped, 1U);
  h.run_until(h.t_ns() + 2 * kMs);
  EXPECT_GE(h.driver().counters(Joint::kAzimuth).illegal_no_change, 1U);
  EXPECT_TRUE(h.driver().reading(Joint::kAzimuth).fault_since_index);
  expect_untouched(h, Joint::kBase);
  expect_recovered(h);
  EXPECT_EQ(h.driver().counters(Joint::kAzimuth).index_mismatches, 1U);
}

TEST_F(EncoderDriverFault, EdgeStormIsFlaggedForItsPollOnly) {
  h.sim().inject_storm(2, SimLine::kA, 100, 4000);  // 200 edges in 0.4 ms
  poll_once();
  const EncoderReading& r = h.driver().reading(Joint::kElevation);
  EXPECT_TRUE(r.storm);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.fault_since_index);
  EXPECT_EQ(h.driver().counters(Joint::kElevation).storms, 1U);
  poll_once();
  EXPECT_FALSE(h.driver().reading(Joint::kElevation).storm);
  EXPECT_TRUE(h.driver().reading(Joint::kElevation).valid);
  expect_untouched(h, Joint::kBase);
  expect_untouched(h, Joint::kAzimuth);
  expect_recovered(h);
  EXPECT_EQ(h.driver().counters(Joint::kElevation).storms, 1U);
}

TEST(EncoderDriverStorm, RealOverspeedIsFlaggedButKeepsItsCount) {
  // Base at 3 rev/s, 1.5 times its configured maximum: every poll is a storm.
  Harness h([](double t_s) -> std::array<double, 3> { return {6.0 * kPi * t_s, -1.0, 0.2}; });
  h.run_until(h.t_ns() + 400 * kMs);
  const EncoderReading& r = h.driver().reading(Joint::kBase);
  EXPECT_TRUE(r.storm);
  EXPECT_FALSE(r.valid);
  EXPECT_GT(h.driver().counters(Joint::kBase).storms, 700U);
  EXPECT_TRUE(r.index_seen);
  EXPECT_LE(std::abs(h.error_counts(Joint::kBase)), 1.5);  // the edges were decoded
  EXPECT_EQ(h.driver().counters(Joint::kBase).index_mismatches, 0U);
  expect_untouched(h, Joint::kAzimuth);
}

TEST(EncoderDriverBacklog, TruncatedPollsAreCountedNotStorms) {
  EncoderDriverConfig cfg = driver_config();
  cfg.max_events_per_poll = 64;  // less than one poll's edges at full speed
  Harness h(max_speed_trajectory, sim_config(), cfg);
  h.run_until(h.t_ns() + 20 * kMs);
  EXPECT_GT(h.driver().counters().truncated_polls, 0U);
  for (const Joint j : kJoints) {
    EXPECT_EQ(h.driver().counters(j).storms, 0U) << static_cast<int>(j);
    EXPECT_EQ(h.driver().counters(j).faults, 0U) << static_cast<int>(j);
  }
  EXPECT_GT(h.sim().pending(), 0U);  // the backlog waits in the source, nothing is lost
}

TEST(EncoderDriverBacklog, AReadingBehindItsQueueIsNotValidUntilDrainedThenOnTheTruth) {
  // The soak's F2: after a stall the poll stopped at its bound with edges still queued, and the
  // reading said valid and referenced while thousands of counts behind the shaft.
  EncoderDriverConfig cfg = driver_config();
  cfg.max_events_per_poll = 256;
  Harness h(max_speed_trajectory, sim_config(), cfg);
  h.run_until(h.t_ns() + 300 * kMs);
  ASSERT_TRUE(h.driver().reading(Joint::kBase).valid);
  ASSERT_FALSE(h.driver().reading(Joint::kBase).behind);
  h.run_until(h.t_ns() + 8 * kMs, {}, /*polling=*/false);  // the loop stalls for 8 ms
  std::uint64_t behind_polls = 0;
  bool drained = false;
  h.run_until(h.t_ns() + 20 * kMs, [&] {
    for (const Joint j : kJoints) {
      const EncoderReading& r = h.driver().reading(j);
      if (r.behind) {
        EXPECT_FALSE(r.valid) << static_cast<int>(j);
        EXPECT_TRUE(r.referenced) << static_cast<int>(j);  // nothing lost: still queued
      }
      if (!drained && !r.behind) {
        EXPECT_TRUE(r.valid) << static_cast<int>(j);
        EXPECT_LE(std::abs(h.error_counts(j)), 1.5) << static_cast<int>(j);
      }
    }
    if (h.driver().reading(Joint::kBase).behind) {
      ++behind_polls;
    } else if (behind_polls > 0) {
      drained = true;
    }
  });
  EXPECT_GT(behind_polls, 0U);  // the stall did leave a backlog
  EXPECT_TRUE(drained);
  EXPECT_EQ(h.driver().counters().truncated_polls, behind_polls);
  for (const Joint j : kJoints) {
    EXPECT_LE(std::abs(h.error_counts(j)), 1.5) << static_cast<int>(j);
  }
}

TEST(EncoderDriverOverflow, LostEventsMarkEveryEncoderUntilItsIndex) {
  sim::SimEncoderConfig sim = sim_config();
  sim.queue_capacity = 512;
  Harness h(max_speed_trajectory, sim);
  h.run_until(h.t_ns() + 1000 * kMs);
  ASSERT_EQ(h.driver().counters().source_overflows, 0U);
  h.run_until(h.t_ns() + 10 * kMs, {}, /*polling=*/false);  // the loop stalls for 10 ms
  h.run_until(h.t_ns() + 500'000);
  EXPECT_GT(h.driver().counters().source_overflows, 0U);
  EXPECT_EQ(h.driver().counters().source_overflows, h.sim().overflows());
  for (const Joint j : kJoints) {
    EXPECT_TRUE(h.driver().reading(j).fault_since_index) << static_cast<int>(j);
    EXPECT_TRUE(h.driver().reading(j).index_seen) << static_cast<int>(j);
  }
  expect_recovered(h);
}

// A source whose reads can be made to fail, around the simulated one.
class FlakySource final : public hal::GpioEdgeSource {
 public:
  explicit FlakySource(hal::GpioEdgeSource& inner) : inner_(inner) {}
  bool fail = false;

 private:
  gimbal::Result<std::size_t, hal::Error> DoReadEvents(std::span<hal::EdgeEvent> out) override {
    if (fail) return std::unexpected(hal::Error::kIo);
    return inner_.read_events(out);
  }
  gimbal::Result<bool, hal::Error> DoReadLine(std::uint8_t line) override {
    if (fail) return std::unexpected(hal::Error::kIo);
    return inner_.read_line(line);
  }
  [[nodiscard]] std::uint8_t DoLineCount() const override { return inner_.line_count(); }
  [[nodiscard]] std::uint64_t DoOverflows() const override { return inner_.overflows(); }
  hal::GpioEdgeSource& inner_;
};

TEST(EncoderDriverReadErrors, AreCountedAndTheDriverReinitializesItself) {
  sim::SimEncoderSource sim(sim_config());
  sim.reset(0, std::array<double, 3>{0.0, 0.0, 0.0});
  FlakySource flaky(sim);
  EncoderDriver d(flaky, driver_config());
  ASSERT_TRUE(d.init(0).has_value());
  flaky.fail = true;
  for (std::uint64_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(d.poll(k * 500'000).error(), hal::Error::kIo);
    EXPECT_FALSE(d.reading(Joint::kBase).valid);
  }
  EXPECT_FALSE(d.initialized());
  EXPECT_EQ(d.counters().read_errors, 3U);
  flaky.fail = false;
  sim.advance(2'000'000, std::array<double, 3>{0.001, 0.0, 0.0});
  EXPECT_TRUE(d.poll(2'000'000).has_value());
  EXPECT_TRUE(d.initialized());
  EXPECT_EQ(d.counters().reinitializations, 1U);
  EXPECT_TRUE(d.reading(Joint::kBase).fault_since_index);
}

}  // namespace
}  // namespace gimbal::drivers::encoder::testing
