#include "gimbal/platform/linux/monotonic_clock.hpp"

#include <cmath>
#include <ctime>

namespace gimbal::platform::linux_os {

std::uint64_t monotonic_ns() {
  timespec t{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer (POSIX: EINVAL only for a bad clock id).
  (void)clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000U +
         static_cast<std::uint64_t>(t.tv_nsec);
}

std::uint64_t monotonic_ns_of_unix_s(double unix_s) {
  timespec rt{};
  (void)clock_gettime(CLOCK_REALTIME, &rt);
  const std::uint64_t mono_now = monotonic_ns();
  const double rt_now = static_cast<double>(rt.tv_sec) + 1e-9 * static_cast<double>(rt.tv_nsec);
  const double t = static_cast<double>(mono_now) + (unix_s - rt_now) * 1e9;
  return t <= 0.0 ? 0U : static_cast<std::uint64_t>(std::llround(t));
}

std::uint64_t LinuxMonotonicClock::DoNowNs() { return monotonic_ns(); }

}  // namespace gimbal::platform::linux_os
