// SimCpu stalls through the SimTickWaiter: the wake-up comes the stall late with the world
// advanced through it, and the scheduler sees what a stalled CPU shows (lateness, overruns,
// skipped ticks, the fatal verdict after N stalled ticks in a row).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_cpu.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"

namespace {

using gimbal::sim::SimClock;
using gimbal::sim::SimCpu;
using gimbal::sim::SimTickWaiter;
using gimbal::sim::SimWorld;

class TargetWorld final : public SimWorld {
 public:
  void advance_to(std::uint64_t t_ns) override { targets.push_back(t_ns); }
  std::vector<std::uint64_t> targets;
};

class NopTask final : public gimbal::fw::Task {
 public:
  void run(const gimbal::fw::TickInfo& /*tick*/) override { ++runs; }
  int runs = 0;
};

TEST(SimCpuStall, TheNextWakeComesTheStallLateWithTheWorldAdvancedThroughIt) {
  SimClock clock(0);
  TargetWorld world;
  SimCpu cpu;
  SimTickWaiter waiter(clock, &world, &cpu);
  cpu.stall_next_wake(3000);
  cpu.stall_next_wake(2000);  // adds up
  EXPECT_EQ(cpu.pending_ns(), 5000U);
  EXPECT_EQ(waiter.wait_until(10'000).value(), 15'000U);
  EXPECT_EQ(world.targets, (std::vector<std::uint64_t>{15'000}));
  EXPECT_EQ(cpu.last_stall_ns(), 5000U);
  EXPECT_EQ(cpu.pending_ns(), 0U);
  // Spent: the next wait is on time, and last_stall_ns() says so.
  EXPECT_EQ(waiter.wait_until(20'000).value(), 20'000U);
  EXPECT_EQ(cpu.last_stall_ns(), 0U);
  EXPECT_EQ(cpu.stalls(), 1U);
  EXPECT_EQ(cpu.stalled_ns(), 5000U);
}

TEST(SimCpuStall, APastDeadlineStallsFromNow) {
  SimClock clock(50'000);
  TargetWorld world;
  SimCpu cpu;
  SimTickWaiter waiter(clock, &world, &cpu);
  cpu.stall_next_wake(1000);
  EXPECT_EQ(waiter.wait_until(10'000).value(), 51'000U);
  EXPECT_EQ(world.targets, (std::vector<std::uint64_t>{51'000}));
}

TEST(SimCpuStall, SaturatesInsteadOfWrapping) {
  SimCpu cpu;
  cpu.stall_next_wake(~std::uint64_t{0} - 10);
  cpu.stall_next_wake(100);
  EXPECT_EQ(cpu.pending_ns(), ~std::uint64_t{0});
}

/// A one-task scheduler at 2 kHz on a stallable lock-step waiter.
class StalledScheduler {
 public:
  static constexpr std::uint64_t kPeriod = 500'000;
  explicit StalledScheduler(std::uint32_t fatal_consecutive_overruns = 10) {
    gimbal::fw::SchedulerConfig c;
    c.base_period_ns = kPeriod;
    c.fatal_consecutive_overruns = fatal_consecutive_overruns;
    EXPECT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
    EXPECT_TRUE(sched.add_task(task, gimbal::fw::TaskSpec{"inner"}).has_value());
    sched.start(kPeriod);
  }
  gimbal::fw::TickOutcome tick() {
    auto o = sched.run_once(waiter, clock);
    EXPECT_TRUE(o.has_value());
    return o.value_or(gimbal::fw::TickOutcome{});
  }
  SimClock clock{0};
  SimCpu cpu;
  SimTickWaiter waiter{clock, nullptr, &cpu};
  NopTask task;
  gimbal::fw::Scheduler sched;
};

TEST(SimCpuStall, TheSchedulerSeesLatenessOverrunsSkippedTicksAndTheFatalVerdict) {
  StalledScheduler s(3);
  // One stall of 1.2 periods: that tick is 1.2 periods late and overruns; the next deadline on
  // the grid after it is 2 periods on (kSkip), so one grid tick is skipped.
  s.cpu.stall_next_wake(600'000);
  const gimbal::fw::TickOutcome o = s.tick();
  EXPECT_TRUE(o.overrun);
  EXPECT_EQ(o.skipped, 1U);
  EXPECT_EQ(s.sched.lateness().max_ns, 600'000U);
  (void)s.tick();
  EXPECT_EQ(s.sched.counters().consecutive_overruns, 0U);
  EXPECT_FALSE(s.sched.fatal_overrun());
  // Three stalled ticks in a row: the verdict.
  for (int i = 0; i < 3; ++i) {
    s.cpu.stall_next_wake(StalledScheduler::kPeriod + 1);
    (void)s.tick();
  }
  EXPECT_EQ(s.sched.counters().consecutive_overruns, 3U);
  EXPECT_TRUE(s.sched.fatal_overrun());
  EXPECT_EQ(s.task.runs, 5);
}

TEST(SimCpuStall, AStallOfExactlyOnePeriodIsNotAnOverrun) {
  StalledScheduler s;
  s.cpu.stall_next_wake(StalledScheduler::kPeriod);  // finishes exactly at the next deadline
  EXPECT_FALSE(s.tick().overrun);
}

}  // namespace
