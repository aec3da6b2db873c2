// Scheduler: multi-rate dividers and phases, run order, per-task timing, lateness statistics,
// and the default rates with the inner loop at 8 kHz.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fake_time.hpp"
#include "gimbal/firmware/scheduler/scheduler.hpp"

namespace {

using gimbal::fw::Scheduler;
using gimbal::fw::SchedulerConfig;
using gimbal::fw::Task;
using gimbal::fw::TaskSpec;
using gimbal::fw::TickInfo;
using gimbal::fw::test::FakeClock;
using gimbal::fw::test::FakeTask;
using gimbal::fw::test::FakeWaiter;
using U64s = std::vector<std::uint64_t>;

/// Appends its name to a shared log (to see the order inside a tick).
class LoggingTask final : public Task {
 public:
  LoggingTask(std::string name, std::vector<std::string>& log)
      : name_(std::move(name)), log_(log) {}
  void run(const TickInfo& tick) override { log_.push_back(std::to_string(tick.index) + name_); }

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

TEST(SchedulerMultiRate, DividersAndPhasesPickTheTicks) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  FakeTask every(clock, 1);
  FakeTask quarter(clock, 1);
  FakeTask tenth(clock, 1);
  Scheduler s;
  SchedulerConfig c;
  c.base_period_ns = 1000;
  ASSERT_TRUE(s.configure(c, 1).has_value());
  ASSERT_TRUE(s.add_task(every, TaskSpec{"every"}).has_value());
  ASSERT_TRUE(s.add_task(quarter, TaskSpec{"quarter", 4, 1}).has_value());
  ASSERT_TRUE(s.add_task(tenth, TaskSpec{"tenth", 10, 9}).has_value());
  s.start(0);
  ASSERT_TRUE(s.run(waiter, clock, 20).has_value());
  EXPECT_EQ(every.ticks.size(), 20U);
  EXPECT_EQ(quarter.indices(), (U64s{1, 5, 9, 13, 17}));
  EXPECT_EQ(tenth.indices(), (U64s{9, 19}));
  EXPECT_EQ(tenth.ticks[1].deadline_ns, 19'000U);
  EXPECT_EQ(s.task_runs(1), 5U);
  EXPECT_EQ(s.task_runs(2), 2U);
}

TEST(SchedulerMultiRate, TasksRunInRegistrationOrder) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  std::vector<std::string> log;
  LoggingTask b("b", log);
  LoggingTask a("a", log);
  LoggingTask c2("c", log);
  Scheduler s;
  ASSERT_TRUE(s.configure(SchedulerConfig{}, 1).has_value());
  ASSERT_TRUE(s.add_task(b, TaskSpec{"b"}).has_value());
  ASSERT_TRUE(s.add_task(a, TaskSpec{"a", 2, 0}).has_value());
  ASSERT_TRUE(s.add_task(c2, TaskSpec{"c"}).has_value());
  s.start(1'000'000);
  ASSERT_TRUE(s.run(waiter, clock, 3).has_value());
  EXPECT_EQ(log, (std::vector<std::string>{"0b", "0a", "0c", "1b", "1c", "2b", "2a", "2c"}));
}

TEST(SchedulerMultiRate, EachTaskIsTimedWithTheInjectedClock) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  FakeTask first(clock, 300);
  FakeTask second(clock, 700);
  second.cost_of = [](const TickInfo& t) -> std::uint64_t { return 700 + 100 * (t.index % 3); };
  Scheduler s;
  SchedulerConfig c;
  c.base_period_ns = 10'000;
  c.exec_bucket_ns = 100;
  ASSERT_TRUE(s.configure(c, 1).has_value());
  ASSERT_TRUE(s.add_task(first, TaskSpec{"first"}).has_value());
  ASSERT_TRUE(s.add_task(second, TaskSpec{"second"}).has_value());
  s.start(0);
  ASSERT_TRUE(s.run(waiter, clock, 30).has_value());
  const auto& e0 = s.task_exec(0);
  const auto& e1 = s.task_exec(1);
  EXPECT_EQ(e0.count, 30U);
  EXPECT_EQ(e0.min_ns, 300U);
  EXPECT_EQ(e0.max_ns, 300U);
  EXPECT_EQ(e1.min_ns, 700U);
  EXPECT_EQ(e1.max_ns, 900U);
  EXPECT_DOUBLE_EQ(e1.mean_ns(), 800.0);
  EXPECT_EQ(e1.histogram[7], 10U);
  EXPECT_EQ(e1.histogram[8], 10U);
  EXPECT_EQ(e1.histogram[9], 10U);
  EXPECT_EQ(e1.percentile_ns(50.0), 900U);  // rank 15 is in bucket 8: upper edge 900
}

