// The gimbal's telemetry in a capture (GMB_Tlm*: docs/protocols/can.md), decoded through the
// host-side receiver into one row per GMB_TlmStatus frame (50 Hz by default), for CSV, plots
// (tools/plot/gimbal-plot) and checks (gimbal-replay telemetry --check-converged: the
// real-time replay on vcan in CI). Host-only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gimbal/replay/capture_input.hpp"

namespace gimbal::replay {

struct TelemetryRow {
  double t_s = 0.0;  ///< capture time from the first frame of the capture
  std::uint32_t mode = 0;
  bool aligned = false;
  /// bit i: the i-th fault flag of GMB_TlmStatus, in DBC order (bits 0-10: FlagInsSilent ..
  /// FlagCmdRejected), then bit 11: FlagEncoderUnreferenced (the DBC's bit 30, after Aligned,
  /// HoldActive and EarthFixed, which have columns of their own or none).
  std::uint32_t status_flags = 0;
  double attitude_deg[3] = {0, 0, 0};
  double bias_deg_h[3] = {0, 0, 0};
  double bias_sigma_deg_h[3] = {0, 0, 0};
  double inner_exec_max_us = 0, inner_late_max_us = 0, est_exec_max_us = 0;
  double inner_exec_mean_us = 0, inner_late_mean_us = 0, est_exec_mean_us = 0;
  std::uint32_t dtg_faults = 0, encoder_faults = 0, ins_rejects = 0, can_rx_rejects = 0,
                overruns = 0, bus_off_events = 0;  ///< modulo 256, as sent
};

struct TelemetryResult {
  std::vector<TelemetryRow> rows;
  InputReport input;
  /// INS frames seen: their capture time minus their validity (time tag) in us: min, mean,
  /// max (how late the INS reached the bus, as candump saw it).
  std::uint64_t ins_frames = 0;
  double ins_age_min_us = 0, ins_age_mean_us = 0, ins_age_max_us = 0;
};

[[nodiscard]] TelemetryResult decode_telemetry(const LoadedCapture& capture);

[[nodiscard]] std::string telemetry_csv(const std::vector<TelemetryRow>& rows);

struct ConvergenceCheck {
  double max_sigma_deg_h = 15.0;  ///< last DTG-axis bias sigmas below this
  double min_reduction = 5.0;     ///< and below the first reported ones divided by this
};

/// Empty when the telemetry ends in STABILIZE, aligned, after at least one second aligned;
/// else each failed condition.
[[nodiscard]] std::vector<std::string> check_running(const TelemetryResult& t);

/// check_running(), and the bias sigmas converged; else each failed condition.
[[nodiscard]] std::vector<std::string> check_converged(const TelemetryResult& t,
                                                       const ConvergenceCheck& c);

}  // namespace gimbal::replay
