// The firmware's operating modes as an explicit state machine (docs/firmware/modes.md: the
// diagram, the transition table, the command table).
//
// Pure logic: no clock reads (every time is a now_ns passed in, any monotonic base), no heap,
// no exceptions. The app builds ModeConditions from the drivers, the estimator and the health
// monitor, calls step() once per tick and command()/cage_command() for each decoded,
// range-checked command frame (drivers::can::Receiver), and applies outputs().
//
// Contract with the app (the machine relies on it):
// - drivers_ready is false while the drivers are being (re)started, in particular from the
//   request_driver_restart one-shot until the restarted drivers run again.
// - estimator_aligned is false from request_align until the estimator has re-initialised.
//   (BOOT -> ALIGN and ALIGN -> STABILIZE also wait to have seen the condition false once after
//   a restart or a re-alignment request, so a stale true from before is never taken.)
// - fatal_fault is the health monitor's latched fatal (HealthReactions::fatal).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/can/command_messages.hpp"

namespace gimbal::fw {

using drivers::can::CmdResult;
using drivers::can::Mode;

inline constexpr std::size_t kModeCount = 7;

struct ModeConditions {
  bool drivers_ready = false;  ///< DTG running, encoders initialised
  bool ins_healthy = false;    ///< INS neither silent nor invalid
  bool encoders_healthy = false;
  bool estimator_aligned = false;
  bool fatal_fault = false;  ///< HealthReactions::fatal (latched)
};

struct ModeOutputs {
  bool torque_enabled = false;
  bool bias_correction = false;  ///< inner loop subtracts the bias estimate
  bool hold_active = false;      ///< STABILIZE with HoldReq: close the outer loop on the attitude
  bool earth_fixed = false;      ///< command the earth rate seen in m as the rate set-point
  bool request_align = false;    ///< level, in ALIGN: initialise from the next healthy INS sample
  bool request_bias_reset = false;      ///< one-shot (see ModeMachine, "one-shots")
  bool request_driver_restart = false;  ///< one-shot, leaving SAFE
  bool tune_active = false;             ///< TUNE: add the excitation to the torque
};

enum class TransitionReason : std::uint8_t {
  kNone = 0,                 ///< after reset()
  kDriversReady,             ///< BOOT -> ALIGN
  kAligned,                  ///< ALIGN -> STABILIZE
  kCommand,                  ///< an accepted ModeReq
  kFatalFault,               ///< any -> SAFE
  kInsLostDuringAlign,       ///< ALIGN -> ALIGN: alignment restarted
  kEncodersLostDuringAlign,  ///< ALIGN -> ALIGN: alignment restarted
  kAlignmentLost,            ///< STABILIZE/SLEW -> ALIGN: estimator no longer aligned
  kSlewCommandTimeout,       ///< SLEW -> STABILIZE: no command frame for slew_command_timeout_ns
  kBootTimeout,              ///< BOOT -> SAFE: drivers not ready within boot_timeout_ns
  kSafeExitCommand,          ///< SAFE -> BOOT by ModeReq = Align, drivers restarted
  kTuneStart,                ///< STABILIZE/CAGE -> TUNE by a tuning command
  kTuneDone,                 ///< TUNE -> the mode it came from: the excitation ended
  kTuneStopped,              ///< TUNE -> the mode it came from: a stop command
  kTuneAborted,              ///< TUNE -> the mode it came from: a hard limit was reached
};

/// Joint limits for the cage position and command limits. Angles in rad, rates in rad/s.
struct ModeConfig {
  double cage_psi_m_min_rad = -2.9670597283903604;    ///< -170 deg (azimuth stop)
  double cage_psi_m_max_rad = 2.9670597283903604;     ///< +170 deg
  double cage_theta_m_min_rad = -0.3490658503988659;  ///< -20 deg (elevation stop)
  double cage_theta_m_max_rad = 1.0471975511965976;   ///< +60 deg
  double cage_psi_m_default_rad = 0.0;                ///< cage position before any CmdCage (stow)
  double cage_theta_m_default_rad = 0.0;
  double max_slew_rate_rad_s = 1.7453292519943295;      ///< 100 deg/s, the DBC range
  std::uint64_t slew_command_timeout_ns = 250'000'000;  ///< 0: no timeout
  std::uint64_t boot_timeout_ns = 10'000'000'000;       ///< 0: no timeout
};

/// False for non-finite or inverted limits, a default cage position outside them, a
/// non-positive or non-finite max slew rate.
[[nodiscard]] bool valid(const ModeConfig& c);
[[nodiscard]] const char* to_string(Mode m);
[[nodiscard]] const char* to_string(TransitionReason r);

class ModeMachine {
 public:
  ModeMachine() { reset(); }

  /// Refuses an invalid config (and keeps the old one). Does not change the mode; the cage
  /// position goes to the new default.
  [[nodiscard]] bool configure(const ModeConfig& c);
  [[nodiscard]] const ModeConfig& config() const { return config_; }

