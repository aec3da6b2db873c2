// Gimbal -> host telemetry (drivers/can/gimbal.dbc, docs/protocols/can.md, "Telemetry").
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

// ---- gimbal -> host telemetry (each 20 ms) ----

struct TlmAttitude {
  static constexpr std::uint16_t kId = 0x300;
  static constexpr const char* kName = "GMB_TlmAttitude";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::angle("SightRoll", 16), spec::elevation("SightPitch", 32), spec::angle("SightYaw", 48)};
  double roll_rad = 0.0;  ///< Z-Y-X Euler angles of C_n_m
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  auto fields() { return std::tie(roll_rad, pitch_rad, yaw_rad); }
};

struct TlmBias {
  static constexpr std::uint16_t kId = 0x301;
  static constexpr const char* kName = "GMB_TlmBias";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::bias("BiasX", 16), spec::bias("BiasY", 32),
                                       spec::bias("BiasZ", 48)};
  double bx_rad_s = 0.0;
  double by_rad_s = 0.0;
  double bz_rad_s = 0.0;
  auto fields() { return std::tie(bx_rad_s, by_rad_s, bz_rad_s); }
};

struct TlmBiasStd {
  static constexpr std::uint16_t kId = 0x302;
  static constexpr const char* kName = "GMB_TlmBiasStd";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::bias_std("BiasStdX", 16),
                                       spec::bias_std("BiasStdY", 32),
                                       spec::bias_std("BiasStdZ", 48)};
  double bx_std_rad_s = 0.0;
  double by_std_rad_s = 0.0;
  double bz_std_rad_s = 0.0;
  auto fields() { return std::tie(bx_std_rad_s, by_std_rad_s, bz_std_rad_s); }
};

struct TlmJoints {
  static constexpr std::uint16_t kId = 0x303;
  static constexpr const char* kName = "GMB_TlmJoints";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::angle("JointBase", 16), spec::angle("JointAz", 32),
                                       spec::elevation("JointEl", 48)};
  double psi_t_rad = 0.0;
  double psi_m_rad = 0.0;
  double theta_m_rad = 0.0;
  auto fields() { return std::tie(psi_t_rad, psi_m_rad, theta_m_rad); }
};

struct TlmJointRates {
  static constexpr std::uint16_t kId = 0x304;
  static constexpr const char* kName = "GMB_TlmJointRates";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::rate("JointRateBase", 16),
                                       spec::rate("JointRateAz", 32),
                                       spec::rate("JointRateEl", 48)};
  double psi_t_rate_rad_s = 0.0;
  double psi_m_rate_rad_s = 0.0;
  double theta_m_rate_rad_s = 0.0;
  auto fields() { return std::tie(psi_t_rate_rad_s, psi_m_rate_rad_s, theta_m_rate_rad_s); }
};

/// The GMB_TlmStatus fault flags, one per Flag* signal: the health monitor's output
/// (fw::HealthFlags is this type; docs/firmware/health.md has each flag's fault) and what
/// GMB_TlmStatus carries, so the publisher assigns it whole. Declaration order is not the
/// wire order: TlmStatus::fields() ties each flag to its signal.
struct StatusFlags {
  bool ins_silent = false;
  bool ins_invalid = false;
  bool dtg_fault = false;
  bool encoder_fault = false;
  bool encoder_unreferenced = false;  ///< a joint count may be off: not aligned on, see health
  bool overrun = false;
  bool can_bus_off = false;
  bool torque_sat_az = false;
  bool torque_sat_el = false;
  bool est_divergence = false;
  bool can_rx_errors = false;
  bool cmd_rejected = false;
  bool operator==(const StatusFlags&) const = default;
};

