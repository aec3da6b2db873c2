// A recording of the analytic motion as an INS (and base encoder) would make it, for the
// MotionTrack tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <utility>
#include <vector>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/motion_track.hpp"

namespace gimbal::sim::track_test {

using est::units::kDeg;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kLsb = 0.0054931640625 * kDeg;  // INS angle quantum, 360 deg / 2^16
inline constexpr double kRateHz = 200.0;

inline double quantize(double a) { return kLsb * std::round(a / kLsb); }

// What an INS recording of the analytic motion holds: its angles every 5 ms, quantized, the
// heading on [0, 2 pi) (so the paper's heading, swinging about 0, wraps).
inline std::vector<TrackSample> record(const MotionProfile& p, double t0_s, double t1_s,
                                       bool with_psi_t = true) {
  const VehicleMotion m(p, false, 0.0);
  const auto n = static_cast<std::size_t>(std::llround((t1_s - t0_s) * kRateHz)) + 1;
  std::vector<TrackSample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0_s + static_cast<double>(i) / kRateHz;
    const MotionSample s = m.sample(t);
    double heading = std::fmod(quantize(s.yaw.angle_rad), 2.0 * kPi);
    heading += heading < 0.0 ? 2.0 * kPi : 0.0;
    out[i] = TrackSample{t, quantize(s.roll.angle_rad), quantize(s.pitch.angle_rad), heading,
                         std::nullopt};
    if (with_psi_t) {
      out[i].psi_t_rad = quantize(s.psi_t.angle_rad);
    }
  }
  return out;
}

inline MotionTrack build(const std::vector<TrackSample>& s, const TrackOptions& o = {}) {
  auto r = MotionTrack::build(s, o);
  EXPECT_TRUE(r.has_value()) << r.error();
  return std::move(r).value();
}

}  // namespace gimbal::sim::track_test
