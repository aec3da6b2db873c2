// LinuxMonotonicClock reads CLOCK_MONOTONIC (the epoch of the platform's timestamps).
#include "gimbal/platform/linux/monotonic_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

TEST(MonotonicOfUnix, NowIsNowAndAStartInTheFutureIsAhead) {
  using gimbal::platform::linux_os::monotonic_ns_of_unix_s;
  timespec r{};
  clock_gettime(CLOCK_REALTIME, &r);
  const double now_s = static_cast<double>(r.tv_sec) + 1e-9 * static_cast<double>(r.tv_nsec);
  const std::uint64_t m = clock_monotonic_ns();
  const std::uint64_t at = monotonic_ns_of_unix_s(now_s + 10.0);
  // Within 1 s of now + 10 s (the two clocks read a little apart; the VM may stall).
  EXPECT_GT(at, m + 9'000'000'000ULL);
  EXPECT_LT(at, m + 11'000'000'000ULL);
}

TEST(MonotonicOfUnix, ATimeWithNoMonotonicFormIsZeroWithoutUndefinedBehaviour) {
  using gimbal::platform::linux_os::kMaxUnixS;
  using gimbal::platform::linux_os::monotonic_ns_of_unix_s;
  // Before this boot (1 s after 1970), not a time, beyond int64 nanoseconds (1e13 s once made
  // whole * 1e9 overflow: signed-overflow UB, which UBSan reports), the limit itself.
  for (const double s :
       {1.0, 0.0, -5.0, std::nan(""), HUGE_VAL, -HUGE_VAL, 1e13, 1e300, kMaxUnixS}) {
    EXPECT_EQ(monotonic_ns_of_unix_s(s), 0U) << s;
  }
  EXPECT_GT(monotonic_ns_of_unix_s(kMaxUnixS - 1e6), 0U);  // still a time of this boot
}

}  // namespace