struct TlmStatus {
  static constexpr std::uint16_t kId = 0x305;
  static constexpr const char* kName = "GMB_TlmStatus";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::integer("Mode", 12, 4, 6.0),
                                       spec::flag("FlagInsSilent", 16),
                                       spec::flag("FlagInsInvalid", 17),
                                       spec::flag("FlagDtgFault", 18),
                                       spec::flag("FlagEncoderFault", 19),
                                       spec::flag("FlagOverrun", 20),
                                       spec::flag("FlagCanBusOff", 21),
                                       spec::flag("FlagTorqueSatAz", 22),
                                       spec::flag("FlagTorqueSatEl", 23),
                                       spec::flag("FlagEstDivergence", 24),
                                       spec::flag("FlagCanRxErrors", 25),
                                       spec::flag("FlagCmdRejected", 26),
                                       spec::flag("FlagAligned", 27),
                                       spec::flag("FlagHoldActive", 28),
                                       spec::flag("FlagEarthFixed", 29),
                                       spec::flag("FlagEncoderUnreferenced", 30),
                                       spec::flag("FlagParamStore", 31),
                                       spec::integer("LastCmdResult", 32, 4, 4.0),
                                       spec::integer("CmdRejectCount", 36, 8, 255.0),
                                       spec::integer("Uptime", 44, 20, 1048575.0)};
  std::uint32_t mode = 0;  ///< Mode value
  StatusFlags health;      ///< the Flag* fault signals (fw::HealthFlags is this type)
  bool aligned = false;
  bool hold_active = false;
  bool earth_fixed = false;
  /// The saved parameters were not used (a corrupt, refused or unreadable store): the
  /// firmware runs on its config file (docs/firmware/parameters.md, "Saved").
  bool param_store_fault = false;
  std::uint32_t last_cmd_result = 0;   ///< CmdResult value
  std::uint32_t cmd_reject_count = 0;  ///< modulo 256
  std::uint32_t uptime_s = 0;
  // In kSignals order (the wire format): the health flags are not contiguous on the wire
  // (FlagEncoderUnreferenced follows FlagEarthFixed), and FlagParamStore is not one of them.
  auto fields() {
    return std::tie(mode, health.ins_silent, health.ins_invalid, health.dtg_fault,
                    health.encoder_fault, health.overrun, health.can_bus_off, health.torque_sat_az,
                    health.torque_sat_el, health.est_divergence, health.can_rx_errors,
                    health.cmd_rejected, aligned, hold_active, earth_fixed,
                    health.encoder_unreferenced, param_store_fault, last_cmd_result,
                    cmd_reject_count, uptime_s);
  }
};

struct TlmFaults {
  static constexpr std::uint16_t kId = 0x306;
  static constexpr const char* kName = "GMB_TlmFaults";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::integer("DtgFaultCount", 16, 8, 255.0),
                                       spec::integer("EncoderFaultCount", 24, 8, 255.0),
                                       spec::integer("InsRejectCount", 32, 8, 255.0),
                                       spec::integer("CanRxRejectCount", 40, 8, 255.0),
                                       spec::integer("OverrunCount", 48, 8, 255.0),
                                       spec::integer("BusOffCount", 56, 8, 255.0)};
  // All counts modulo 256: the sender passes `count & 0xFF` (encode clamps, it does not wrap).
  std::uint32_t dtg_faults = 0;
  std::uint32_t encoder_faults = 0;
  std::uint32_t ins_rejects = 0;
  std::uint32_t can_rx_rejects = 0;
  std::uint32_t overruns = 0;
  std::uint32_t bus_off_events = 0;
  auto fields() {
    return std::tie(dtg_faults, encoder_faults, ins_rejects, can_rx_rejects, overruns,
                    bus_off_events);
  }
};

struct TlmTiming {
  static constexpr std::uint16_t kId = 0x307;
  static constexpr const char* kName = "GMB_TlmTiming";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::exec_us("InnerExecMax", 16),
                                       spec::late_us("InnerLateMax", 32),
                                       spec::exec_us("EstExecMax", 48)};
  double inner_exec_max_s = 0.0;
  double inner_late_max_s = 0.0;
  double est_exec_max_s = 0.0;
  auto fields() { return std::tie(inner_exec_max_s, inner_late_max_s, est_exec_max_s); }
};

struct TlmTimingMean {
  static constexpr std::uint16_t kId = 0x308;
  static constexpr const char* kName = "GMB_TlmTimingMean";
  static constexpr std::uint32_t kPeriodMs = 20;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::exec_us("InnerExecMean", 16),
                                       spec::late_us("InnerLateMean", 32),
                                       spec::exec_us("EstExecMean", 48)};
  double inner_exec_mean_s = 0.0;
  double inner_late_mean_s = 0.0;
  double est_exec_mean_s = 0.0;
  auto fields() { return std::tie(inner_exec_mean_s, inner_late_mean_s, est_exec_mean_s); }
};

}  // namespace gimbal::drivers::can
