// The truth side of a closed-loop run, shared by both runners (closed_loop.hpp, with the
// sensor models read directly, and platform/sim/lockstep's firmware_loop.hpp, through the firmware
// on the simulated board): sight-line drift in inertial space, jitter above 5 Hz and the base
// tones' amplitudes, the bias error's RMS and convergence, torque RMS, the estimator's largest
// attitude error, the elevation joint's largest angle and when it reached 90 deg; and the decimated
// series record. Host-only.
//
// Jitter: the true sight frame's rotation about its own elevation and azimuth axes, summed
// step by step (SightLineMotion) and high-passed at 5 Hz; the base tones the same of the
// revolving base's frame. No angle against the horizon is differenced, so a sight line
// through the zenith or past 180 deg of azimuth adds nothing to it.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/closed_loop/los_metrics.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/scenario/motion.hpp"

namespace gimbal::sim::closed_loop {

/// What the truth looks like at one inner step t_k.
struct TruthAt {
  double t_s = 0.0;
  const Eigen::Matrix3d& C_0_n;
  const sim::MotionSample& motion;
  const est::JointAngles& joints;         ///< true psi_t, psi_m, theta_m
  const Eigen::Vector2d& dtg_bias_rad_s;  ///< true DTG bias [q_m, r_m] (fixed + drift)
};

class TruthFigures {
 public:
  explicit TruthFigures(const sim::ScenarioConfig& sc);

  /// From now on observe() also keeps the rates at the inner rate (reserved for the run).
  void keep_inner_rates(const sim::ScenarioConfig& sc);
  [[nodiscard]] const InnerRateTruth& inner_rates() const { return inner_; }

  /// Drift, jitter, tones and bias error at t_k (call once per inner step, in order).
  void observe(const TruthAt& truth, const est::AttitudeBiasEkf& ekf);
  /// The torque applied over the step that starts at t_k.
  void add_torque(double tau_a_N_m, double tau_e_N_m, bool saturated);
  /// The series record of the last observe() (torques and NIS as given).
  [[nodiscard]] SeriesRecord record(const TruthAt& truth, const est::AttitudeBiasEkf& ekf,
                                    const sim::plant::GimbalState& state, double tau_a_N_m,
                                    double tau_e_N_m, double last_nis) const;
  /// Writes every figure into s (the last observe() is the end of the run).
  void finish(RunSummary& s, std::uint64_t total_steps, double inner_period_s) const;

 private:
  struct BiasErrorStats {
    double sum_sq = 0.0;
    std::uint64_t n = 0;
    double converged_s;
    void add(double t_s, double err_deg_h, bool in_window);
    [[nodiscard]] double rms() const;
  };

  double window_start_s_;
  bool started_ = false;
  double cos_el0_ = 1.0;
  DriftTracker drift_;
  SightLineMotion los_motion_;   ///< the sight frame m: the jitter
  SightLineMotion base_motion_;  ///< the revolving base t: the base tones
  HighPass2 hp_az_, hp_el_, hp_base_az_, hp_base_el_;
  std::array<ToneAmplitude, 3> tone_az_, tone_el_, base_tone_az_, base_tone_el_;
  double jitter_sq_az_ = 0.0;
  double jitter_sq_el_ = 0.0;
  std::uint64_t jitter_n_ = 0;
  double tau_sq_a_ = 0.0;
  double tau_sq_e_ = 0.0;
  std::uint64_t saturated_steps_ = 0;
  double drift_max_deg_ = 0.0;
  double attitude_error_max_deg_ = 0.0;
  double elevation_max_abs_deg_ = 0.0;
  double gimbal_lock_s_;
  BiasErrorStats bias_y_, bias_z_;
  bool keep_inner_ = false;
  InnerRateTruth inner_;
  AzEl last_los_{}, last_base_{};
  // Of the last observe():
  DriftSample last_drift_{};
  double last_d_az_ = 0.0;
  double last_att_err_deg_ = 0.0;
  double last_j_az_ = 0.0;
  double last_j_el_ = 0.0;
};

}  // namespace gimbal::sim::closed_loop
