// SimTickWaiter: lock-step waits move the world, then the clock, to the deadline; never back.
#include "gimbal/platform/sim/sim_tick_waiter.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"

namespace {

using gimbal::sim::SimClock;
using gimbal::sim::SimTickWaiter;
using gimbal::sim::SimWorld;

/// Records each advance and the clock it saw at that moment.
class RecordingWorld final : public SimWorld {
 public:
  explicit RecordingWorld(const SimClock& clock) : clock_(clock) {}
  void advance_to(std::uint64_t t_ns) override {
    targets.push_back(t_ns);
    clock_at_call.push_back(clock_.time_ns());
  }
  std::vector<std::uint64_t> targets;
  std::vector<std::uint64_t> clock_at_call;

 private:
  const SimClock& clock_;
};

TEST(SimTickWaiter, AdvancesTheWorldThenTheClockToTheDeadline) {
  SimClock clock(100);
  RecordingWorld world(clock);
  SimTickWaiter waiter(clock, &world);
  const auto t = waiter.wait_until(5000);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(*t, 5000U);
  EXPECT_EQ(clock.now_ns(), 5000U);
  EXPECT_EQ(world.targets, (std::vector<std::uint64_t>{5000}));
  EXPECT_EQ(world.clock_at_call, (std::vector<std::uint64_t>{100}));  // world first
}

TEST(SimTickWaiter, APastDeadlineReturnsAtOnceAndNeverGoesBack) {
  SimClock clock(10'000);
  RecordingWorld world(clock);
  SimTickWaiter waiter(clock, &world);
  const auto t = waiter.wait_until(4000);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(*t, 10'000U);
  EXPECT_EQ(clock.time_ns(), 10'000U);
  EXPECT_TRUE(world.targets.empty());
  EXPECT_EQ(waiter.advances(), 0U);
  EXPECT_EQ(waiter.wait_until(10'000).value(), 10'000U);
}

TEST(SimTickWaiter, WorksWithoutAWorldAndKeepsAnyPeriod) {
  SimClock clock;
  SimTickWaiter waiter(clock);
  EXPECT_EQ(waiter.min_period_ns(), 1U);
  EXPECT_EQ(waiter.wait_until(7).value(), 7U);
  EXPECT_EQ(waiter.wait_until(8).value(), 8U);
}

/// A task that costs time in simulation (the firmware's work advances the SimClock).
class SimCostTask final : public gimbal::fw::Task {
 public:
  SimCostTask(SimClock& clock, std::uint64_t cost_ns) : clock_(clock), cost_ns_(cost_ns) {}
  void run(const gimbal::fw::TickInfo& /*tick*/) override { clock_.advance_ns(cost_ns_); }

 private:
  SimClock& clock_;
  std::uint64_t cost_ns_;
};

TEST(SimTickWaiter, DrivesTheSchedulerInLockStepAt8kHz) {
  SimClock clock;
  RecordingWorld world(clock);
  SimTickWaiter waiter(clock, &world);
  SimCostTask inner(clock, 20'000);
  gimbal::fw::Scheduler sched;
  gimbal::fw::SchedulerConfig c;
  c.base_period_ns = 125'000;
  ASSERT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
  ASSERT_TRUE(sched.add_task(inner, gimbal::fw::TaskSpec{"inner"}).has_value());
  sched.start(125'000);
  ASSERT_TRUE(sched.run(waiter, clock, 8000).has_value());
  ASSERT_EQ(world.targets.size(), 8000U);
  EXPECT_EQ(world.targets.front(), 125'000U);
  EXPECT_EQ(world.targets.back(), 8000U * 125'000U);
  EXPECT_EQ(world.clock_at_call.back(), 7999U * 125'000U + 20'000U);
  EXPECT_EQ(sched.lateness().max_ns, 0U);
  EXPECT_EQ(sched.task_exec(0).min_ns, 20'000U);
  EXPECT_EQ(sched.counters().overruns, 0U);
}

}  // namespace
