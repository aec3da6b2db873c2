#include "gimbal/lockstep/real_time_world_waiter.hpp"

#include <algorithm>

namespace gimbal::sim::lockstep {

bool RealTimeWorldWaiter::stop_now() {
  const bool asked = limits_.stop != nullptr && limits_.stop->load(std::memory_order_relaxed);
  const bool over = limits_.stop_at_ns != 0 && clock_.now_ns() >= limits_.stop_at_ns;
  stopped_ = stopped_ || asked || over;
  return stopped_;
}

gimbal::Result<std::uint64_t, hal::Error> RealTimeWorldWaiter::DoWaitUntil(
    std::uint64_t deadline_ns) {
  auto woke = real_.wait_until(deadline_ns);
  if (!woke) {
    return woke;
  }
  const std::uint64_t slice = std::max<std::uint64_t>(limits_.slice_ns, 1);
  while (board_.clock().time_ns() < deadline_ns) {
    if (stop_now()) {
      return std::unexpected(hal::Error::kTimeout);
    }
    if (limits_.wake_late_ns != 0 && clock_.now_ns() > deadline_ns + limits_.wake_late_ns) {
      break;  // the timer's tick: the firmware wakes late with what the world has
    }
    board_.advance_to(std::min(deadline_ns, board_.clock().time_ns() + slice));
  }
  // The firmware wakes when its devices have the tick's data: after the world got there, so a
  // world that takes longer than a period shows as lateness (and, past the limit, a stall).
  return clock_.now_ns();
}

}  // namespace gimbal::sim::lockstep
