// The three joint encoders: revolving base psi_t, azimuth psi_m, elevation theta_m
// (paper Section 6: 0.05 deg noise each). Each reading is truth + white noise, then, when a
// resolution is configured, rounded to the nearest count (2 pi / counts_per_rev), i.e. a
// calibrated encoder whose count boundaries straddle the true zero.
//
// Random stream: kEncoderNoise (three draws per measure(), in the order psi_t, psi_m,
// theta_m, whatever the sigmas are).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/scenario/random.hpp"

namespace gimbal::sim {

/// Order: psi_t, psi_m, theta_m.
struct EncoderConfig {
  Eigen::Vector3d sigma_rad = Eigen::Vector3d::Constant(0.05 * est::units::kDeg);
  std::array<std::uint32_t, 3> counts_per_rev = {0, 0, 0};  ///< 0: no quantization
  bool operator==(const EncoderConfig&) const = default;
};

class EncoderModel {
 public:
  EncoderModel(const EncoderConfig& config, std::uint64_t seed);

  /// One reading of the three joint angles (call it at any rate: each call is independent).
  [[nodiscard]] est::JointAngles measure(const est::JointAngles& truth);
  [[nodiscard]] const EncoderConfig& config() const { return config_; }

 private:
  EncoderConfig config_;
  Rng rng_;
  std::array<double, 3> step_rad_ = {0.0, 0.0, 0.0};  ///< 0: no quantization
};

}  // namespace gimbal::sim
