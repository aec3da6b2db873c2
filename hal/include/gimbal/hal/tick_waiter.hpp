// TickWaiter: how a fixed-rate loop waits for its next deadline (docs/firmware/scheduler.md).
//
// Contract:
// - wait_until(deadline_ns) returns once the monotonic time (the same epoch as the platform's
//   hal::MonotonicClock) has reached deadline_ns, with the time read right after waking. In a
//   lock-step simulation it advances the simulated world and its clock to the deadline.
// - A deadline already past returns at once (with the current time); the returned time is
//   never earlier than deadline_ns on success.
// - An error (hal::Error) means the wait could not be done; the caller may retry.
// - min_period_ns() is the shortest period the waiter can keep; a loop configured faster is
//   refused at start-up (SchedulerError::kPeriodBelowClock).
// Linux: platform/linux/clock (LinuxTickWaiter, clock_nanosleep TIMER_ABSTIME);
// simulation: platform/sim/tick (SimTickWaiter).
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

class TickWaiter {
 public:
  virtual ~TickWaiter() = default;

  /// Waits until the monotonic time reaches deadline_ns (in simulation: advances the simulated
  /// world to it) and returns the monotonic time read right after waking. A deadline already
  /// past returns at once.
  [[nodiscard]] gimbal::Result<std::uint64_t, Error> wait_until(std::uint64_t deadline_ns) {
    return DoWaitUntil(deadline_ns);
  }

  /// Shortest period this waiter can keep; configs asking for a faster rate are refused.
  [[nodiscard]] std::uint64_t min_period_ns() const { return DoMinPeriodNs(); }

 private:
  virtual gimbal::Result<std::uint64_t, Error> DoWaitUntil(std::uint64_t deadline_ns) = 0;
  virtual std::uint64_t DoMinPeriodNs() const = 0;
};

}  // namespace gimbal::hal
