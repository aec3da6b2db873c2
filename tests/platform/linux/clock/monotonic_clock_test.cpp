// LinuxMonotonicClock reads CLOCK_MONOTONIC (the epoch of the platform's timestamps).
#include "gimbal/platform/linux/monotonic_clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <ctime>

namespace {

using gimbal::platform::linux_os::LinuxMonotonicClock;

std::uint64_t clock_monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000U +
         static_cast<std::uint64_t>(t.tv_nsec);
}

TEST(LinuxMonotonicClock, ReadsClockMonotonic) {
  LinuxMonotonicClock clock;
  gimbal::hal::MonotonicClock& hal_clock = clock;
  const std::uint64_t before = clock_monotonic_ns();
  const std::uint64_t now = hal_clock.now_ns();
  const std::uint64_t after = clock_monotonic_ns();
  EXPECT_LE(before, now);
  EXPECT_LE(now, after);
}

TEST(LinuxMonotonicClock, NeverDecreases) {
  LinuxMonotonicClock clock;
  std::uint64_t last = clock.now_ns();
  for (int i = 0; i < 100'000; ++i) {
    const std::uint64_t now = clock.now_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

}  // namespace
