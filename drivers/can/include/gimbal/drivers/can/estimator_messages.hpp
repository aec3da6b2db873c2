// Gimbal -> host: the estimator's raw inputs at each estimator step, enough to replay it
// offline (drivers/can/gimbal.dbc, docs/protocols/can.md, "Estimator inputs").
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

// ---- gimbal -> host: raw estimator inputs (each 5 ms, one set per estimator step) ----

struct EstDtg {
  static constexpr std::uint16_t kId = 0x180;
  static constexpr const char* kName = "GMB_EstDtg";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::est_step(), spec::dtg_inc("DtgIncQ", 16),
                                       spec::dtg_inc("DtgIncR", 40)};
  std::uint32_t step = 0;  ///< estimator step index modulo 16
  double dtheta_q_rad = 0.0;
  double dtheta_r_rad = 0.0;
  auto fields() { return std::tie(step, dtheta_q_rad, dtheta_r_rad); }
};

struct EstEncoders {
  static constexpr std::uint16_t kId = 0x181;
  static constexpr const char* kName = "GMB_EstEncoders";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::est_step(), spec::angle("EncBase", 16),
                                       spec::angle("EncAz", 32), spec::elevation("EncEl", 48)};
  std::uint32_t step = 0;
  double psi_t_rad = 0.0;
  double psi_m_rad = 0.0;
  double theta_m_rad = 0.0;
  auto fields() { return std::tie(step, psi_t_rad, psi_m_rad, theta_m_rad); }
};

struct EstTime {
  static constexpr std::uint16_t kId = 0x182;
  static constexpr const char* kName = "GMB_EstTime";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{spec::est_step(),
                                       spec::integer("StepTime", 16, 32, 4294967295.0),
                                       spec::integer("StepDt", 48, 16, 65535.0)};
  std::uint32_t step = 0;
  std::uint32_t step_time_us = 0;  ///< modulo 2^32
  std::uint32_t step_dt_us = 0;
  auto fields() { return std::tie(step, step_time_us, step_dt_us); }
};

struct EstIns {
  static constexpr std::uint16_t kId = 0x183;
  static constexpr const char* kName = "GMB_EstIns";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = false;
  static constexpr std::array kSignals{
      spec::est_step(), spec::integer("InsValidTime", 16, 32, 4294967295.0),
      spec::flag("InsFused", 48),
      spec::scaled("InsRxLatency", 49, 15, false, 2.0, 0.0, 65534.0, kSPerUs)};
  std::uint32_t step = 0;
  std::uint32_t ins_valid_time_us = 0;  ///< modulo 2^32
  bool ins_fused = false;
  double ins_rx_latency_s = 0.0;
  auto fields() { return std::tie(step, ins_valid_time_us, ins_fused, ins_rx_latency_s); }
};

}  // namespace gimbal::drivers::can
