// Scheduler: refusal of bad configs and tasks, and the state a fresh run starts from.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "fake_time.hpp"
#include "gimbal/firmware/scheduler/scheduler.hpp"

namespace {

using gimbal::fw::kMaxTasks;
using gimbal::fw::Scheduler;
using gimbal::fw::SchedulerConfig;
using gimbal::fw::SchedulerError;
using gimbal::fw::TaskSpec;
using gimbal::fw::test::FakeClock;
using gimbal::fw::test::FakeTask;
using gimbal::fw::test::FakeWaiter;

SchedulerConfig config_with_period(std::uint64_t period_ns) {
  SchedulerConfig c;
  c.base_period_ns = period_ns;
  return c;
}

TEST(SchedulerConfig, RefusesAZeroPeriod) {
  Scheduler s;
  const auto r = s.configure(config_with_period(0), 1);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), SchedulerError::kBadPeriod);
  EXPECT_FALSE(s.configured());
}

TEST(SchedulerConfig, RefusesAPeriodBelowWhatTheClockCanKeep) {
  Scheduler s;
  const auto r = s.configure(config_with_period(99'999), 100'000);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), SchedulerError::kPeriodBelowClock);
  EXPECT_TRUE(s.configure(config_with_period(100'000), 100'000).has_value());
  EXPECT_EQ(s.period_ns(), 100'000U);
}

TEST(SchedulerConfig, RefusedConfigLeavesThePreviousOne) {
  Scheduler s;
  ASSERT_TRUE(s.configure(config_with_period(125'000), 1).has_value());
  ASSERT_FALSE(s.configure(config_with_period(10), 1000).has_value());
  EXPECT_EQ(s.period_ns(), 125'000U);
  EXPECT_TRUE(s.configured());
}

TEST(SchedulerConfig, RefusesZeroBucketWidths) {
  Scheduler s;
  SchedulerConfig c;
  c.exec_bucket_ns = 0;
  EXPECT_EQ(s.configure(c, 1).error(), SchedulerError::kBadBucketWidth);
  c.exec_bucket_ns = 100;
  c.lateness_bucket_ns = 0;
  EXPECT_EQ(s.configure(c, 1).error(), SchedulerError::kBadBucketWidth);
}

TEST(SchedulerConfig, RefusesBadDividersPhasesAndTooManyTasks) {
  FakeClock clock;
  FakeTask task(clock, 0);
  Scheduler s;
  ASSERT_TRUE(s.configure(SchedulerConfig{}, 1).has_value());
  EXPECT_EQ(s.add_task(task, TaskSpec{"d0", 0, 0}).error(), SchedulerError::kBadDivider);
  EXPECT_EQ(s.add_task(task, TaskSpec{"p", 4, 4}).error(), SchedulerError::kBadPhase);
  EXPECT_EQ(s.task_count(), 0U);
  for (std::size_t i = 0; i < kMaxTasks; ++i) {
    const auto r = s.add_task(task, TaskSpec{"t", 4, 3});
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(*r, i);
  }
  EXPECT_EQ(s.add_task(task, TaskSpec{"one too many", 1, 0}).error(),
            SchedulerError::kTooManyTasks);
  EXPECT_EQ(s.task_count(), kMaxTasks);
}

TEST(SchedulerConfig, RunBeforeConfigureOrStartIsRefused) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  Scheduler s;
  EXPECT_EQ(s.run_once(waiter, clock).error(), SchedulerError::kNotConfigured);
  ASSERT_TRUE(s.configure(SchedulerConfig{}, waiter.min_period_ns()).has_value());
  EXPECT_EQ(s.run_once(waiter, clock).error(), SchedulerError::kNotConfigured);
  s.start(0);
  EXPECT_TRUE(s.run_once(waiter, clock).has_value());
  EXPECT_TRUE(waiter.deadlines.size() == 1);
}

TEST(SchedulerConfig, AWaitErrorIsReportedAndTheTickCanBeRetried) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  FakeTask task(clock, 10);
  Scheduler s;
  ASSERT_TRUE(s.configure(config_with_period(1000), 1).has_value());
  ASSERT_TRUE(s.add_task(task, TaskSpec{"t"}).has_value());
  s.start(5000);
  waiter.fail_next = 1;
  EXPECT_EQ(s.run_once(waiter, clock).error(), SchedulerError::kWaitFailed);
  EXPECT_TRUE(task.ticks.empty());
  EXPECT_EQ(s.counters().ticks, 0U);
  const auto r = s.run_once(waiter, clock);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->index, 0U);
  EXPECT_EQ(task.ticks.at(0).deadline_ns, 5000U);
}

TEST(SchedulerConfig, RunStopsOnTheStopFlagAndAtMaxTicks) {
  FakeClock clock;
  FakeWaiter waiter(clock);
  FakeTask task(clock, 10);
  Scheduler s;
  ASSERT_TRUE(s.configure(config_with_period(1000), 1).has_value());
  ASSERT_TRUE(s.add_task(task, TaskSpec{"t"}).has_value());
  s.start(0);
  ASSERT_TRUE(s.run(waiter, clock, 7).has_value());
  EXPECT_EQ(s.counters().ticks, 7U);
  std::atomic<bool> stop{false};
  task.cost_of = [&](const gimbal::fw::TickInfo& t) {
    if (t.index == 11) {
      stop.store(true);
    }
    return std::uint64_t{10};
  };
  ASSERT_TRUE(s.run(waiter, clock, gimbal::fw::kRunForever, &stop).has_value());
  EXPECT_EQ(s.counters().ticks, 12U);
  EXPECT_EQ(s.next_index(), 12U);
}

TEST(SchedulerConfig, NamesAndErrorStrings) {
  FakeClock clock;
  FakeTask task(clock, 0);
  Scheduler s;
  ASSERT_TRUE(s.configure(SchedulerConfig{}, 1).has_value());
  ASSERT_TRUE(s.add_task(task, TaskSpec{"inner", 1, 0}).has_value());
  EXPECT_EQ(std::string(s.task_name(0)), "inner");
  EXPECT_EQ(std::string(s.task_name(5)), "");
  EXPECT_EQ(s.task_exec(5).count, 0U);
  EXPECT_EQ(std::string(gimbal::fw::to_string(SchedulerError::kPeriodBelowClock)),
            "base period is below what the clock can keep");
}

}  // namespace
