// Host INS -> gimbal: one INS sample over four frames that share the validity time tag
// (drivers/can/gimbal.dbc, docs/protocols/can.md). SI values in the structs.
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

// ---- host INS -> gimbal (each 5 ms; the four frames of one sample share InsTimeTag) ----

struct InsAttitude1 {
  static constexpr std::uint16_t kId = 0x100;
  static constexpr const char* kName = "INS_Attitude1";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = true;
  static constexpr std::array kSignals{spec::time_tag(), spec::angle("InsRoll", 32),
                                       spec::elevation("InsPitch", 48)};
  std::uint32_t time_tag_us = 0;  ///< validity time modulo 2^20 us
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  auto fields() { return std::tie(time_tag_us, roll_rad, pitch_rad); }
};

struct InsAttitude2 {
  static constexpr std::uint16_t kId = 0x101;
  static constexpr const char* kName = "INS_Attitude2";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = true;
  static constexpr std::array kSignals{spec::time_tag(),
                                       spec::heading("InsHeading", 32),
                                       spec::flag("InsAttitudeValid", 48),
                                       spec::flag("InsHeadingValid", 49),
                                       spec::flag("InsRatesValid", 50),
                                       spec::flag("InsTimeSynced", 51),
                                       spec::flag("InsAligned", 52),
                                       spec::flag("InsDegraded", 53),
                                       spec::integer("InsStatusReserved", 54, 10, 1023.0)};
  std::uint32_t time_tag_us = 0;
  double heading_rad = 0.0;  ///< 0..2 pi
  bool attitude_valid = false;
  bool heading_valid = false;
  bool rates_valid = false;
  bool time_synced = false;
  bool aligned = false;
  bool degraded = false;
  std::uint32_t status_reserved = 0;
  auto fields() {
    return std::tie(time_tag_us, heading_rad, attitude_valid, heading_valid, rates_valid,
                    time_synced, aligned, degraded, status_reserved);
  }
};

struct InsRates1 {
  static constexpr std::uint16_t kId = 0x102;
  static constexpr const char* kName = "INS_Rates1";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = true;
  static constexpr std::array kSignals{spec::time_tag(), spec::rate("InsRateP", 32),
                                       spec::rate("InsRateQ", 48)};
  std::uint32_t time_tag_us = 0;
  double p_rad_s = 0.0;  ///< w_b_0_b x
  double q_rad_s = 0.0;  ///< w_b_0_b y
  auto fields() { return std::tie(time_tag_us, p_rad_s, q_rad_s); }
};

struct InsRates2 {
  static constexpr std::uint16_t kId = 0x103;
  static constexpr const char* kName = "INS_Rates2";
  static constexpr std::uint32_t kPeriodMs = 5;
  static constexpr bool kHasTimeTag = true;
  static constexpr std::array kSignals{spec::time_tag(), spec::rate("InsRateR", 32)};
  std::uint32_t time_tag_us = 0;
  double r_rad_s = 0.0;  ///< w_b_0_b z
  auto fields() { return std::tie(time_tag_us, r_rad_s); }
};

}  // namespace gimbal::drivers::can
