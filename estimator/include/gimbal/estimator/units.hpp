// The project's units, its time conversions and its one angle wrap (docs/conventions.md,
// "Units"). Angles are rad, rates rad/s, times ns in the firmware (uint64) and s in the
// simulated world; a name carries its unit (`rate_rad_s`, `time_ns`).
//
// wrap_pi(a) is in [-pi, pi): std::remainder is exact (no rounding of a multiple of 2 pi
// taken off), and its +pi is moved to -pi so that the interval is half open. An angle already
// in [-pi, pi) comes back unchanged, bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace gimbal::est {

namespace units {
inline constexpr double kDeg = std::numbers::pi / 180.0;  ///< deg -> rad
inline constexpr double kDegPerHour = kDeg / 3600.0;      ///< deg/h -> rad/s
inline constexpr double kDegPerSqrtHour = kDeg / 60.0;    ///< deg/sqrt(h) -> rad/sqrt(s)
inline constexpr std::uint64_t kNsPerUs = 1'000U;
inline constexpr std::uint64_t kNsPerMs = 1'000'000U;
inline constexpr std::uint64_t kNsPerS = 1'000'000'000U;
inline constexpr double kSPerNs = 1e-9;

/// A duration in ns as seconds.
[[nodiscard]] constexpr double seconds(std::uint64_t ns) {
  return static_cast<double>(ns) * kSPerNs;
}
}  // namespace units

/// a wrapped into [-pi, pi).
[[nodiscard]] inline double wrap_pi(double a_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double w = std::remainder(a_rad, kTwoPi);
  return w >= std::numbers::pi ? w - kTwoPi : w;
}

}  // namespace gimbal::est
