// FaultInjector: applies a sim::FaultSchedule ([faults], docs/firmware/faults.md) to a SimBoard,
// once before every tick, in the lock-step runs and in gimbal-fw-sim.
//
//   auto faults = FaultInjector::create(board, config.faults);    // lock-step (board.cpu())
//   ...before each tick:  faults->before_tick(t_next_s)            // scenario time of that tick
//   gimbal-fw:  FaultInjector::create(board, schedule, busy_stall(clock)), then
//               faults->before_next_tick() after each tick
//
// before_tick(t) applies every event with time_s <= t not yet applied (in time order, the
// schedule's order at equal times), then what is active at t: the windows (DTG stuck, INS
// silence, stale tags, frozen counter; CAN floods run on the wire by themselves) and the
// per-tick repeats (encoder glitches, spurious index pulses, storms, CPU stalls). So an event
// acts from the first tick at or after its time:
// - DTG frames: the next transfers (that tick's read); encoder edges, INS frames and CAN frames:
//   the world's step to that tick and after; CPU stall: that tick's wake-up comes late.
// - CAN rules carry their count (a can_drop of count 100 is one rule); every event adds at most
//   one rule and the wire holds kMaxFaultRules >= kMaxFaultEvents pending ones, so no schedule
//   can fill it. A bus-off holds the gimbal's node off for duration_s whatever recover() does.
// The CPU stall: in lock-step the board's SimCpu (the next wake-up comes stall_s late, the
// world advanced through it: the scheduler sees the missed deadlines); in real time a busy
// wait on the given clock right after the tick (so the next tick wakes that late).
// Host-only (tools/): allocates at construction.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gimbal/hal/clock.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/scenario/fault_schedule.hpp"

namespace gimbal::sim::lockstep {

/// Makes a CPU stall of ns nanoseconds.
using CpuStall = std::function<void(std::uint64_t ns)>;

/// Real time: spins on clock until ns have passed.
[[nodiscard]] CpuStall busy_stall(hal::MonotonicClock& clock);

/// Events applied so far, by kind (FaultKind order).
using FaultCounts = std::array<std::uint64_t, sim::kFaultKindCount>;

class FaultInjector {
 public:
  /// Refuses a schedule validate_faults() refuses, and CAN or INS faults on a board without a
  /// simulated wire (Can::kExternal), naming the event. stall empty: the board's SimCpu.
  [[nodiscard]] static std::expected<FaultInjector, std::string> create(
      SimBoard& board, const sim::FaultSchedule& schedule, CpuStall stall = {});

  /// Applies what is due at the tick at scenario time t_next_s (t_next_s never decreasing). An
  /// error names the event a device refused (none can with a valid schedule).
  [[nodiscard]] std::expected<void, std::string> before_tick(double t_next_s);
  /// before_tick(scenario time + one inner period) once the board's scenario has started;
  /// nothing before.
  [[nodiscard]] std::expected<void, std::string> before_next_tick();

  [[nodiscard]] const FaultCounts& applied() const { return applied_; }
  [[nodiscard]] std::uint64_t applied_total() const;
  /// Something the injector drives is active at the last before_tick(): a window, a repeat.
  [[nodiscard]] bool active() const { return !windows_.empty() || !repeats_.empty(); }
  /// Time of the next event not yet applied (+inf when none).
  [[nodiscard]] double next_event_s() const;
  /// The last scenario time at which the injector applied or drove something (-inf if never).
  [[nodiscard]] double last_activity_s() const { return last_activity_s_; }
  [[nodiscard]] const sim::FaultSchedule& schedule() const { return schedule_; }

 private:
  FaultInjector(SimBoard& board, sim::FaultSchedule schedule, CpuStall stall);

  /// A per-tick action of an event: ticks_left more ticks (0: until its window ends).
  struct Repeat {
    std::size_t event;
    std::uint32_t ticks_left;
  };

  [[nodiscard]] std::expected<void, std::string> start(std::size_t i);
  void tick_action(const sim::FaultEvent& e);
  void apply_windows(double t_s);
  [[nodiscard]] std::uint64_t clock_ns_of(double scenario_s) const;
  [[nodiscard]] std::string refused(std::size_t i, const char* why) const;

  SimBoard* board_;
  sim::FaultSchedule schedule_;
  CpuStall stall_;
  std::vector<std::size_t> order_;    ///< event indices by time
  std::size_t next_ = 0;              ///< into order_
  std::vector<std::size_t> windows_;  ///< started window events not yet over
  std::vector<Repeat> repeats_;
  FaultCounts applied_{};
  std::array<bool, sim::kFaultKindCount> has_kind_{};  ///< kinds in the schedule
  double last_activity_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace gimbal::sim::lockstep
