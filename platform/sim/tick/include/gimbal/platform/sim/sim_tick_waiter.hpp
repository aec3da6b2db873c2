// SimTickWaiter: hal::TickWaiter of a lock-step simulation. wait_until(deadline) advances the
// simulated world to the deadline and then sets the SimClock to it, so the firmware sees the
// world as it is at its tick; nothing sleeps, the run is deterministic and faster than real
// time. Never moves time backwards: a deadline already past returns the current time at once
// and does not call the world.
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/hal/result.hpp"
#include "gimbal/hal/tick_waiter.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_cpu.hpp"
#include "gimbal/platform/sim/sim_world.hpp"

namespace gimbal::sim {

class SimTickWaiter final : public hal::TickWaiter {
 public:
  /// world and cpu may be null (the clock alone moves; no stalls). All must outlive the waiter.
  explicit SimTickWaiter(SimClock& clock, SimWorld* world = nullptr, SimCpu* cpu = nullptr)
      : clock_(clock), world_(world), cpu_(cpu) {}

  /// Waits done so far (deadlines in the future).
  [[nodiscard]] std::uint64_t advances() const { return advances_; }

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override;
  std::uint64_t DoMinPeriodNs() const override { return 1; }

  SimClock& clock_;
  SimWorld* world_;
  SimCpu* cpu_;
  std::uint64_t advances_ = 0;
};

}  // namespace gimbal::sim
