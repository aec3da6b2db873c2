// gimbal-sim --record FILE (without --can): the scenario through the firmware in lock-step
// (platform/sim/lockstep, as tests/lockstep runs it), with every CAN frame the firmware sends and
// receives written to FILE: the INS messages, the telemetry and the estimator's raw inputs
// (GMB_Est*). The capture's times are the simulated board clock in microseconds; a comment
// line gives the scenario epoch. Deterministic for a seed: the captures under tests/data are
// made this way (tests/data/README.md). Host-only.
#pragma once

#include <optional>
#include <string>

#include "gimbal/drivers/can/command_messages.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::companion {

/// A tuning run commanded as a host would (GMB_CmdTune on the host's side of the bus) at a
/// scenario time: `--tune-at` (docs/tuning.md, "In simulation").
struct TuneCommandAt {
  double at_s = 0.0;
  drivers::can::CmdTune command{};
};

struct RecordOptions {
  std::string path;
  std::string iface = "can0";
  std::string out_dir;  ///< summary.json and the series CSV ("" = none)
  bool quiet = false;
  std::optional<TuneCommandAt> tune;
};

/// Returns the process exit status (0 done, 1 the run failed: an error, or its verdict, as
/// gimbal-sim's, 2 a file could not be written).
int record_lockstep(const sim::SimConfig& config, const RecordOptions& options);

}  // namespace gimbal::companion
