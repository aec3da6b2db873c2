// Constructors of the SignalSpec kinds the message set uses (one per resolution class of
// docs/protocols/can.md, "Resolutions and ranges"), so each message lists its signals in one
// line each.
#pragma once

#include <cstdint>

#include "gimbal/drivers/can/signal.hpp"

namespace gimbal::drivers::can {

inline constexpr std::uint32_t kTimeTagBits = 20;
inline constexpr std::uint32_t kTimeTagModulo = 1U << kTimeTagBits;  ///< us

namespace spec {
constexpr SignalSpec angle(const char* n, std::uint8_t start) {
  return {
      n, start, 16, true, kBamDeg, 0.0, -180.0, 180.0 - kBamDeg, kRadPerDeg, SignalKind::kAngle};
}
constexpr SignalSpec heading(const char* n, std::uint8_t start) {
  return {n, start, 16, false, kBamDeg, 0.0, 0.0, 360.0 - kBamDeg, kRadPerDeg, SignalKind::kAngle};
}
constexpr SignalSpec elevation(const char* n, std::uint8_t start) {
  return {n, start, 16, true, kBamDeg, 0.0, -90.0, 90.0, kRadPerDeg, SignalKind::kScaled};
}
constexpr SignalSpec rate(const char* n, std::uint8_t start, double limit_deg_s = 256.0) {
  return {n,
          start,
          16,
          true,
          kRateDegS,
          0.0,
          -limit_deg_s,
          limit_deg_s >= 256.0 ? 256.0 - kRateDegS : limit_deg_s,
          kRadPerDeg,
          SignalKind::kScaled};
}
constexpr SignalSpec integer(const char* n, std::uint8_t start, std::uint8_t len, double max) {
  return {n, start, len, false, 1.0, 0.0, 0.0, max, 1.0, SignalKind::kInteger};
}
constexpr SignalSpec flag(const char* n, std::uint8_t start) {
  return {n, start, 1, false, 1.0, 0.0, 0.0, 1.0, 1.0, SignalKind::kFlag};
}
constexpr SignalSpec scaled(const char* n, std::uint8_t start, std::uint8_t len, bool is_signed,
                            double factor, double min, double max, double si_per_unit) {
  return {n, start, len, is_signed, factor, 0.0, min, max, si_per_unit, SignalKind::kScaled};
}
constexpr SignalSpec time_tag(std::uint8_t start = 12) {
  return integer("InsTimeTag", start, 20, kTimeTagModulo - 1.0);
}
constexpr SignalSpec bias(const char* n, std::uint8_t start) {
  return scaled(n, start, 16, true, 0.02, -655.36, 655.34, kRadSPerDegH);
}
constexpr SignalSpec bias_std(const char* n, std::uint8_t start) {
  return scaled(n, start, 16, false, 0.01, 0.0, 655.35, kRadSPerDegH);
}
constexpr SignalSpec exec_us(const char* n, std::uint8_t start) {
  return scaled(n, start, 16, false, 0.1, 0.0, 6553.5, kSPerUs);
}
constexpr SignalSpec late_us(const char* n, std::uint8_t start) {
  return scaled(n, start, 16, false, 1.0, 0.0, 65535.0, kSPerUs);
}
constexpr SignalSpec dtg_inc(const char* n, std::uint8_t start) {
  return scaled(n, start, 24, true, 5e-6, -41.94304, 41.943035, kRadPerDeg);
}
constexpr SignalSpec est_step() { return integer("EstStep", 12, 4, 15.0); }
}  // namespace spec

}  // namespace gimbal::drivers::can
