// SimCpu: the stalls of the simulated board's processor, for lock-step runs (fault injection,
// docs/firmware/faults.md). A stall of N ns is time in which no task runs: the SimTickWaiter
// that consults this CPU wakes the next tick N ns after its deadline (or after now, when the
// deadline is already past), with the world advanced through the stall. The scheduler then
// sees the late wake-up and the missed deadlines exactly as on a stalled real CPU.
//
// stall_next_wake() adds to the pending stall (saturating); the waiter takes it at its next
// wait. last_stall_ns() is the stall the last wait applied (0 when none), so a tick hook can
// tell the stall of the tick that just ran.
#pragma once

#include <cstdint>
#include <limits>

namespace gimbal::sim {

class SimCpu {
 public:
  /// The next wake-up comes ns later than it would (added to a stall already pending).
  void stall_next_wake(std::uint64_t ns) {
    const std::uint64_t room = std::numeric_limits<std::uint64_t>::max() - pending_ns_;
    pending_ns_ += ns < room ? ns : room;
  }
  /// For the tick waiter: the pending stall, now spent (0 when none).
  [[nodiscard]] std::uint64_t take_stall() {
    last_ns_ = pending_ns_;
    pending_ns_ = 0;
    if (last_ns_ > 0) {
      ++stalls_;
      stalled_ns_ += last_ns_;
    }
    return last_ns_;
  }
  [[nodiscard]] std::uint64_t pending_ns() const { return pending_ns_; }
  [[nodiscard]] std::uint64_t last_stall_ns() const { return last_ns_; }
  [[nodiscard]] std::uint64_t stalls() const { return stalls_; }
  [[nodiscard]] std::uint64_t stalled_ns() const { return stalled_ns_; }

 private:
  std::uint64_t pending_ns_ = 0;
  std::uint64_t last_ns_ = 0;
  std::uint64_t stalls_ = 0;
  std::uint64_t stalled_ns_ = 0;
};

}  // namespace gimbal::sim
