// hal::MonotonicClock on Linux CLOCK_MONOTONIC: the epoch of every timestamp the Linux
// platform hands out (SocketCAN receive times, GPIO edge events).
#pragma once

#include <cstdint>

#include "gimbal/hal/clock.hpp"

namespace gimbal::platform::linux_os {

class LinuxMonotonicClock final : public hal::MonotonicClock {
 private:
  std::uint64_t DoNowNs() override;
};

/// CLOCK_MONOTONIC now, in nanoseconds (the same reading LinuxMonotonicClock returns).
[[nodiscard]] std::uint64_t monotonic_ns();

}  // namespace gimbal::platform::linux_os
