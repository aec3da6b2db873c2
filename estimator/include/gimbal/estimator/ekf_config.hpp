// Configuration of the sight-line attitude and gyro-bias filter (Section 3).
// Axis order of the rate and bias vectors is the m frame's: x = the rebuilt roll rate p_m
// (eq. 4), y = DTG pitch rate q_m, z = DTG yaw rate r_m. Angles in rad, rates in rad/s.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "gimbal/estimator/units.hpp"

namespace gimbal::est {

/// The bias warm start's model (warm_start.hpp; docs/estimator.md, "Warm start"), per axis,
/// 1 sigma.
struct WarmStartModel {
  /// How far a bias moves from one power-on to the next (a DTG's turn-on repeatability).
  Eigen::Vector3d repeatability_rad_s = Eigen::Vector3d::Constant(5.0 * units::kDegPerHour);
  /// How far it may move per kelvin of DTG temperature change.
  Eigen::Vector3d temperature_rad_s_per_k = Eigen::Vector3d::Constant(1.0 * units::kDegPerHour);
  /// A save older than this is not used (30 days).
  double max_age_s = 30.0 * 24.0 * 3600.0;
  bool operator==(const WarmStartModel&) const = default;
};

/// The model of the INS Euler-angle errors (docs/estimator.md, "A correlated INS").
enum class InsErrorModel : std::uint8_t {
  /// The paper's: white from message to message, ins_euler_sigma_rad; six states.
  kWhite,
  /// First-order Gauss-Markov per angle, stationary sigma ins_euler_sigma_rad, correlation
  /// time ins_error_tau_s, with ins_euler_white_sigma_rad white on top: three more states,
  /// the INS's roll, pitch and heading errors.
  kGaussMarkov,
};

struct EkfConfig {
  double rate_hz = 200.0;  ///< propagation rate of the estimator task
  /// Earth rate removed from the propagation (eq. 13) at this latitude; transport rate zero.
  bool earth_rate_enabled = true;
  double latitude_rad = 39.9 * units::kDeg;

  /// White rate noise of each axis (angle random walk, rad/sqrt(s)). x: the INS p, q noise
  /// seen through eq. (4); y, z: the DTG.
  Eigen::Vector3d arw_rad_sqrt_s = Eigen::Vector3d(0.1, 0.15, 0.15) * units::kDegPerSqrtHour;
  /// In-run bias instability (first-order Gauss-Markov, eqs. 20-21): steady-state sigma and
  /// correlation time; its driving noise has PSD 2 sigma^2 / tau.
  Eigen::Vector3d bias_instability_rad_s = Eigen::Vector3d(1.0, 30.0, 30.0) * units::kDegPerHour;
  Eigen::Vector3d bias_instability_tau_s = Eigen::Vector3d(60.0, 100.0, 100.0);
  /// Correlation time of the filter's single bias state, which merges the fixed bias (eq. 19)
  /// and the in-run drift. Infinity (the default) keeps the nominal bias constant between
  /// updates, the model for a state "mostly dominated by b_f"; a finite value makes the state
  /// itself Gauss-Markov (eq. 20) and its estimate decays towards zero between updates.
  Eigen::Vector3d bias_state_tau_s =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  /// Initial standard deviations (eq. 19 for the bias).
  Eigen::Vector3d bias_prior_rad_s = Eigen::Vector3d(10.0, 150.0, 150.0) * units::kDegPerHour;
  Eigen::Vector3d attitude_prior_rad = Eigen::Vector3d::Constant(0.3 * units::kDeg);

  /// Measurement noise of eqs. (22)-(26): INS Euler angles (roll, pitch, heading) and the three
  /// encoders (psi_t, psi_m, theta_m), white, 1 sigma.
  Eigen::Vector3d ins_euler_sigma_rad = Eigen::Vector3d(0.05, 0.05, 0.2) * units::kDeg;
  Eigen::Vector3d encoder_sigma_rad = Eigen::Vector3d::Constant(0.05 * units::kDeg);
  InsErrorModel ins_error_model = InsErrorModel::kWhite;
  /// kGaussMarkov only: the correlation time of each angle's error (roll, pitch, heading).
  Eigen::Vector3d ins_error_tau_s = Eigen::Vector3d::Constant(60.0);
  /// kGaussMarkov only: white noise on top of the correlated error, 1 sigma, > 0. Without it
  /// the measurement noise would be the encoders' alone, of rank 2 (psi_t and psi_m turn about
  /// one axis), and one update would make the covariance singular in the direction they leave
  /// unseen. 0.01 deg is the order of an INS message's quantization.
  Eigen::Vector3d ins_euler_white_sigma_rad = Eigen::Vector3d::Constant(0.01 * units::kDeg);

  /// Model the coupling of eq. (4): the rebuilt roll rate carries -tan(theta_m) times the yaw
  /// gyro's bias error, so the x bias state is the INS-side error only (docs/estimator.md).
  bool model_roll_coupling = true;
  /// Innovation gate on the normalised innovation squared (3 dof); 0 disables it.
  double innovation_gate_nis = 30.0;
  WarmStartModel warm_start{};
  bool operator==(const EkfConfig&) const = default;
};

}  // namespace gimbal::est
