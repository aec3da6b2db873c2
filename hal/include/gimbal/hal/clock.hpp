// A monotonic clock, injected everywhere time is needed (STYLE.md: time is injected).
// Contract: now_ns() never decreases; its epoch is arbitrary (boot, or the simulation's start).
// Linux: CLOCK_MONOTONIC (platform/linux); simulation: advanced only by the simulation loop.
#pragma once

#include <cstdint>

namespace gimbal::hal {

class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  [[nodiscard]] std::uint64_t now_ns() { return DoNowNs(); }

 private:
  virtual std::uint64_t DoNowNs() = 0;
};

}  // namespace gimbal::hal
