// RealTimeWorldWaiter: the tick waiter of a simulated board in real time (gimbal-fw --platform
// sim). It waits on the platform's waiter, then moves the board's world to the tick's deadline,
// so the DTG samples are on the tick grid, as on a board whose inner loop is paced by the DTG's
// output data rate; the firmware stamps its estimator steps with the deadline (the time its
// samples stand for), on the same clock as the CAN receive times. The wake time it returns is
// read after the world got to the deadline: the firmware's devices have the tick's data only
// then, so a world slower than real time shows in the lateness.
//
// A host too slow for the world (a large plant_substeps, an emulated CPU) makes the world fall
// behind: each wait then simulates all the time since the last one, which may take seconds.
// The world is therefore moved in slices of at most slice_ns, and between two slices the
// waiter looks at the stop request and at the run's end on the platform clock: either ends
// the wait at once with hal::Error::kTimeout (the world stays where it got to), so a stop is
// honoured within one slice's computation however far behind the world is.
// A board's tick comes from a timer whatever its sensors do, and its scheduler judges a late
// wake-up as a stall. So a wait that is still moving the world wake_late_ns after its deadline
// wakes the firmware then, the world short of the deadline (its devices hold older data), and
// the scheduler sees the lateness (firmware fatal_tick_lateness_ns: the firmware's main sets
// wake_late_ns just past it); the next wait goes on from where the world got to. Without it a
// world far enough behind would spend a whole run inside one wait, and the stall would never
// be seen (a 1-s run under qemu-aarch64 had one such wait of 0.8 s and ended in ALIGN).
// Host-only.
#pragma once

#include <atomic>
#include <cstdint>
#include <expected>

#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/tick_waiter.hpp"
#include "gimbal/lockstep/sim_board.hpp"

namespace gimbal::sim::lockstep {

struct WorldWaitLimits {
  const std::atomic<bool>* stop = nullptr;  ///< a stop request (a signal handler's flag)
  std::uint64_t stop_at_ns = 0;             ///< the run's end on the platform clock; 0: none
  std::uint64_t slice_ns = 1'000'000;       ///< world time moved between two checks
  std::uint64_t wake_late_ns = 0;  ///< wake this long after the deadline however far the world
                                   ///< got; 0: only once the world is at the deadline
};

class RealTimeWorldWaiter final : public hal::TickWaiter {
 public:
  /// real: the platform's waiter; clock: the platform's clock (the one stop_at_ns is on).
  RealTimeWorldWaiter(hal::TickWaiter& real, hal::MonotonicClock& clock, SimBoard& board,
                      const WorldWaitLimits& limits = {})
      : real_(real), clock_(clock), board_(board), limits_(limits) {}

  /// The run's end on the platform clock (0: none), once it is known.
  void set_stop_at_ns(std::uint64_t t_ns) { limits_.stop_at_ns = t_ns; }
  /// The bound on a wait's lateness (WorldWaitLimits::wake_late_ns), once the firmware's is known.
  void set_wake_late_ns(std::uint64_t ns) { limits_.wake_late_ns = ns; }
  /// True once a wait ended because of the stop request or the run's end.
  [[nodiscard]] bool stopped() const { return stopped_; }

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override;
  [[nodiscard]] std::uint64_t DoMinPeriodNs() const override { return real_.min_period_ns(); }
  [[nodiscard]] bool stop_now();

  hal::TickWaiter& real_;
  hal::MonotonicClock& clock_;
  SimBoard& board_;
  WorldWaitLimits limits_;
  bool stopped_ = false;
};

}  // namespace gimbal::sim::lockstep
