// Test doubles of the scheduler's time: a fake monotonic clock, a fake waiter that jumps the
// clock to the deadline (plus a scripted wake-up latency), and tasks that "take time" by
// advancing the fake clock. Nothing sleeps: every test is deterministic.
#pragma once

#include <cstdint>
#include <expected>
#include <functional>
#include <vector>

#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/tick_waiter.hpp"

namespace gimbal::fw::test {

class FakeClock final : public hal::MonotonicClock {
 public:
  std::uint64_t t_ns = 0;
  std::uint64_t reads = 0;

 private:
  std::uint64_t DoNowNs() override {
    ++reads;
    return t_ns;
  }
};

class FakeWaiter final : public hal::TickWaiter {
 public:
  explicit FakeWaiter(FakeClock& clock, std::uint64_t min_period_ns = 1)
      : clock_(clock), min_period_ns_(min_period_ns) {}

  /// Added to the wake time of every wait (the kernel's wake-up latency).
  std::uint64_t latency_ns = 0;
  /// Returns an error for the next `fail_next` waits.
  int fail_next = 0;
  std::vector<std::uint64_t> deadlines;

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override {
    if (fail_next > 0) {
      --fail_next;
      return std::unexpected(hal::Error::kTimeout);
    }
    deadlines.push_back(deadline_ns);
    if (clock_.t_ns < deadline_ns) {
      clock_.t_ns = deadline_ns;
    }
    clock_.t_ns += latency_ns;
    return clock_.t_ns;
  }
  std::uint64_t DoMinPeriodNs() const override { return min_period_ns_; }

  FakeClock& clock_;
  std::uint64_t min_period_ns_;
};

/// A task that records the ticks it ran in and advances the clock by cost_ns (or by what
/// cost_of(tick) says).
class FakeTask final : public Task {
 public:
  FakeTask(FakeClock& clock, std::uint64_t cost) : cost_ns(cost), clock_(clock) {}

  std::uint64_t cost_ns;
  std::function<std::uint64_t(const TickInfo&)> cost_of;
  std::vector<TickInfo> ticks;

  void run(const TickInfo& tick) override {
    ticks.push_back(tick);
    clock_.t_ns += cost_of ? cost_of(tick) : cost_ns;
  }

  [[nodiscard]] std::vector<std::uint64_t> indices() const {
    std::vector<std::uint64_t> out;
    for (const TickInfo& t : ticks) {
      out.push_back(t.index);
    }
    return out;
  }

 private:
  FakeClock& clock_;
};

}  // namespace gimbal::fw::test
