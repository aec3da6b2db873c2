// LinuxTickWaiter: absolute-deadline waits on CLOCK_MONOTONIC, retried through signals, and
// the period floor. Every assertion is on ordering (never woke before the deadline), not on
// how long a sleep took.
#include "gimbal/platform/linux/tick_waiter.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdint>
#include <sys/time.h>

#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/platform/linux/monotonic_clock.hpp"

namespace {

using gimbal::platform::linux_os::kMinPeriodFloorNs;
using gimbal::platform::linux_os::LinuxMonotonicClock;
using gimbal::platform::linux_os::LinuxTickWaiter;
using gimbal::platform::linux_os::monotonic_ns;

TEST(LinuxTickWaiter, APastDeadlineReturnsTheCurrentTime) {
  LinuxTickWaiter waiter;
  const std::uint64_t before = monotonic_ns();
  const auto t = waiter.wait_until(before > 1000 ? before - 1000 : 0);
  ASSERT_TRUE(t.has_value());
  EXPECT_GE(*t, before);
  EXPECT_LE(*t, monotonic_ns());
}

TEST(LinuxTickWaiter, NeverWakesBeforeTheDeadline) {
  LinuxTickWaiter waiter;
  std::uint64_t deadline = monotonic_ns();
  for (int i = 0; i < 50; ++i) {
    deadline += 200'000;
    const auto t = waiter.wait_until(deadline);
    ASSERT_TRUE(t.has_value());
    ASSERT_GE(*t, deadline);
  }
}

volatile std::sig_atomic_t g_alarms = 0;
void on_alarm(int /*signal*/) { g_alarms = g_alarms + 1; }

TEST(LinuxTickWaiter, SignalsDoNotCutTheWaitShort) {
  struct sigaction action {};
  action.sa_handler = on_alarm;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: clock_nanosleep returns EINTR
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGALRM, &action, &previous), 0);
  itimerval every_ms{};
  every_ms.it_interval.tv_usec = 1000;
  every_ms.it_value.tv_usec = 1000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &every_ms, nullptr), 0);

  LinuxTickWaiter waiter;
  g_alarms = 0;
  const std::uint64_t deadline = monotonic_ns() + 30'000'000;
  const auto t = waiter.wait_until(deadline);

  const itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &previous, nullptr);
  ASSERT_TRUE(t.has_value());
  EXPECT_GE(*t, deadline);
  EXPECT_GT(g_alarms, 0);
  EXPECT_GT(waiter.interrupted_sleeps(), 0U);
}

TEST(LinuxTickWaiter, PeriodFloorKeeps8kHzAndRefusesFaster) {
  LinuxTickWaiter waiter;
  EXPECT_GE(waiter.min_period_ns(), kMinPeriodFloorNs);
  EXPECT_GE(waiter.min_period_ns(), waiter.clock_resolution_ns());
  EXPECT_LE(waiter.min_period_ns(), 125'000U);
  gimbal::fw::Scheduler sched;
  gimbal::fw::SchedulerConfig c;
  c.base_period_ns = 125'000;
  EXPECT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
  c.base_period_ns = 50'000;
  EXPECT_EQ(sched.configure(c, waiter.min_period_ns()).error(),
            gimbal::fw::SchedulerError::kPeriodBelowClock);
  EXPECT_EQ(LinuxTickWaiter(1).min_period_ns(), waiter.clock_resolution_ns());
}

/// Runs the scheduler on real time for a few ticks: ticks stay on the grid.
class Stamp final : public gimbal::fw::Task {
 public:
  void run(const gimbal::fw::TickInfo& tick) override {
    ok = ok && tick.wake_ns >= tick.deadline_ns;
    ++n;
  }
  bool ok = true;
  int n = 0;
};

TEST(LinuxTickWaiter, DrivesTheScheduler) {
  LinuxTickWaiter waiter;
  LinuxMonotonicClock clock;
  Stamp stamp;
  gimbal::fw::Scheduler sched;
  gimbal::fw::SchedulerConfig c;
  c.base_period_ns = 500'000;
  ASSERT_TRUE(sched.configure(c, waiter.min_period_ns()).has_value());
  ASSERT_TRUE(sched.add_task(stamp, gimbal::fw::TaskSpec{"stamp"}).has_value());
  const std::uint64_t start = monotonic_ns() + 500'000;
  sched.start(start);
  ASSERT_TRUE(sched.run(waiter, clock, 20).has_value());
  EXPECT_TRUE(stamp.ok);
  EXPECT_EQ(sched.counters().ticks, 20U);
  EXPECT_EQ(stamp.n, 20);
  EXPECT_GE(clock.now_ns(), start + 19U * 500'000U);
}

}  // namespace
