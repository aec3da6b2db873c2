// gimbal-sim --can IFACE: the scenario's INS on a real CAN interface, in real time, for a
// gimbal-fw-sim (--can IFACE) that runs the plant (docs/firmware/app.md). It sends
// each INS message of the scenario's INS model at its receive time (validity + latency) on
// CLOCK_MONOTONIC, with scenario t = 0 at --start-at (both processes take the same value, so
// the INS and the plant's base motion agree), and reads the gimbal's telemetry back: the bias
// estimates and their sigmas, the mode, the loop timing. At the end it prints what it saw and,
// with --check, fails unless the estimator converged and the timing was reported.
// Host Linux only.
#pragma once

#include <string>

#include "gimbal/scenario/config.hpp"

namespace gimbal::companion {

struct CompanionOptions {
  std::string interface;
  double start_at_unix_s = 0.0;  ///< 0: now
  double duration_s = 30.0;      ///< scenario time to send
  bool check = false;            ///< exit status says whether the telemetry passed the checks
  /// --check: both bias sigmas end below this (deg/h) and at least min_reduction times below
  /// the first ones reported (gimbal-replay telemetry's --min-reduction, the same check). The
  /// defaults are the native check; the emulated QEMU guest (tools/vcan/run-socketcan-tests) passes
  /// weaker ones, as for the real-time replay.
  double max_bias_sigma_deg_h = 15.0;
  double min_reduction = 5.0;
  std::string json_path;    ///< the telemetry summary as JSON ("" = none)
  std::string record_path;  ///< capture file for what is sent and received ("" = none)
  bool quiet = false;
};

/// Returns the process exit status.
int run_can_companion(const sim::SimConfig& config, const CompanionOptions& options);

}  // namespace gimbal::companion
