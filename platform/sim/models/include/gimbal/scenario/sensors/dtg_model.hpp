// The two-axis dynamically tuned gyro on the elevation frame m (paper Section 6). It measures
// the y and z components of w_m_0_m (q_m, r_m), sampled at the inner-loop rate:
//   y = (1 + s) w + b_f + b_gm + k_T (T(t) - T_ref) + n,   then rounded to the quantization step
// with b_f the fixed (run-to-run) bias, b_gm the Gauss-Markov in-run bias (exact discrete
// form, started from its stationary distribution), n white rate noise of standard deviation
// ARW / sqrt(dt) per sample (the mean of white noise of PSD ARW^2 over one sample period), s a
// scale factor error, and k_T the bias's temperature coefficient. The temperature warms up from
// power-on: T(t) = T_end + (T_start - T_end) exp(-t / tau_warmup) (issue 16, deliverable 5;
// by default T stays at 25 degC and k_T = 0).
//
// Random streams (random.hpp): kDtgFixedBias (two draws at construction, used only when the
// fixed bias is drawn), kDtgBiasDrift (the GM processes), kDtgRateNoise (the white noise).
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/random.hpp"
#include "gimbal/scenario/sensors/gauss_markov.hpp"

namespace gimbal::sim {

/// Axis order everywhere: [0] = q_m (y of m), [1] = r_m (z of m). SI units.
struct DtgConfig {
  Eigen::Vector2d fixed_bias_rad_s = Eigen::Vector2d(100.0, 100.0) * est::units::kDegPerHour;
  /// Draw the fixed bias per run from N(0, fixed_bias_sigma^2) on each axis instead.
  bool draw_fixed_bias = false;
  double fixed_bias_sigma_rad_s = 100.0 * est::units::kDegPerHour;
  double bias_instability_rad_s = 30.0 * est::units::kDegPerHour;  ///< GM stationary sigma
  double bias_instability_tau_s = 100.0;                           ///< GM correlation time
  double arw_rad_sqrt_s = 0.15 * est::units::kDegPerSqrtHour;
  Eigen::Vector2d scale_factor_error = Eigen::Vector2d::Zero();  ///< fraction (1e-6 = 1 ppm)
  double quantization_rad_s = 0.0;                               ///< output LSB; 0: none
  /// The bias's temperature coefficient per axis (rad/s per K) and its reference temperature.
  Eigen::Vector2d bias_temperature_rad_s_per_k = Eigen::Vector2d::Zero();
  double bias_reference_temperature_c = 25.0;
  /// The warm-up from power-on: T_start to T_end with this time constant.
  double temperature_start_c = 25.0;
  double temperature_end_c = 25.0;
  double warmup_tau_s = 300.0;
  bool operator==(const DtgConfig&) const = default;
};

struct DtgReading {
  double q_m_rad_s = 0.0;
  double r_m_rad_s = 0.0;
};

class DtgModel {
 public:
  /// sample_period_s: time between measure() calls (the inner-loop period).
  DtgModel(const DtgConfig& config, double sample_period_s, std::uint64_t seed);

  /// One sample of the true inertial rate of m, in m (only y, z are used). Uses the bias of
  /// this sample, then advances the in-run bias to the next sample.
  [[nodiscard]] DtgReading measure(const Eigen::Vector3d& w_m_0_m_rad_s);

  /// Total bias (fixed + GM + temperature) applied to the last measure() (before it: to the
  /// next one), [q_m, r_m], for plots against the estimate.
  [[nodiscard]] Eigen::Vector2d true_bias_rad_s() const { return last_bias_rad_s_; }
  [[nodiscard]] Eigen::Vector2d fixed_bias_rad_s() const { return fixed_bias_rad_s_; }
  [[nodiscard]] const DtgConfig& config() const { return config_; }
  /// The DTG's temperature at the last measure() (before it: at power-on), degC.
  [[nodiscard]] double temperature_c() const { return temperature_c_; }
  /// The warm-up's temperature t seconds after power-on.
  [[nodiscard]] double temperature_at(double t_s) const;

 private:
  DtgConfig config_;
  Rng drift_rng_;
  Rng noise_rng_;
  Eigen::Vector2d fixed_bias_rad_s_ = Eigen::Vector2d::Zero();
  GaussMarkov drift_[2];
  double noise_sigma_rad_s_ = 0.0;
  Eigen::Vector2d last_bias_rad_s_ = Eigen::Vector2d::Zero();
  double sample_period_s_ = 0.0;
  std::uint64_t samples_ = 0;
  double temperature_c_ = 25.0;
  [[nodiscard]] Eigen::Vector2d temperature_bias_rad_s(double temperature_c) const;
};

}  // namespace gimbal::sim
