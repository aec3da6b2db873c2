// Scheduler: what an overrun is, and what each OverrunPolicy does after one.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fake_time.hpp"
#include "gimbal/firmware/scheduler/scheduler.hpp"

namespace {

using gimbal::fw::OverrunPolicy;
using gimbal::fw::Scheduler;
using gimbal::fw::SchedulerConfig;
using gimbal::fw::TaskSpec;
using gimbal::fw::TickInfo;
using gimbal::fw::test::FakeClock;
using gimbal::fw::test::FakeTask;
using gimbal::fw::test::FakeWaiter;
using U64s = std::vector<std::uint64_t>;

struct Rig {
  explicit Rig(OverrunPolicy policy, std::uint32_t fatal = 10) {
    SchedulerConfig c;
    c.base_period_ns = 1000;
    c.policy = policy;
    c.fatal_consecutive_overruns = fatal;
    c.lateness_bucket_ns = 100;
    EXPECT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
    EXPECT_TRUE(sched.add_task(task, TaskSpec{"fast"}).has_value());
    EXPECT_TRUE(sched.add_task(slow, TaskSpec{"slow", 4, 0}).has_value());
    sched.start(0);
  }
  /// Tick `index` of the fast task costs cost_ns, every other tick 100 ns.
  void make_tick_cost(std::uint64_t index, std::uint64_t cost_ns) {
    task.cost_of = [=](const TickInfo& t) { return t.index == index ? cost_ns : 100; };
  }
  FakeClock clock;
  FakeWaiter waiter{clock};
  FakeTask task{clock, 100};
  FakeTask slow{clock, 0};
  Scheduler sched;
};

TEST(SchedulerOverrun, FinishingExactlyAtTheNextDeadlineIsNotAnOverrun) {
  Rig rig(OverrunPolicy::kSkip);
  rig.make_tick_cost(0, 1000);
  auto r = rig.sched.run_once(rig.waiter, rig.clock);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->overrun);
  rig.make_tick_cost(1, 1001);
  r = rig.sched.run_once(rig.waiter, rig.clock);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->overrun);
  EXPECT_EQ(rig.sched.counters().overruns, 1U);
}

TEST(SchedulerOverrun, SkipDropsTheMissedDeadlinesAndStaysOnTheGrid) {
  Rig rig(OverrunPolicy::kSkip);
  rig.make_tick_cost(2, 3500);  // tick 2 (deadline 2000) ends at 5500: 3, 4 and 5 are missed
  std::vector<gimbal::fw::TickOutcome> outcomes;
  for (int i = 0; i < 6; ++i) {
    const auto r = rig.sched.run_once(rig.waiter, rig.clock);
    ASSERT_TRUE(r.has_value());
    outcomes.push_back(*r);
  }
  EXPECT_EQ(rig.task.indices(), (U64s{0, 1, 2, 6, 7, 8}));
  EXPECT_EQ(rig.waiter.deadlines, (U64s{0, 1000, 2000, 6000, 7000, 8000}));
  EXPECT_TRUE(outcomes[2].overrun);
  EXPECT_EQ(outcomes[2].skipped, 3U);
  EXPECT_FALSE(outcomes[3].overrun);
  // The 4-tick task's slot 4 was skipped: it runs at the next tick (6), once, and then on its
  // own grid again (8). A slot the grid will never reach again is not waited for.
  EXPECT_EQ(rig.slow.indices(), (U64s{0, 6, 8}));
  EXPECT_EQ(rig.sched.counters().late_task_runs, 1U);
  const auto& c = rig.sched.counters();
  EXPECT_EQ(c.ticks, 6U);
  EXPECT_EQ(c.overruns, 1U);
  EXPECT_EQ(c.skipped_ticks, 3U);
  EXPECT_EQ(c.consecutive_overruns, 0U);
  EXPECT_EQ(c.max_consecutive_overruns, 1U);
  EXPECT_EQ(rig.sched.lateness().max_ns, 0U);  // no tick ran late: the missed ones were dropped
}

TEST(SchedulerOverrun, SkipRunsADeadlineEqualToTheFinishTime) {
  Rig rig(OverrunPolicy::kSkip);
  rig.make_tick_cost(0, 3000);  // ends at 3000 exactly: 1 and 2 missed, 3 is due now
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
  }
  EXPECT_EQ(rig.task.indices(), (U64s{0, 3}));
  EXPECT_EQ(rig.sched.counters().skipped_ticks, 2U);
}

TEST(SchedulerOverrun, ALateWakeUpIsAnOverrunToo) {
  Rig rig(OverrunPolicy::kSkip);
  rig.waiter.latency_ns = 1500;  // the kernel woke us 1.5 periods late
  const auto r = rig.sched.run_once(rig.waiter, rig.clock);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->overrun);
  EXPECT_EQ(r->skipped, 1U);
  EXPECT_EQ(rig.sched.lateness().max_ns, 1500U);
  EXPECT_EQ(rig.sched.next_deadline_ns(), 2000U);
}

