// hal::MonotonicClock on Linux CLOCK_MONOTONIC: the epoch of every timestamp the Linux
// platform hands out (SocketCAN receive times, GPIO edge events).
#pragma once

#include <cstdint>
#include <ctime>

#include "gimbal/estimator/units.hpp"
#include "gimbal/hal/clock.hpp"

namespace gimbal::platform::linux_os {

class LinuxMonotonicClock final : public hal::MonotonicClock {
 private:
  std::uint64_t DoNowNs() override;
};

/// CLOCK_MONOTONIC now, in nanoseconds (the same reading LinuxMonotonicClock returns). The
/// Linux platform's one reading of the clock: the SocketCAN and GPIO adapters use it too.
[[nodiscard]] std::uint64_t monotonic_ns();

/// A kernel timespec (a clock reading, a receive or edge timestamp) in nanoseconds; a negative
/// field (never from the kernel's clocks) reads as 0.
[[nodiscard]] constexpr std::uint64_t ns_of(const timespec& t) {
  if (t.tv_sec < 0 || t.tv_nsec < 0) {
    return 0;
  }
  return static_cast<std::uint64_t>(t.tv_sec) * est::units::kNsPerS +
         static_cast<std::uint64_t>(t.tv_nsec);
}

/// CLOCK_REALTIME minus CLOCK_MONOTONIC now, in ns: the realtime clock read between two
/// monotonic reads, against their midpoint. A read whose window is wider than 20 us (the thread
/// was preempted in it: in an emulated guest, stalls of 10-350 ms were seen) is taken again, up
/// to 16 times, keeping the narrowest window; the error is at most half of it.
[[nodiscard]] std::int64_t realtime_minus_monotonic_ns();

/// Unix seconds from which a time has no int64 nanosecond form (2^63 ns is in 2262).
inline constexpr double kMaxUnixS = 9.2e9;

/// The CLOCK_MONOTONIC time of a CLOCK_REALTIME instant given as Unix seconds (both clocks read
/// now): how two processes agree on a start time (gimbal-fw and gimbal-sim --start-at). 0 when
/// the instant has none: unix_s not finite, <= 0 or >= kMaxUnixS, or before this boot (the
/// monotonic time would be <= 0). Never undefined behaviour, whatever the double.
[[nodiscard]] std::uint64_t monotonic_ns_of_unix_s(double unix_s);

}  // namespace gimbal::platform::linux_os
