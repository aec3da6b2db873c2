#include "gimbal/scenario/sensors/ins_model.hpp"

#include <cmath>
#include <numbers>

#include "gimbal/estimator/units.hpp"

namespace gimbal::sim {

namespace {

constexpr double kTimeTolerance_s = 1e-9;

using est::wrap_pi;

}  // namespace

InsModel::InsModel(const InsConfig& config, std::uint64_t seed)
    : config_(config),
      period_s_(1.0 / config.rate_hz),
      drift_rng_(seed, StreamId::kInsRateBiasDrift),
      rate_noise_rng_(seed, StreamId::kInsRateNoise),
      euler_rng_(seed, StreamId::kInsEulerError),
      rate_noise_sigma_rad_s_(config.rate_arw_rad_sqrt_s / std::sqrt(period_s_)) {
  Rng fixed_rng(seed, StreamId::kInsRateFixedBias);
  for (int i = 0; i < 3; ++i) {
    const double draw = fixed_rng.gaussian();
    fixed_bias_rad_s_[i] = config.draw_rate_fixed_bias ? config.rate_fixed_bias_sigma_rad_s * draw
                                                       : config.rate_fixed_bias_rad_s[i];
  }
  for (GaussMarkov& gm : drift_) {
    gm = GaussMarkov(config.rate_bias_instability_rad_s, config.rate_bias_instability_tau_s,
                     period_s_);
    gm.start(drift_rng_);
  }
  if (config.euler_error_model == InsEulerErrorModel::kGaussMarkov) {
    for (int i = 0; i < 3; ++i) {
      euler_gm_[i] = GaussMarkov(config.euler_sigma_rad[i], config.euler_tau_s, period_s_);
      euler_gm_[i].start(euler_rng_);
    }
  }
}

double InsModel::next_receive_time_s() const {
  return static_cast<double>(next_index_) * period_s_ + config_.latency_s;
}

std::optional<InsSample> InsModel::poll(double now_s, const VehicleMotion& motion) {
  if (now_s + kTimeTolerance_s < next_receive_time_s()) {
    return std::nullopt;
  }
  return measure(motion.sample(now_s - config_.latency_s), now_s);
}

InsSample InsModel::measure(const MotionSample& truth, double receive_time_s) {
  ++next_index_;
  // Euler errors of this message. White: a fresh draw; Gauss-Markov: the current value, then
  // one step to the next message.
  for (int i = 0; i < 3; ++i) {
    if (config_.euler_error_model == InsEulerErrorModel::kGaussMarkov) {
      last_euler_error_rad_[i] = euler_gm_[i].value();
      static_cast<void>(euler_gm_[i].step(euler_rng_));
    } else {
      last_euler_error_rad_[i] = config_.euler_sigma_rad[i] * euler_rng_.gaussian();
    }
  }
  InsSample out;
  out.validity_time_s = truth.t_s;
  out.receive_time_s = receive_time_s;
  out.roll_rad = truth.roll.angle_rad + last_euler_error_rad_[0];
  out.pitch_rad = truth.pitch.angle_rad + last_euler_error_rad_[1];
  out.yaw_rad = wrap_pi(truth.yaw.angle_rad + last_euler_error_rad_[2]);
  for (int i = 0; i < 3; ++i) {
    last_rate_bias_rad_s_[i] = fixed_bias_rad_s_[i] + drift_[i].value();
    out.w_b_0_b_rad_s[i] = truth.w_b_0_b_rad_s[i] + last_rate_bias_rad_s_[i] +
                           rate_noise_sigma_rad_s_ * rate_noise_rng_.gaussian();
  }
  for (GaussMarkov& gm : drift_) {
    static_cast<void>(gm.step(drift_rng_));
  }
  return out;
}

}  // namespace gimbal::sim
