// The paper's closed loop (Fig. 3) in simulation: vehicle and base motion -> gimbal plant ->
// DTG, encoders, INS models -> eq. (4) roll rate -> EKF (bias estimation) -> PI stabilization
// with dynamic inversion -> torques -> plant. Deterministic: the seed and the config fix every
// random number, and time is the simulation's own.
//
// Timing of one inner step k (t_k = k / inner_rate):
//   1. read the encoders at t_k; take the INS message received at t_k, if any (the first one
//      aligns the filter: ALIGN);
//   2. at an estimator tick (k multiple of inner/estimator), the firmware's estimator step
//      (fw::EstimatorStep): propagate the EKF with the raw increments accumulated over
//      [t_k - T_est, t_k), then fuse the INS messages received by t_k;
//   3. sample the DTG (true w_m_0_m of the plant at t_k) and take the firmware's inner-loop
//      step (fw::InnerLoopStep): p_m (eq. 4) from the latest INS p, q, the raw increment, the
//      bias-corrected q_m, r_m (raw ones when bias estimation is off), guidance (STABILIZE)
//      and the stabilizer;
//   4. integrate the plant from t_k to t_k+1 (RK4, plant_substeps steps, torque held).
// The same steps run through the real drivers and the firmware's scheduler on the lock-step
// board (platform/sim/lockstep/firmware_loop.hpp).
// Host-only (tools/): it allocates the output series and reads a wall clock for wall_s.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gimbal/estimator/warm_start.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {

/// One decimated output record (degrees, deg/h, microradians at the edge, as in the CSV).
struct SeriesRecord {
  double t_s = 0.0;
  double drift_az_deg = 0.0;  ///< inertial sight-line azimuth change (cross-track, * cos el)
  double drift_el_deg = 0.0;
  double drift_total_deg = 0.0;
  double jitter_az_urad = 0.0;  ///< high-passed (5 Hz) drift_az
  double jitter_el_urad = 0.0;
  double bias_true_y_deg_h = 0.0;
  double bias_true_z_deg_h = 0.0;
  double bias_est_x_deg_h = 0.0;
  double bias_est_y_deg_h = 0.0;
  double bias_est_z_deg_h = 0.0;
  double bias_sigma_y_deg_h = 0.0;
  double bias_sigma_z_deg_h = 0.0;
  double att_err_deg = 0.0;  ///< |log(C_hat C_true^T)| of the estimator
  double nis = 0.0;          ///< last update's normalised innovation squared
  double psi_m_deg = 0.0;
  double theta_m_deg = 0.0;
  double tau_a_N_m = 0.0;
  double tau_e_N_m = 0.0;
};

/// How many SeriesRecords a run of total_steps inner steps writes, one every output_decimation
/// steps, with room for the last: what every runner reserves before its loop.
inline std::size_t series_capacity(std::uint64_t total_steps, int output_decimation) {
  return static_cast<std::size_t>(total_steps / static_cast<std::uint64_t>(output_decimation) + 2);
}

/// The base-disturbance tones whose sight-line amplitude is reported.
inline constexpr std::array<double, 3> kJitterTones_rad_s = {60.0, 101.0, 258.0};

struct RunSummary {
  std::uint64_t seed = 0;
  bool bias_estimation = true;
  double los_drift_az_deg = 0.0;
  double los_drift_el_deg = 0.0;
  double los_drift_total_deg = 0.0;
  double los_drift_max_deg = 0.0;
  double bias_error_rms_y_deg_h = 0.0;  ///< over the last 60 s (or the whole run if shorter)
  double bias_error_rms_z_deg_h = 0.0;
  double bias_convergence_y_s = 0.0;  ///< first time within 10 deg/h of the truth; +inf: never
  double bias_convergence_z_s = 0.0;
  double los_jitter_rms_urad = 0.0;  ///< sqrt(az^2 + el^2) of the high-passed angles
  double los_jitter_az_rms_urad = 0.0;
  double los_jitter_el_rms_urad = 0.0;
  std::array<double, 3> jitter_tone_az_urad{};  ///< amplitude at kJitterTones_rad_s
  std::array<double, 3> jitter_tone_el_urad{};
  /// The same tones in the revolving base's own x axis (what the sight would see if it were
  /// clamped to the base): their ratio to the sight's is the isolation of the loop.
  std::array<double, 3> base_tone_az_urad{};
  std::array<double, 3> base_tone_el_urad{};
  double torque_rms_a_N_m = 0.0;
  double torque_rms_e_N_m = 0.0;
  std::uint64_t saturated_steps = 0;
  std::uint64_t updates_accepted = 0;
  std::uint64_t updates_rejected = 0;
  /// A warm start's prior the updates contradicted (RunOptions::warm_prior; 0 or 1).
  std::uint64_t warm_prior_rejected = 0;
  /// Largest |log(C_hat C_true^T)| of the estimator once it is initialized (deg).
  double attitude_error_max_deg = 0.0;
  /// Largest |theta_m| of the true elevation joint, and the first time it reached 90 deg
  /// (the two-axis gimbal's singular point: eq. 4's tan, gimbal lock); +inf: never.
  double elevation_max_abs_deg = 0.0;
  double gimbal_lock_s = std::numeric_limits<double>::infinity();
  double sim_s = 0.0;
  double wall_s = 0.0;
};

/// The truth at the inner rate, for `gimbal-tune report --truth` (gimbal-sim --truth-rates):
/// per inner step, the true sight frame's rotation rate about its own elevation (y) and
/// azimuth (z) axes, and the revolving base's (the turret frame t) about its own, rad/s. Each
/// is a step's summed angle (SightLineMotion) over the step; the first step is 0.
struct InnerRateTruth {
  double sample_rate_hz = 0.0;
  std::vector<double> sight_el_rad_s, sight_az_rad_s, base_el_rad_s, base_az_rad_s;
};

struct RunOutput {
  RunSummary summary;
  std::vector<SeriesRecord> series;  ///< empty unless asked for
  InnerRateTruth inner_truth;        ///< empty unless asked for (record_inner_truth)
};

struct RunOptions {
  bool record_series = false;
  bool record_inner_truth = false;  ///< RunOutput::inner_truth
  /// A warm start: the estimator's first alignment starts from this bias prior.
  std::optional<est::BiasPrior> warm_prior;
  /// Called now and then with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;
};

/// Runs one closed-loop simulation. A non-finite state (plant, estimator, torque) stops the
/// run with an error naming the time and what diverged.
[[nodiscard]] std::expected<RunOutput, std::string> run_closed_loop(const sim::SimConfig& config,
                                                                    const RunOptions& options = {});

}  // namespace gimbal::sim::closed_loop
