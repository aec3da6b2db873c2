// Host -> gimbal commands (drivers/can/gimbal.dbc, docs/protocols/can.md), and the mode and
// command-result values shared with telemetry.
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

/// Modes as telemetry reports them (GMB_TlmStatus.Mode) and commands request them
/// (GMB_CmdMode.ModeReq, where 0 means "no change").
/// kTune is reported only: a tuning run is entered by its own command, with its parameters.
enum class Mode : std::uint8_t { kBoot = 0, kAlign, kStabilize, kSlew, kCage, kSafe, kTune };
enum class CmdResult : std::uint8_t {
  kNone = 0,
  kAccepted,
  kRejectedE2e,
  kRejectedRange,
  kRejectedTransition
};

// ---- host -> gimbal commands (each 50 ms) ----

struct CmdMode {
  static constexpr std::uint16_t kId = 0x120;
  static constexpr const char* kName = "GMB_CmdMode";
  static constexpr std::uint32_t kPeriodMs = 50;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::integer("ModeReq", 12, 4, 5.0), spec::flag("HoldReq", 16),
      spec::flag("EarthFixedReq", 17),      spec::flag("BiasResetReq", 18),
      spec::rate("SlewRateQ", 32, 100.0),   spec::rate("SlewRateR", 48, 100.0)};
  std::uint32_t mode_req = 0;  ///< Mode value, 0 = no change
  bool hold = false;
  bool earth_fixed = false;
  bool bias_reset = false;    ///< acted on at its 0 -> 1 edge
  double slew_q_rad_s = 0.0;  ///< sight-line rate about y of m
  double slew_r_rad_s = 0.0;  ///< sight-line rate about z of m
  auto fields() {
    return std::tie(mode_req, hold, earth_fixed, bias_reset, slew_q_rad_s, slew_r_rad_s);
  }
};

struct CmdCage {
  static constexpr std::uint16_t kId = 0x121;
  static constexpr const char* kName = "GMB_CmdCage";
  static constexpr std::uint32_t kPeriodMs = 50;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::angle("CageAz", 32), spec::elevation("CageEl", 48)};
  double az_rad = 0.0;  ///< psi_m
  double el_rad = 0.0;  ///< theta_m
  auto fields() { return std::tie(az_rad, el_rad); }
};

/// A tuning run (docs/tuning.md), sent once: TuneStart 1 starts one on TuneAxis with the
/// excitation TuneKind (0 sweep, 1 multisine, 2 PRBS) of TuneAmplitude over TuneFStart ..
/// TuneFEnd for TuneDuration; TuneStart 0 stops a run. The firmware checks the values against
/// its limits ([firmware.tune]) and the mode (STABILIZE or CAGE).
struct CmdTune {
  static constexpr std::uint16_t kId = 0x122;
  static constexpr const char* kName = "GMB_CmdTune";
  static constexpr std::uint32_t kPeriodMs = 0;  ///< event: sent when the host asks
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::integer("TuneAxis", 12, 1, 1.0),
      spec::integer("TuneKind", 13, 2, 2.0),
      spec::flag("TuneStart", 15),
      spec::scaled("TuneAmplitude", 16, 16, false, 0.0005, 0.0, 32.7675, 1.0),
      spec::scaled("TuneFStart", 32, 12, false, 0.05, 0.0, 204.75, 1.0),
      spec::scaled("TuneFEnd", 44, 10, false, 1.0, 0.0, 1023.0, 1.0),
      spec::scaled("TuneDuration", 54, 10, false, 1.0, 0.0, 1023.0, 1.0)};
  std::uint32_t axis = 1;  ///< 0 azimuth, 1 elevation
  std::uint32_t kind = 0;  ///< 0 sweep, 1 multisine, 2 PRBS
  bool start = false;
  double amplitude_N_m = 0.0;
  double f_start_hz = 0.0;
  double f_end_hz = 0.0;
  double duration_s = 0.0;
  auto fields() {
    return std::tie(axis, kind, start, amplitude_N_m, f_start_hz, f_end_hz, duration_s);
  }
};

}  // namespace gimbal::drivers::can