  /// BOOT at time now_ns (the boot timeout counts from it), counters cleared (entries(kBoot) =
  /// 1, transitions() = 0), requests cleared.
  void reset(std::uint64_t now_ns = 0);
  /// Automatic transitions, at most one per call, in this order: fatal -> SAFE; BOOT -> ALIGN;
  /// BOOT timeout -> SAFE; ALIGN -> STABILIZE; ALIGN restart (INS, then encoders lost);
  /// STABILIZE/SLEW alignment lost -> ALIGN; SLEW command timeout -> STABILIZE.
  /// Also publishes the one-shots raised since the previous step() (see below).
  void step(const ModeConditions& c, std::uint64_t now_ns);
  /// An operator GMB_CmdMode frame. kAccepted: the whole frame was applied. Otherwise nothing
  /// changed (mode, hold/earth-fixed levels, slew rates, bias-reset edge): kRejectedRange for a
  /// mode value above 5 or a non-finite / too large slew rate, kRejectedTransition for a mode or
  /// bias reset not legal now (docs/firmware/modes.md, "Commands").
  [[nodiscard]] CmdResult command(const drivers::can::CmdMode& cmd, const ModeConditions& c,
                                  std::uint64_t now_ns);
  /// Stores the cage position (used in CAGE, at once if in CAGE). Legal in every mode;
  /// kRejectedRange outside the config's joint limits or non-finite (the old one is kept).
  [[nodiscard]] CmdResult cage_command(const drivers::can::CmdCage& cmd);
  /// A tuning run (docs/firmware/modes.md, "TUNE"). start: from STABILIZE (aligned) or CAGE
  /// (encoders healthy) to TUNE, which keeps that mode's loop and adds the excitation
  /// (kRejectedTransition elsewhere, and while a run is going); !start: back to the mode it
  /// came from (kAccepted, and nothing to do, outside TUNE). The caller checks the run's
  /// parameters before it asks.
  [[nodiscard]] CmdResult tune_command(bool start, const ModeConditions& c, std::uint64_t now_ns);
  /// Whether tune_command(true, c, ...) would start a run now.
  [[nodiscard]] bool tune_start_legal(const ModeConditions& c) const;
  /// The run ended: its excitation is over (aborted false) or a hard limit was reached (true,
  /// counted in tune_aborts()). Back to the mode it came from; nothing outside TUNE.
  void tune_finished(bool aborted, std::uint64_t now_ns);
  /// In TUNE, the mode whose loop runs under the excitation (STABILIZE or CAGE).
  [[nodiscard]] Mode tune_base_mode() const { return tune_base_; }
  [[nodiscard]] std::uint32_t tune_aborts() const { return tune_aborts_; }

  [[nodiscard]] Mode mode() const { return mode_; }
  /// The levels for the current mode and requests; the one-shots as published by step().
  [[nodiscard]] ModeOutputs outputs() const;
  [[nodiscard]] TransitionReason last_reason() const { return last_reason_; }
  [[nodiscard]] std::uint64_t mode_entered_ns() const { return mode_entered_ns_; }
  /// Time in the current mode; 0 if now_ns is before mode_entered_ns() (clock went back).
  [[nodiscard]] std::uint64_t time_in_mode_ns(std::uint64_t now_ns) const;
  [[nodiscard]] std::uint32_t transitions() const { return transitions_; }
  [[nodiscard]] std::uint32_t entries(Mode m) const;

  /// The operator's slew rates in SLEW, 0 in every other mode (frame m, about y and z).
  [[nodiscard]] double slew_q_rad_s() const;
  [[nodiscard]] double slew_r_rad_s() const;
  [[nodiscard]] double cage_psi_m_rad() const { return cage_psi_m_rad_; }
  [[nodiscard]] double cage_theta_m_rad() const { return cage_theta_m_rad_; }
  [[nodiscard]] bool hold_requested() const { return hold_req_; }
  [[nodiscard]] bool earth_fixed_requested() const { return earth_fixed_req_; }

  // One-shots (request_bias_reset, request_driver_restart): raised by command(), published by
  // the next step() and cleared by the step() after it, so outputs() shows each exactly between
  // two consecutive step() calls whatever the order of command() and step() within a tick.

 private:
  void enter(Mode m, TransitionReason r, std::uint64_t now_ns);
  [[nodiscard]] CmdResult mode_request(Mode target, const ModeConditions& c, std::uint64_t now_ns);

  ModeConfig config_{};
  Mode mode_ = Mode::kBoot;
  TransitionReason last_reason_ = TransitionReason::kNone;
  std::uint64_t mode_entered_ns_ = 0;
  std::uint64_t last_command_ns_ = 0;
  std::uint32_t transitions_ = 0;
  std::array<std::uint32_t, kModeCount> entries_{};
  std::uint32_t held_mode_req_ = 0;  ///< ModeReq of the last accepted frame (a repeat: no-op)
  bool hold_req_ = false;
  bool earth_fixed_req_ = false;
  bool bias_reset_level_ = false;
  double slew_q_rad_s_ = 0.0;
  double slew_r_rad_s_ = 0.0;
  double cage_psi_m_rad_ = 0.0;
  double cage_theta_m_rad_ = 0.0;
  Mode tune_base_ = Mode::kStabilize;
  std::uint32_t tune_aborts_ = 0;
  bool boot_armed_ = true;   ///< drivers_ready seen false since the restart request
  bool align_armed_ = true;  ///< estimator_aligned seen false since entering ALIGN
  bool ins_seen_in_align_ = false;
  bool encoders_seen_in_align_ = false;
  bool pending_bias_reset_ = false;
  bool pending_driver_restart_ = false;
  bool out_bias_reset_ = false;
  bool out_driver_restart_ = false;
};

}  // namespace gimbal::fw
