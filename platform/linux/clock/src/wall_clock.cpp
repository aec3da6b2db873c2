#include "gimbal/platform/linux/wall_clock.hpp"

#include <ctime>

namespace gimbal::platform::linux_os {

gimbal::Result<double, hal::Error> RealtimeWallClock::DoUnixTimeS() {
  timespec t{};
  if (clock_gettime(CLOCK_REALTIME, &t) != 0) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  const double s = static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
  if (s < kEarliestUnixTimeS) {
    return std::unexpected(hal::Error::kUnavailable);
  }
  return s;
}

}  // namespace gimbal::platform::linux_os
