// Gimbal -> host while a tuning run goes (drivers/can/gimbal.dbc, docs/protocols/can.md,
// "Tuning samples"; docs/tuning.md): one frame per inner tick of the tuned axis, so that
// `gimbal-tune identify` has every sample an identification needs. The frame's counter shows
// a lost one. The ranges cover the run's hard limits (fw::TuneLimits, checked against them):
// excitation +-2.047 N m, torque +-16.38 N m, rates +-64 deg/s (1.117 rad/s).
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "gimbal/drivers/can/signal_specs.hpp"

namespace gimbal::drivers::can {

namespace spec {
constexpr SignalSpec tune_excitation() {
  return scaled("TuneExcitation", 12, 12, true, 0.001, -2.048, 2.047, 1.0);
}
constexpr SignalSpec tune_torque() {
  return scaled("TuneTorque", 24, 14, true, 0.002, -16.384, 16.382, 1.0);
}
constexpr SignalSpec tune_gyro_rate() {
  return scaled("TuneGyroRate", 38, 14, true, 0.0078125, -64.0, 63.9921875, kRadPerDeg);
}
constexpr SignalSpec tune_joint_rate() {
  return scaled("TuneJointRate", 52, 12, true, 0.03125, -64.0, 63.96875, kRadPerDeg);
}
}  // namespace spec

/// One inner tick of a tuning run: the excitation added this tick, the torque command sent to
/// the amplifier (the loop's plus the excitation, after the clamp), the DTG rate of the axis
/// (azimuth: r_m, elevation: q_m; as measured, bias included) and the encoder joint rate
/// (azimuth: psi_m, elevation: theta_m; the firmware's joint-rate estimate).
struct TuneSample {
  static constexpr std::array kSignals{spec::tune_excitation(), spec::tune_torque(),
                                       spec::tune_gyro_rate(), spec::tune_joint_rate()};
  double excitation_N_m = 0.0;
  double torque_N_m = 0.0;
  double gyro_rate_rad_s = 0.0;
  double joint_rate_rad_s = 0.0;
  auto fields() { return std::tie(excitation_N_m, torque_N_m, gyro_rate_rad_s, joint_rate_rad_s); }
};

struct TuneSampleAz : TuneSample {
  static constexpr std::uint16_t kId = 0x190;
  static constexpr const char* kName = "GMB_TuneSampleAz";
  static constexpr std::uint32_t kPeriodMs = 0;  ///< each inner tick of a run (0.5 ms at 2 kHz)
  static constexpr bool kHasTimeTag = false;
};

struct TuneSampleEl : TuneSample {
  static constexpr std::uint16_t kId = 0x191;
  static constexpr const char* kName = "GMB_TuneSampleEl";
  static constexpr std::uint32_t kPeriodMs = 0;
  static constexpr bool kHasTimeTag = false;
};

}  // namespace gimbal::drivers::can
