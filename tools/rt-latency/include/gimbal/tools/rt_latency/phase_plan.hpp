// PhasePlan: where the scheduler's and cyclictest's wake-up grids sit when they run at the
// same time on one CPU (gimbal-rt-latency --concurrent-cpu; docs/performance.md, "Concurrent
// runs on one CPU"). Both grids start on a whole second of CLOCK_MONOTONIC (cyclictest's
// through --secaligned) plus a phase, so that the two threads never wake together; the
// phases swap every round so that each program spends as many ticks at each phase (the
// kernel's tick fires on whole milliseconds, and a phase just after it is slightly worse).
#pragma once

#include <cstdint>
#include <expected>
#include <string>

namespace gimbal::tools::rt_latency {

struct Phases {
  std::uint64_t scheduler_us = 0;
  std::uint64_t cyclictest_us = 0;
};

class PhasePlan {
 public:
  /// period_us must divide one second (so any whole second starts both grids); a phase < 0
  /// takes its default (a quarter of the period for the scheduler, three quarters for
  /// cyclictest); each phase must be below the period, and the two must differ.
  static std::expected<PhasePlan, std::string> make(std::uint64_t period_us,
                                                    std::int64_t scheduler_phase_us,
                                                    std::int64_t cyclictest_phase_us);

  /// Round r's phases: the given ones in even rounds, swapped in odd rounds.
  [[nodiscard]] Phases for_round(unsigned round) const;

  /// The scheduler's first deadline in round r, started at now_ns: one period after the
  /// second that cyclictest would align to at now_ns (the next whole second, or the one after
  /// when 100 ms or less are left: cyclictest's rule), plus the round's phase.
  [[nodiscard]] std::uint64_t first_deadline_ns(unsigned round, std::uint64_t now_ns) const;

  [[nodiscard]] const Phases& base() const { return base_; }

 private:
  PhasePlan(std::uint64_t period_us, Phases base) : period_us_(period_us), base_(base) {}
  std::uint64_t period_us_;
  Phases base_;
};

}  // namespace gimbal::tools::rt_latency
