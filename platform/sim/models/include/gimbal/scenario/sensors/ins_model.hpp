// The host vehicle's inertial navigation system (paper Section 6): Euler angles of C_n_b and
// the body's inertial rates w_b_0_b, one message per period, delivered with a latency.
//
// Timing: message k is valid at validity_time_s = (receive time) - latency_s. With poll() the
// deliveries fall on the caller's ticks: the first tick at or after k * period + latency
// delivers message k, whose truth is taken at that tick minus the latency (so a message
// delivered at t always carries the truth of t - latency, and says so in its time stamps).
//
// Errors:
//   Euler angles: white (default) or first-order Gauss-Markov with the given stationary sigma
//     and time constant (one, or one per angle: euler_tau_axis_s), one independent process
//     per angle; heading wrapped to [-pi, pi).
//   A real INS's, each off by default (issue 17; docs/config.md, [sensors.ins]):
//     - a heading random walk: sigma sqrt(period) per message, from 0 at t = 0;
//     - a Schuler oscillation of roll and pitch: A sin(w_s t + phi) and A cos(w_s t + phi),
//       w_s = sqrt(g / R) (84.4 min), the two level channels a quarter period apart;
//     - a mounting misalignment: the INS measures its own frame ins, C_b_ins = R1(a) R2(b)
//       R3(c) (small angles about the body's x, y, z), so its Euler angles are those of
//       C_n_b C_b_ins and its rates C_ins_b w_b_0_b;
//     - a delay the firmware is not told: a message stamped valid at t - latency carries the
//       truth of t - latency - delay - jitter, jitter uniform in [0, delay_jitter_s).
//   Rates: fixed bias (configured, or drawn per run) + Gauss-Markov bias instability + white
//     noise of standard deviation ARW / sqrt(period) per message.
// Random streams: kInsRateFixedBias, kInsRateBiasDrift, kInsRateNoise, kInsEulerError,
// kInsHeadingWalk, kInsDelayJitter (a model that is off draws nothing).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/random.hpp"
#include "gimbal/scenario/sensors/gauss_markov.hpp"

namespace gimbal::sim {

enum class InsEulerErrorModel { kWhite, kGaussMarkov };

/// Angle order: roll, pitch, heading; rate order: p, q, r. SI units.
struct InsConfig {
  /// One message per estimator period (docs/results.md shows the figures at 100 Hz too).
  double rate_hz = 200.0;
  double latency_s = 0.0;
  Eigen::Vector3d euler_sigma_rad = Eigen::Vector3d(0.05, 0.05, 0.2) * est::units::kDeg;
  InsEulerErrorModel euler_error_model = InsEulerErrorModel::kWhite;
  double euler_tau_s = 60.0;  ///< Gauss-Markov time constant (euler_error_model kGaussMarkov)
  /// Per angle [roll, pitch, heading], in place of euler_tau_s where not 0.
  Eigen::Vector3d euler_tau_axis_s = Eigen::Vector3d::Zero();
  double heading_random_walk_rad_sqrt_s = 0.0;  ///< 0: none
  double schuler_amplitude_rad = 0.0;           ///< 0: none
  double schuler_phase_rad = 0.0;
  /// [about x_b, y_b, z_b] of the INS's frame against the body's (R1 R2 R3); 0: aligned.
  Eigen::Vector3d mount_misalignment_rad = Eigen::Vector3d::Zero();
  double undisclosed_delay_s = 0.0;  ///< beyond latency_s, not in the time stamps
  double delay_jitter_s = 0.0;       ///< uniform [0, this) more, per message
  Eigen::Vector3d rate_fixed_bias_rad_s = Eigen::Vector3d(1.0, 1.0, 1.0) * est::units::kDegPerHour;
  bool draw_rate_fixed_bias = false;  ///< draw N(0, sigma^2) per axis instead
  double rate_fixed_bias_sigma_rad_s = 1.0 * est::units::kDegPerHour;
  double rate_bias_instability_rad_s = 1.0 * est::units::kDegPerHour;
  double rate_bias_instability_tau_s = 60.0;
  double rate_arw_rad_sqrt_s = 0.1 * est::units::kDegPerSqrtHour;
  bool operator==(const InsConfig&) const = default;
};

struct InsSample {
  double validity_time_s = 0.0;  ///< time of the truth the message carries
  double receive_time_s = 0.0;   ///< time it reaches the estimator
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  Eigen::Vector3d w_b_0_b_rad_s = Eigen::Vector3d::Zero();
};

class InsModel {
 public:
  InsModel(const InsConfig& config, std::uint64_t seed);

  [[nodiscard]] double period_s() const { return period_s_; }
  /// Earliest time at which the next poll() delivers a message.
  [[nodiscard]] double next_receive_time_s() const;
  /// Delivers the next message if now_s has reached its receive time (1 ns tolerance), with
  /// the truth of motion.sample(now_s - latency - the undisclosed delay and its jitter),
  /// stamped valid at now_s - latency.
  [[nodiscard]] std::optional<InsSample> poll(double now_s, const VehicleMotion& motion);
  /// Builds one message from the truth at its validity time (truth.t_s) and advances the
  /// error processes by one period. poll() calls it; call it directly to schedule yourself.
  [[nodiscard]] InsSample measure(const MotionSample& truth, double receive_time_s);

  /// Rate bias (fixed + GM) and Euler errors of the last message, [p, q, r] / [roll, pitch,
  /// heading].
  [[nodiscard]] Eigen::Vector3d true_rate_bias_rad_s() const { return last_rate_bias_rad_s_; }
  [[nodiscard]] Eigen::Vector3d euler_error_rad() const { return last_euler_error_rad_; }
  /// The delay beyond latency_s of the last poll()'s message (undisclosed delay + jitter), s.
  [[nodiscard]] double last_hidden_delay_s() const { return last_hidden_delay_s_; }
  [[nodiscard]] const InsConfig& config() const { return config_; }

 private:
  InsConfig config_;
  double period_s_;
  Rng drift_rng_;
  Rng rate_noise_rng_;
  Rng euler_rng_;
  Rng heading_walk_rng_;
  Rng delay_rng_;
  Eigen::Matrix3d C_b_ins_ = Eigen::Matrix3d::Identity();
  bool misaligned_ = false;
  double heading_walk_rad_ = 0.0;
  double heading_walk_step_rad_ = 0.0;
  double last_hidden_delay_s_ = 0.0;
  Eigen::Vector3d fixed_bias_rad_s_ = Eigen::Vector3d::Zero();
  GaussMarkov drift_[3];
  GaussMarkov euler_gm_[3];
  double rate_noise_sigma_rad_s_ = 0.0;
  std::uint64_t next_index_ = 0;
  Eigen::Vector3d last_rate_bias_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_euler_error_rad_ = Eigen::Vector3d::Zero();
};

}  // namespace gimbal::sim
