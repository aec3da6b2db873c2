// One fault-soak run (docs/firmware/faults.md, "Soak"): the paper scenario through the firmware
// in lock-step with a schedule drawn from the seed, the invariants checked at every tick, and a
// host on the board's CAN that asks the firmware out of SAFE (ModeReq = Align, every 100 ms)
// once the cause is gone. Deterministic: the same seed gives the same run, tick for tick.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gimbal/lockstep/fault_injector.hpp"
#include "gimbal/scenario/fault_schedule.hpp"
#include "soak_invariants.hpp"
#include "soak_schedule.hpp"

namespace gimbal::soak {

struct SoakRunConfig {
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  ScheduleDraw draw{};
  CheckLimits limits{};
  bool trace = false;  ///< print each fault, mode change, command and violation as it happens
};

struct SoakRunResult {
  std::uint64_t seed = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  sim::FaultSchedule schedule;
  sim::lockstep::FaultCounts applied{};
  std::vector<Violation> violations;
  std::uint64_t violation_count = 0;
  CheckStats stats{};
  std::uint64_t align_commands = 0;
  std::string run_error;  ///< the runner stopped (divergence, ...): itself a failure
  [[nodiscard]] bool ok() const { return violation_count == 0 && run_error.empty(); }
};

[[nodiscard]] SoakRunResult run_soak(const SoakRunConfig& config);

/// A failure's report: the seed and how to run it again, each violation with its time, and the
/// schedule's events from 2 s before the first one to it.
[[nodiscard]] std::string describe_failure(const SoakRunResult& r, double duration_s);

}  // namespace gimbal::soak
