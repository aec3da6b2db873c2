#include "gimbal/platform/linux/monotonic_clock.hpp"

#include <ctime>

namespace gimbal::platform::linux_os {

std::uint64_t monotonic_ns() {
  timespec t{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer (POSIX: EINVAL only for a bad clock id).
  (void)clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000U +
         static_cast<std::uint64_t>(t.tv_nsec);
}

std::uint64_t LinuxMonotonicClock::DoNowNs() { return monotonic_ns(); }

}  // namespace gimbal::platform::linux_os
