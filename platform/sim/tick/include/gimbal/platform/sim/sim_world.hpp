// SimWorld: the physics face of the simulated platform (plant, sensors, buses), advanced by the
// lock-step tick waiter before the firmware's clock moves (docs/firmware/scheduler.md).
#pragma once

#include <cstdint>

namespace gimbal::sim {

class SimWorld {
 public:
  virtual ~SimWorld() = default;
  /// Brings the simulated world to time t_ns (never called with a time earlier than before).
  virtual void advance_to(std::uint64_t t_ns) = 0;
};

}  // namespace gimbal::sim
