#include "gimbal/platform/sim/sim_tick_waiter.hpp"

namespace gimbal::sim {

gimbal::Result<std::uint64_t, hal::Error> SimTickWaiter::DoWaitUntil(std::uint64_t deadline_ns) {
  const std::uint64_t now_ns = clock_.time_ns();
  const std::uint64_t stall_ns = cpu_ != nullptr ? cpu_->take_stall() : 0;
  const std::uint64_t from_ns = deadline_ns > now_ns ? deadline_ns : now_ns;
  const std::uint64_t wake_ns = from_ns + stall_ns;
  if (wake_ns > now_ns) {
    if (world_ != nullptr) {
      world_->advance_to(wake_ns);
    }
    (void)clock_.set_ns(wake_ns);  // cannot fail: wake_ns is later than now
    ++advances_;
  }
  return clock_.time_ns();
}

}  // namespace gimbal::sim
