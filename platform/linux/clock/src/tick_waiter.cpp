#include "gimbal/platform/linux/tick_waiter.hpp"

#include <cerrno>
#include <ctime>

#include "gimbal/platform/linux/monotonic_clock.hpp"

namespace gimbal::platform::linux_os {

LinuxTickWaiter::LinuxTickWaiter(std::uint64_t min_period_floor_ns) {
  timespec res{};
  if (clock_getres(CLOCK_MONOTONIC, &res) == 0) {
    resolution_ns_ = static_cast<std::uint64_t>(res.tv_sec) * 1'000'000'000U +
                     static_cast<std::uint64_t>(res.tv_nsec);
  }
  if (resolution_ns_ == 0) {
    resolution_ns_ = 1;
  }
  min_period_ns_ = resolution_ns_ > min_period_floor_ns ? resolution_ns_ : min_period_floor_ns;
}

gimbal::Result<std::uint64_t, hal::Error> LinuxTickWaiter::DoWaitUntil(std::uint64_t deadline_ns) {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000U);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000U);
  int rc = 0;
  while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr)) == EINTR) {
    ++interrupted_sleeps_;
  }
  if (rc != 0) {
    return std::unexpected(rc == EINVAL ? hal::Error::kInvalidArgument : hal::Error::kIo);
  }
  return monotonic_ns();
}

}  // namespace gimbal::platform::linux_os
