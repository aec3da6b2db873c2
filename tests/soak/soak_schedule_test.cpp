// The soak's schedules: a seed gives one schedule, valid for the config, with every kind of
// fault over enough seeds, on both sides of the fatal thresholds, with quiet gaps to recover.
#include "soak_schedule.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace gimbal::soak {
namespace {

TEST(SoakSchedule, ASeedGivesOneScheduleAndAnotherSeedAnother) {
  EXPECT_EQ(draw_schedule(5, 120.0), draw_schedule(5, 120.0));
  EXPECT_NE(draw_schedule(5, 120.0), draw_schedule(6, 120.0));
}

TEST(SoakSchedule, SchedulesAreValidOrderedAndLeaveTheEdgesFree) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const sim::FaultSchedule s = draw_schedule(seed, 300.0);
    ASSERT_TRUE(sim::validate_faults(s).has_value())
        << seed << ": " << sim::validate_faults(s).error();
    ASSERT_GT(s.events.size(), 50U);
    EXPECT_GE(s.events.front().time_s, 1.5);
    EXPECT_LT(s.events.back().time_s, 299.05);
    for (std::size_t i = 1; i < s.events.size(); ++i) {
      EXPECT_LE(s.events[i - 1].time_s, s.events[i].time_s);
    }
  }
}

TEST(SoakSchedule, TwentySeedsDrawEveryKindAndBothSidesOfTheFatalThresholds) {
  std::array<int, sim::kFaultKindCount> kinds{};
  int dtg_fatal = 0;
  int dtg_below = 0;
  int storm_fatal = 0;
  int stall_fatal = 0;
  int stall_long = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const sim::FaultEvent& e : draw_schedule(seed, 300.0).events) {
      ++kinds[static_cast<std::size_t>(e.kind)];
      if (e.kind == sim::FaultKind::kDtgCrc) {
        (e.count >= 10 ? dtg_fatal : dtg_below) += 1;
      }
      storm_fatal += e.kind == sim::FaultKind::kEncoderStorm && e.duration_s >= 0.01 ? 1 : 0;
      if (e.kind == sim::FaultKind::kCpuStall) {
        stall_fatal += e.stall_s > 0.0005 && e.count >= 10 ? 1 : 0;
        stall_long += e.stall_s >= 0.1 ? 1 : 0;
      }
    }
  }
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    EXPECT_GT(kinds[k], 0) << sim::to_string(static_cast<sim::FaultKind>(k));
  }
  EXPECT_GT(dtg_fatal, 0);
  EXPECT_GT(dtg_below, 0);
  EXPECT_GT(storm_fatal, 0);
  EXPECT_GT(stall_fatal, 0);
  EXPECT_GT(stall_long, 0);
}

TEST(SoakSchedule, CountLosingEncoderFaultsComeOnlyInTheLastQuarter) {
  int late = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const sim::FaultEvent& e : draw_schedule(seed, 200.0).events) {
      if (loses_count(e.kind)) {
        EXPECT_GE(e.time_s, 150.0) << seed << ": " << sim::describe(e);
        ++late;
      }
    }
  }
  EXPECT_GT(late, 10);
}

TEST(SoakSchedule, EpisodesAreSeparatedByQuietGaps) {
  const sim::FaultSchedule s = draw_schedule(3, 300.0);
  int gaps = 0;
  for (std::size_t i = 1; i < s.events.size(); ++i) {
    gaps += s.events[i].time_s - s.events[i - 1].time_s > 1.0 ? 1 : 0;
  }
  EXPECT_GT(gaps, static_cast<int>(s.events.size()) / 2);
}

}  // namespace
}  // namespace gimbal::soak
