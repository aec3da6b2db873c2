#include "gimbal/platform/linux/monotonic_clock.hpp"

#include <cmath>
#include <cstdint>
#include <ctime>

namespace gimbal::platform::linux_os {

std::uint64_t monotonic_ns() {
  timespec t{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer (POSIX: EINVAL only for a bad clock id).
  (void)clock_gettime(CLOCK_MONOTONIC, &t);
  return ns_of(t);
}

std::int64_t realtime_minus_monotonic_ns() {
  constexpr std::uint64_t kWindowNs = 20'000;
  constexpr int kTries = 16;
  std::uint64_t best_window = ~std::uint64_t{0};
  std::int64_t best = 0;
  for (int i = 0; i < kTries && best_window > kWindowNs; ++i) {
    const std::uint64_t m0 = monotonic_ns();
    timespec r{};
    (void)clock_gettime(CLOCK_REALTIME, &r);
    const std::uint64_t m1 = monotonic_ns();
    const std::uint64_t window = m1 - m0;
    if (window < best_window) {
      best_window = window;
      const std::uint64_t real = static_cast<std::uint64_t>(r.tv_sec) * 1'000'000'000U +
                                 static_cast<std::uint64_t>(r.tv_nsec);
      best = static_cast<std::int64_t>(real) - static_cast<std::int64_t>(m0 + window / 2U);
    }
  }
  return best;
}

std::uint64_t monotonic_ns_of_unix_s(double unix_s) {
  // NaN, infinities, <= 0, and from kMaxUnixS on (int64 nanoseconds end in 2262): no time.
  if (!(unix_s > 0.0) || !(unix_s < kMaxUnixS)) {
    return 0U;
  }
  // Whole seconds and the fraction apart: unix_s * 1e9 as a double would keep only 256 ns.
  const double whole = std::floor(unix_s);
  const std::int64_t unix_ns =
      static_cast<std::int64_t>(whole) * 1'000'000'000LL + std::llround((unix_s - whole) * 1e9);
  std::int64_t t = 0;
  if (__builtin_sub_overflow(unix_ns, realtime_minus_monotonic_ns(), &t)) {
    return 0U;  // a realtime clock set before 1970: no time of this boot
  }
  return t <= 0 ? 0U : static_cast<std::uint64_t>(t);
}

std::uint64_t LinuxMonotonicClock::DoNowNs() { return monotonic_ns(); }

}  // namespace gimbal::platform::linux_os
