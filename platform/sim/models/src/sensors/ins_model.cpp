#include "gimbal/scenario/sensors/ins_model.hpp"

#include <cmath>
#include <numbers>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::sim {

namespace {

constexpr double kTimeTolerance_s = 1e-9;
/// The Schuler frequency sqrt(g / R): 84.4 min.
constexpr double kSchulerRad_s = 1.2409e-3;

using est::wrap_pi;

Eigen::Matrix3d ins_rotation(int axis, double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

}  // namespace

InsModel::InsModel(const InsConfig& config, std::uint64_t seed)
    : config_(config),
      period_s_(1.0 / config.rate_hz),
      drift_rng_(seed, StreamId::kInsRateBiasDrift),
      rate_noise_rng_(seed, StreamId::kInsRateNoise),
      euler_rng_(seed, StreamId::kInsEulerError),
      heading_walk_rng_(seed, StreamId::kInsHeadingWalk),
      delay_rng_(seed, StreamId::kInsDelayJitter),
      misaligned_(config.mount_misalignment_rad != Eigen::Vector3d::Zero()),
      heading_walk_step_rad_(config.heading_random_walk_rad_sqrt_s * std::sqrt(period_s_)),
      rate_noise_sigma_rad_s_(config.rate_arw_rad_sqrt_s / std::sqrt(period_s_)) {
  // The INS's frame against the body's: a rotation about x_b, then y, then z (passive: its
  // columns are the INS's axes in b).
  C_b_ins_ = ins_rotation(0, config.mount_misalignment_rad.x()) *
             ins_rotation(1, config.mount_misalignment_rad.y()) *
             ins_rotation(2, config.mount_misalignment_rad.z());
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
      const double tau_s =
          config.euler_tau_axis_s[i] != 0.0 ? config.euler_tau_axis_s[i] : config.euler_tau_s;
      euler_gm_[i] = GaussMarkov(config.euler_sigma_rad[i], tau_s, period_s_);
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
  const double stamped_s = now_s - config_.latency_s;
  if (config_.undisclosed_delay_s == 0.0 && config_.delay_jitter_s == 0.0) {
    return measure(motion.sample(stamped_s), now_s);  // no draw: the paper's streams unchanged
  }
  last_hidden_delay_s_ =
      config_.undisclosed_delay_s + config_.delay_jitter_s * delay_rng_.uniform();
  InsSample m = measure(motion.sample(stamped_s - last_hidden_delay_s_), now_s);
  m.validity_time_s = stamped_s;  // what the INS says: it does not know its own delay
  return m;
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
  if (heading_walk_step_rad_ > 0.0) {  // from 0 at the first message
    last_euler_error_rad_[2] += heading_walk_rad_;
    heading_walk_rad_ += heading_walk_step_rad_ * heading_walk_rng_.gaussian();
  }
  if (config_.schuler_amplitude_rad != 0.0) {
    const double phase = kSchulerRad_s * truth.t_s + config_.schuler_phase_rad;
    last_euler_error_rad_[0] += config_.schuler_amplitude_rad * std::sin(phase);
    last_euler_error_rad_[1] += config_.schuler_amplitude_rad * std::cos(phase);
  }
  // The frame the INS measures: the body's, or its own when it is mounted askew.
  double roll_rad = truth.roll.angle_rad;
  double pitch_rad = truth.pitch.angle_rad;
  double yaw_rad = truth.yaw.angle_rad;
  Eigen::Vector3d w_rad_s = truth.w_b_0_b_rad_s;
  if (misaligned_) {
    const est::Vec3 e = est::euler_from_C_n_b(truth.C_n_b * C_b_ins_);
    roll_rad = e.x();
    pitch_rad = e.y();
    yaw_rad = e.z();
    w_rad_s = C_b_ins_.transpose() * truth.w_b_0_b_rad_s;
  }
  InsSample out;
  out.validity_time_s = truth.t_s;
  out.receive_time_s = receive_time_s;
  out.roll_rad = roll_rad + last_euler_error_rad_[0];
  out.pitch_rad = pitch_rad + last_euler_error_rad_[1];
  out.yaw_rad = wrap_pi(yaw_rad + last_euler_error_rad_[2]);
  for (int i = 0; i < 3; ++i) {
    last_rate_bias_rad_s_[i] = fixed_bias_rad_s_[i] + drift_[i].value();
    out.w_b_0_b_rad_s[i] = w_rad_s[i] + last_rate_bias_rad_s_[i] +
                           rate_noise_sigma_rad_s_ * rate_noise_rng_.gaussian();
  }
  for (GaussMarkov& gm : drift_) {
    static_cast<void>(gm.step(drift_rng_));
  }
  return out;
}

}  // namespace gimbal::sim
