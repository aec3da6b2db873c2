#include "gimbal/scenario/sensors/encoder_model.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>

namespace gimbal::sim {

EncoderModel::EncoderModel(const EncoderConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed, StreamId::kEncoderNoise) {
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint32_t counts = config.counts_per_rev[i];
    step_rad_[i] = counts > 0 ? 2.0 * std::numbers::pi / static_cast<double>(counts) : 0.0;
  }
}

est::JointAngles EncoderModel::measure(const est::JointAngles& truth) {
  const double in[3] = {truth.psi_t_rad, truth.psi_m_rad, truth.theta_m_rad};
  double out[3] = {};
  for (std::size_t i = 0; i < 3; ++i) {
    const double y = in[i] + config_.sigma_rad[static_cast<Eigen::Index>(i)] * rng_.gaussian();
    out[i] = step_rad_[i] > 0.0 ? std::round(y / step_rad_[i]) * step_rad_[i] : y;
  }
  return est::JointAngles{out[0], out[1], out[2]};
}

}  // namespace gimbal::sim
