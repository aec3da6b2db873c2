// SimClock: the hal::MonotonicClock of a lock-step simulation. Its time moves only when the
// simulation loop says so (set_ns / advance_ns); the firmware side only reads it (now_ns()).
// Monotonic by construction: set_ns() to an earlier time is refused and leaves the time as is.
#pragma once

#include <cstdint>

#include "gimbal/hal/clock.hpp"

namespace gimbal::sim {

class SimClock final : public hal::MonotonicClock {
 public:
  explicit SimClock(std::uint64_t start_ns = 0) : now_ns_(start_ns) {}

  /// Moves the time to t_ns; false (time unchanged) when t_ns is earlier than now.
  bool set_ns(std::uint64_t t_ns);
  /// Moves the time on by dt_ns.
  void advance_ns(std::uint64_t dt_ns);
  /// The time, for the simulation side (same value as now_ns()).
  [[nodiscard]] std::uint64_t time_ns() const { return now_ns_; }

 private:
  std::uint64_t DoNowNs() override { return now_ns_; }
  std::uint64_t now_ns_;
};

}  // namespace gimbal::sim
