#include "gimbal/platform/sim/sim_clock.hpp"

namespace gimbal::sim {

bool SimClock::set_ns(std::uint64_t t_ns) {
  if (t_ns < now_ns_) {
    return false;
  }
  now_ns_ = t_ns;
  return true;
}

void SimClock::advance_ns(std::uint64_t dt_ns) { now_ns_ += dt_ns; }

}  // namespace gimbal::sim
