// Random fault schedules for the fault soak (docs/firmware/faults.md, "Soak"): drawn from a seed,
// deterministic, every kind of sim::FaultKind, in episodes separated by quiet gaps in which the
// firmware can recover. An episode is one fault or a cluster of two or three within 50 ms;
// each kind's parameters span both sides of the thresholds that make it fatal (DTG runs of 1 to
// 20 bad frames, storms of 1 to 60 ticks, stalls of 1 to 400 ticks and up to 200 ms), so the
// soak sees faults that must and faults that must not send the firmware to SAFE.
//
// The simulated board's encoders have no index: a count made uncertain (an illegal edge, lost
// edges) or lost (a storm) is never referenced again, so the firmware stays out of STABILIZE
// for the rest of the run (docs/firmware/health.md, "Encoder reference"). Those kinds are
// drawn only in the last part of each run (count_losing_from), so that the rest of the run
// keeps exercising recovery.
#pragma once

#include <cstdint>

#include "gimbal/scenario/fault_schedule.hpp"

namespace gimbal::soak {

struct ScheduleDraw {
  double start_s = 1.5;             ///< no fault before (alignment, the first fusions)
  double mean_gap_s = 2.0;          ///< quiet time after an episode: uniform in [0.5, 1.5] x this
  double cluster_p = 0.25;          ///< probability that an episode has two or three faults
  double end_margin_s = 1.0;        ///< no fault starts in the last second
  double count_losing_from = 0.75;  ///< fraction of the run before which none loses a count
};

/// An encoder fault that leaves the count uncertain or lost on a board without index.
[[nodiscard]] bool loses_count(sim::FaultKind kind);

/// The schedule of run `seed` over [0, duration_s), events in time order, at most
/// sim::kMaxFaultEvents of them. Same seed, same schedule.
[[nodiscard]] sim::FaultSchedule draw_schedule(std::uint64_t seed, double duration_s,
                                               const ScheduleDraw& draw = {});

/// One random event of `kind` at time_s (its parameters drawn as draw_schedule() does).
[[nodiscard]] sim::FaultEvent draw_event(sim::FaultKind kind, double time_s, std::uint64_t seed,
                                         std::uint64_t index);

}  // namespace gimbal::soak
