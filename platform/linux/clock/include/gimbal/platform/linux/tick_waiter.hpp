// LinuxTickWaiter: hal::TickWaiter on CLOCK_MONOTONIC (docs/firmware/scheduler.md).
//
// wait_until(deadline_ns) sleeps with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), retried
// after a signal (EINTR) against the same absolute deadline, so a signal never shortens or
// stretches the period; then reads CLOCK_MONOTONIC (the same epoch as LinuxMonotonicClock).
// A deadline already past returns at once. Any other error is hal::Error::kInvalidArgument
// (EINVAL) or kIo.
//
// min_period_ns() is max(clock_getres(CLOCK_MONOTONIC), floor), floor kMinPeriodFloorNs
// (100 us, 10 kHz) unless the constructor is given another. Why 100 us: clock_getres reports
// 1 ns on any high-resolution-timer kernel, which says nothing about what a loop can keep.
// What bounds the period is the wake-up path: a SCHED_OTHER thread's timers are deferred by
// up to its timer slack (50 us by default, PR_SET_TIMERSLACK), and even a PREEMPT_RT board
// has tens of microseconds of worst-case wake-up latency (cyclictest). Below 100 us a period
// would be mostly that latency; 100 us keeps the 8 kHz inner rate (125 us) and 10 kHz.
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/hal/result.hpp"
#include "gimbal/hal/tick_waiter.hpp"

namespace gimbal::platform::linux_os {

inline constexpr std::uint64_t kMinPeriodFloorNs = 100'000;

class LinuxTickWaiter final : public hal::TickWaiter {
 public:
  explicit LinuxTickWaiter(std::uint64_t min_period_floor_ns = kMinPeriodFloorNs);

  /// Signals that interrupted a sleep (each one retried), for diagnostics.
  [[nodiscard]] std::uint64_t interrupted_sleeps() const { return interrupted_sleeps_; }
  /// What clock_getres(CLOCK_MONOTONIC) reported, in ns.
  [[nodiscard]] std::uint64_t clock_resolution_ns() const { return resolution_ns_; }

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override;
  std::uint64_t DoMinPeriodNs() const override { return min_period_ns_; }

  std::uint64_t resolution_ns_ = 1;
  std::uint64_t min_period_ns_;
  std::uint64_t interrupted_sleeps_ = 0;
};

}  // namespace gimbal::platform::linux_os
