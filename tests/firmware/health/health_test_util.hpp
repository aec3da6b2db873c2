// Sample builders for the health-monitor tests: a healthy sample of each kind at a time.
#pragma once

#include <cstdint>

#include "gimbal/firmware/health/health_monitor.hpp"

namespace gimbal::fw::test {

constexpr std::uint64_t kMs = 1'000'000;

inline InnerHealthSample good_inner(std::uint64_t now_ns) {
  return {.now_ns = now_ns,
          .dtg_valid = true,
          .dtg_consecutive_invalid = 0,
          .encoders_valid = true,
          .torque_sat_az = false,
          .torque_sat_el = false,
          .drivers_ready = true};
}

inline EstimatorHealthSample good_est(std::uint64_t now_ns, bool fused = true) {
  EstimatorHealthSample s{};
  s.now_ns = now_ns;
  s.fused = fused;
  s.nis = 2.0;
  s.covariance_healthy = true;
  s.attitude_sigma_rad = est::Vec3(1e-3, 1e-3, 1e-3);
  return s;
}

/// INS received 5 ms ago, valid; the bus error-active; no totals.
inline SlowHealthSample good_slow(std::uint64_t now_ns) {
  SlowHealthSample s{};
  s.now_ns = now_ns;
  s.ins_seen = true;
  s.ins_last_rx_ns = now_ns >= 5 * kMs ? now_ns - 5 * kMs : 0;
  s.ins_attitude_valid = true;
  s.ins_rates_valid = true;
  return s;
}

}  // namespace gimbal::fw::test
