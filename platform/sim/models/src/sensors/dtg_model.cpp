#include "gimbal/scenario/sensors/dtg_model.hpp"

#include <cmath>

namespace gimbal::sim {

namespace {

double quantize(double x, double step) { return step > 0.0 ? std::round(x / step) * step : x; }

}  // namespace

DtgModel::DtgModel(const DtgConfig& config, double sample_period_s, std::uint64_t seed)
    : config_(config),
      drift_rng_(seed, StreamId::kDtgBiasDrift),
      noise_rng_(seed, StreamId::kDtgRateNoise),
      noise_sigma_rad_s_(config.arw_rad_sqrt_s / std::sqrt(sample_period_s)),
      sample_period_s_(sample_period_s),
      temperature_c_(config.temperature_start_c) {
  Rng fixed_rng(seed, StreamId::kDtgFixedBias);
  for (int i = 0; i < 2; ++i) {
    const double draw = fixed_rng.gaussian();
    fixed_bias_rad_s_[i] =
        config.draw_fixed_bias ? config.fixed_bias_sigma_rad_s * draw : config.fixed_bias_rad_s[i];
  }
  for (GaussMarkov& gm : drift_) {
    gm = GaussMarkov(config.bias_instability_rad_s, config.bias_instability_tau_s, sample_period_s);
    gm.start(drift_rng_);
  }
  const Eigen::Vector2d thermal = temperature_bias_rad_s(temperature_c_);
  for (int i = 0; i < 2; ++i) {
    last_bias_rad_s_[i] = fixed_bias_rad_s_[i] + drift_[i].value() + thermal[i];
  }
}

double DtgModel::temperature_at(double t_s) const {
  if (config_.temperature_start_c == config_.temperature_end_c) {
    return config_.temperature_end_c;
  }
  return config_.temperature_end_c + (config_.temperature_start_c - config_.temperature_end_c) *
                                         std::exp(-t_s / config_.warmup_tau_s);
}

Eigen::Vector2d DtgModel::temperature_bias_rad_s(double temperature_c) const {
  return config_.bias_temperature_rad_s_per_k *
         (temperature_c - config_.bias_reference_temperature_c);
}

DtgReading DtgModel::measure(const Eigen::Vector3d& w_m_0_m_rad_s) {
  temperature_c_ = temperature_at(static_cast<double>(samples_) * sample_period_s_);
  ++samples_;
  const Eigen::Vector2d thermal = temperature_bias_rad_s(temperature_c_);
  double out[2] = {};
  for (int i = 0; i < 2; ++i) {
    const double truth = w_m_0_m_rad_s[i + 1];
    const double bias = fixed_bias_rad_s_[i] + drift_[i].value() + thermal[i];
    last_bias_rad_s_[i] = bias;
    const double y = (1.0 + config_.scale_factor_error[i]) * truth + bias +
                     noise_sigma_rad_s_ * noise_rng_.gaussian();
    out[i] = quantize(y, config_.quantization_rad_s);
  }
  for (GaussMarkov& gm : drift_) {
    static_cast<void>(gm.step(drift_rng_));
  }
  return DtgReading{out[0], out[1]};
}

}  // namespace gimbal::sim