TEST(SchedulerOverrun, CatchUpRunsEveryTickLateUntilCaughtUp) {
  Rig rig(OverrunPolicy::kCatchUp);
  rig.make_tick_cost(2, 3500);  // tick 2 ends at 5500
  std::vector<bool> overrun;
  for (int i = 0; i < 7; ++i) {
    const auto r = rig.sched.run_once(rig.waiter, rig.clock);
    ASSERT_TRUE(r.has_value());
    overrun.push_back(r->overrun);
  }
  EXPECT_EQ(rig.task.indices(), (U64s{0, 1, 2, 3, 4, 5, 6}));
  // Tick 3 (deadline 3000) wakes at 5500, ends 5600 > 4000; tick 4 wakes 5600, ends 5700 >
  // 5000; tick 5 wakes 5700, ends 5800 <= 6000: caught up.
  std::vector<std::uint64_t> wakes;
  for (const TickInfo& t : rig.task.ticks) {
    wakes.push_back(t.wake_ns);
  }
  EXPECT_EQ(wakes, (U64s{0, 1000, 2000, 5500, 5600, 5700, 6000}));
  EXPECT_EQ(overrun, (std::vector<bool>{false, false, true, true, true, false, false}));
  const auto& c = rig.sched.counters();
  EXPECT_EQ(c.overruns, 3U);
  EXPECT_EQ(c.skipped_ticks, 0U);
  EXPECT_EQ(c.max_consecutive_overruns, 3U);
  EXPECT_EQ(c.consecutive_overruns, 0U);
  EXPECT_EQ(rig.sched.lateness().max_ns, 2500U);
  EXPECT_EQ(rig.slow.indices(), (U64s{0, 4}));
}

TEST(SchedulerOverrun, ConsecutiveOverrunsLatchTheFatalFlag) {
  Rig rig(OverrunPolicy::kSkip, 3);
  rig.task.cost_of = [](const TickInfo& t) -> std::uint64_t { return t.index < 8 ? 1500 : 100; };
  std::vector<bool> fatal;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
    fatal.push_back(rig.sched.fatal_overrun());
  }
  // Ticks 0, 2, 4 overrun (each skips one), 6 too; from 8 on they fit again.
  EXPECT_EQ(rig.task.indices(), (U64s{0, 2, 4, 6, 8, 9}));
  EXPECT_EQ(fatal, (std::vector<bool>{false, false, true, true, true, true}));
  EXPECT_EQ(rig.sched.counters().consecutive_overruns, 0U);
  EXPECT_EQ(rig.sched.counters().max_consecutive_overruns, 4U);
  rig.sched.start(rig.clock.t_ns);  // a new run clears it
  EXPECT_FALSE(rig.sched.fatal_overrun());
}

TEST(SchedulerOverrun, FatalThresholdZeroNeverLatches) {
  Rig rig(OverrunPolicy::kCatchUp, 0);
  rig.task.cost_ns = 1200;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
  }
  EXPECT_EQ(rig.sched.counters().consecutive_overruns, 50U);
  EXPECT_FALSE(rig.sched.fatal_overrun());
}

TEST(SchedulerOverrun, OverrunsThatAreNotConsecutiveDoNotLatch) {
  Rig rig(OverrunPolicy::kSkip, 2);
  rig.task.cost_of = [](const TickInfo& t) -> std::uint64_t { return t.index % 3 == 0 ? 1500 : 1; };
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
  }
  EXPECT_GT(rig.sched.counters().overruns, 5U);
  EXPECT_EQ(rig.sched.counters().max_consecutive_overruns, 1U);
  EXPECT_FALSE(rig.sched.fatal_overrun());
}

TEST(SchedulerOverrun, ManySkippedSlotsRunTheSlowTaskOnce) {
  Rig rig(OverrunPolicy::kSkip);
  rig.make_tick_cost(1, 10'500);  // tick 1 ends at 11500: slots 4 and 8 of the slow task skipped
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
  }
  EXPECT_EQ(rig.task.indices(), (U64s{0, 1, 12}));
  EXPECT_EQ(rig.slow.indices(), (U64s{0, 12}));  // 12 is its own slot: no late run needed
  EXPECT_EQ(rig.sched.counters().late_task_runs, 0U);
}

TEST(SchedulerStall, AWakeUpLaterThanTheLimitIsAStallSeenByThatTicksTasks) {
  FakeClock clock;
  FakeWaiter waiter{clock};
  Scheduler sched;
  SchedulerConfig c;
  c.base_period_ns = 1000;
  c.fatal_lateness_ns = 5000;
  ASSERT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
  bool seen_in_task = false;
  struct Probe final : gimbal::fw::Task {
    Scheduler* s = nullptr;
    bool* seen = nullptr;
    void run(const TickInfo&) override { *seen = *seen || s->stalled(); }
  } probe;
  probe.s = &sched;
  probe.seen = &seen_in_task;
  ASSERT_TRUE(sched.add_task(probe, TaskSpec{"probe"}).has_value());
  sched.start(0);
  waiter.latency_ns = 5000;  // at the limit: not a stall
  ASSERT_TRUE(sched.run_once(waiter, clock).has_value());
  EXPECT_FALSE(sched.stalled());
  EXPECT_FALSE(seen_in_task);
  waiter.latency_ns = 5001;
  ASSERT_TRUE(sched.run_once(waiter, clock).has_value());
  EXPECT_TRUE(seen_in_task);
  EXPECT_TRUE(sched.fatal_overrun());
  EXPECT_EQ(sched.counters().stalls, 1U);
  waiter.latency_ns = 0;
  ASSERT_TRUE(sched.run_once(waiter, clock).has_value());
  EXPECT_FALSE(sched.stalled());       // live: the loop keeps time again
  EXPECT_TRUE(sched.fatal_overrun());  // latched until start()
}

TEST(SchedulerStall, TheConsecutiveVerdictIsLiveToo) {
  Rig rig(OverrunPolicy::kSkip, 3);
  rig.task.cost_of = [](const TickInfo& t) -> std::uint64_t { return t.index < 8 ? 1500 : 100; };
  std::vector<bool> stalled;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(rig.sched.run_once(rig.waiter, rig.clock).has_value());
    stalled.push_back(rig.sched.stalled());
  }
  EXPECT_EQ(stalled, (std::vector<bool>{false, false, true, true, false, false}));
}

}  // namespace
