#include "gimbal/platform/sim/sim_tick_waiter.hpp"

namespace gimbal::platform::sim {

std::expected<std::uint64_t, hal::Error> SimTickWaiter::DoWaitUntil(std::uint64_t deadline_ns) {
  if (deadline_ns > clock_.time_ns()) {
    if (world_ != nullptr) {
      world_->advance_to(deadline_ns);
    }
    (void)clock_.set_ns(deadline_ns);  // cannot fail: deadline_ns is later than now
    ++advances_;
  }
  return clock_.time_ns();
}

}  // namespace gimbal::platform::sim