TEST(SchedulerMultiRate, LatenessStatisticsAndResetStats) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  FakeTask task(clock, 10);
  // The wake-up latency of tick k+1 is set by tick k: 0, 1, ..., 9 us, repeating.
  task.cost_of = [&](const TickInfo& t) -> std::uint64_t {
    waiter.latency_ns = 1000 * ((t.index + 1) % 10);
    return 10;
  };
  Scheduler s;
  SchedulerConfig c;
  c.base_period_ns = 100'000;
  c.lateness_bucket_ns = 1000;
  ASSERT_TRUE(s.configure(c, 1).has_value());
  ASSERT_TRUE(s.add_task(task, TaskSpec{"t"}).has_value());
  s.start(0);
  ASSERT_TRUE(s.run(waiter, clock, 100).has_value());
  const auto& late = s.lateness();
  EXPECT_EQ(late.count, 100U);
  EXPECT_EQ(late.min_ns, 0U);
  EXPECT_EQ(late.max_ns, 9000U);
  EXPECT_DOUBLE_EQ(late.mean_ns(), 4500.0);
  EXPECT_EQ(late.histogram[3], 10U);
  EXPECT_EQ(late.percentile_ns(50.0), 5000U);
  EXPECT_EQ(late.percentile_ns(99.0), 9000U);
  s.reset_stats();
  EXPECT_EQ(s.lateness().count, 0U);
  EXPECT_EQ(s.task_runs(0), 0U);
  EXPECT_EQ(s.counters().ticks, 100U);  // counters are kept
  EXPECT_EQ(s.next_index(), 100U);      // and the grid
}

TEST(SchedulerMultiRate, DefaultRatesWithTheInnerLoopAt8kHz) {
  FakeClock clock;
  FakeWaiter waiter(clock, 100'000);  // the Linux waiter's floor
  FakeTask inner(clock, 40'000);
  FakeTask estimator(clock, 30'000);
  FakeTask telemetry(clock, 20'000);
  FakeTask health(clock, 10'000);
  Scheduler s;
  SchedulerConfig c;
  c.base_period_ns = 125'000;  // 8 kHz
  ASSERT_TRUE(s.configure(c, waiter.min_period_ns()).has_value());
  ASSERT_TRUE(s.add_task(inner, TaskSpec{"inner", 1, 0}).has_value());
  ASSERT_TRUE(s.add_task(estimator, TaskSpec{"estimator", 40, 1}).has_value());   // 200 Hz
  ASSERT_TRUE(s.add_task(telemetry, TaskSpec{"telemetry", 160, 2}).has_value());  // 50 Hz
  ASSERT_TRUE(s.add_task(health, TaskSpec{"health", 800, 3}).has_value());        // 10 Hz
  s.start(1'000'000'000);
  ASSERT_TRUE(s.run(waiter, clock, 8000).has_value());  // one second
  EXPECT_EQ(s.task_runs(0), 8000U);
  EXPECT_EQ(s.task_runs(1), 200U);
  EXPECT_EQ(s.task_runs(2), 50U);
  EXPECT_EQ(s.task_runs(3), 10U);
  EXPECT_EQ(s.counters().overruns, 0U);
  EXPECT_EQ(s.task_exec(1).max_ns, 30'000U);
  EXPECT_EQ(health.ticks.back().deadline_ns, 1'000'000'000U + 7203U * 125'000U);
  EXPECT_EQ(s.next_deadline_ns(), 2'000'000'000U);
  EXPECT_EQ(clock.t_ns, 1'000'000'000U + 7999U * 125'000U + 40'000U);
}

TEST(SchedulerMultiRate, SameInputsSameRun) {
  auto run = [] {
    FakeClock clock;
    FakeWaiter waiter(clock);
    FakeTask task(clock, 0);
    task.cost_of = [](const TickInfo& t) -> std::uint64_t { return (t.index * 7919) % 2500; };
    Scheduler s;
    SchedulerConfig c;
    c.base_period_ns = 1000;
    EXPECT_TRUE(s.configure(c, 1).has_value());
    EXPECT_TRUE(s.add_task(task, TaskSpec{"t"}).has_value());
    s.start(0);
    EXPECT_TRUE(s.run(waiter, clock, 500).has_value());
    return task.indices();
  };
  const U64s a = run();
  EXPECT_EQ(a, run());
  EXPECT_GT(a.back(), 500U);  // some ticks were skipped
}

}  // namespace
