#include "gimbal/closed_loop/truth_figures.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kRadSToDegH = 1.0 / est::units::kDegPerHour;
constexpr double kJitterHighPass_hz = 5.0;  // below 60 rad/s (9.5 Hz), above the vehicle motion
constexpr double kJitterSettle_s = 5.0;     // high-pass and loop transients excluded
constexpr double kConvergenceBand_deg_h = 10.0;
constexpr double kBiasRmsWindow_s = 60.0;

std::array<ToneAmplitude, 3> tones() {
  return {ToneAmplitude(kJitterTones_rad_s[0]), ToneAmplitude(kJitterTones_rad_s[1]),
          ToneAmplitude(kJitterTones_rad_s[2])};
}
}  // namespace

void TruthFigures::BiasErrorStats::add(double t_s, double err_deg_h, bool in_window) {
  if (std::isinf(converged_s) && std::abs(err_deg_h) < kConvergenceBand_deg_h) {
    converged_s = t_s;
  }
  if (in_window) {
    sum_sq += err_deg_h * err_deg_h;
    ++n;
  }
}

double TruthFigures::BiasErrorStats::rms() const {
  return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
}

TruthFigures::TruthFigures(const sim::ScenarioConfig& sc)
    : window_start_s_(std::max(0.0, sc.duration_s - kBiasRmsWindow_s)),
      hp_az_(kJitterHighPass_hz, 1.0 / sim::inner_period_s(sc)),
      hp_el_(kJitterHighPass_hz, 1.0 / sim::inner_period_s(sc)),
      hp_base_az_(kJitterHighPass_hz, 1.0 / sim::inner_period_s(sc)),
      hp_base_el_(kJitterHighPass_hz, 1.0 / sim::inner_period_s(sc)),
      tone_az_(tones()),
      tone_el_(tones()),
      base_tone_az_(tones()),
      base_tone_el_(tones()),
      gimbal_lock_s_(std::numeric_limits<double>::infinity()),
      bias_y_{0.0, 0, std::numeric_limits<double>::infinity()},
      bias_z_{0.0, 0, std::numeric_limits<double>::infinity()} {}

void TruthFigures::keep_inner_rates(const sim::ScenarioConfig& sc) {
  keep_inner_ = true;
  inner_.sample_rate_hz = 1.0 / sim::inner_period_s(sc);
  const auto steps = static_cast<std::size_t>(sc.duration_s * inner_.sample_rate_hz) + 2U;
  for (std::vector<double>* v : {&inner_.sight_el_rad_s, &inner_.sight_az_rad_s,
                                 &inner_.base_el_rad_s, &inner_.base_az_rad_s}) {
    v->reserve(steps);
  }
}

void TruthFigures::observe(const TruthAt& truth, const est::AttitudeBiasEkf& ekf) {
  const double t = truth.t_s;
  const Eigen::Matrix3d c_n_m = truth.motion.C_n_b * est::C_b_m(truth.joints);
  const Eigen::Matrix3d c_0_m = truth.C_0_n * c_n_m;
  const Eigen::Vector3d los_0 = c_0_m.col(0);
  if (!started_) {
    drift_.start(los_0);
    cos_el0_ = std::cos(az_el_of(los_0).el_rad);
    started_ = true;
  }
  const AzEl base = base_motion_.step(truth.C_0_n * truth.motion.C_n_t);
  const double jb_az = hp_base_az_.step(base.az_rad);
  const double jb_el = hp_base_el_.step(base.el_rad);
  last_drift_ = drift_.sample(los_0);
  last_d_az_ = last_drift_.az_rad * cos_el0_;
  drift_max_deg_ = std::max(drift_max_deg_, last_drift_.total_rad * kRadToDeg);
  const AzEl los = los_motion_.step(c_0_m);
  last_j_az_ = hp_az_.step(los.az_rad);
  last_j_el_ = hp_el_.step(los.el_rad);
  if (keep_inner_) {
    const double fs = inner_.sample_rate_hz;
    const bool first = inner_.sight_el_rad_s.empty();
    inner_.sight_el_rad_s.push_back(first ? 0.0 : (los.el_rad - last_los_.el_rad) * fs);
    inner_.sight_az_rad_s.push_back(first ? 0.0 : (los.az_rad - last_los_.az_rad) * fs);
    inner_.base_el_rad_s.push_back(first ? 0.0 : (base.el_rad - last_base_.el_rad) * fs);
    inner_.base_az_rad_s.push_back(first ? 0.0 : (base.az_rad - last_base_.az_rad) * fs);
    last_los_ = los;
    last_base_ = base;
  }
  const double el_deg = std::abs(truth.joints.theta_m_rad) * kRadToDeg;
  elevation_max_abs_deg_ = std::max(elevation_max_abs_deg_, el_deg);
  if (std::isinf(gimbal_lock_s_) && el_deg >= 90.0) {
    gimbal_lock_s_ = t;
  }
  last_att_err_deg_ =
      ekf.initialized() ? est::log_so3(ekf.C_n_m() * c_n_m.transpose()).norm() * kRadToDeg : 0.0;
  attitude_error_max_deg_ = std::max(attitude_error_max_deg_, last_att_err_deg_);
  if (t >= kJitterSettle_s) {
    jitter_sq_az_ += last_j_az_ * last_j_az_;
    jitter_sq_el_ += last_j_el_ * last_j_el_;
    ++jitter_n_;
    for (std::size_t i = 0; i < tone_az_.size(); ++i) {
      tone_az_[i].add(t, last_j_az_);
      tone_el_[i].add(t, last_j_el_);
      base_tone_az_[i].add(t, jb_az);
      base_tone_el_[i].add(t, jb_el);
    }
  }
  const est::Vec3& b_hat = ekf.bias_rad_s();
  bias_y_.add(t, (b_hat.y() - truth.dtg_bias_rad_s.x()) * kRadSToDegH, t >= window_start_s_);
  bias_z_.add(t, (b_hat.z() - truth.dtg_bias_rad_s.y()) * kRadSToDegH, t >= window_start_s_);
}

void TruthFigures::add_torque(double tau_a_N_m, double tau_e_N_m, bool saturated) {
  saturated_steps_ += saturated ? 1U : 0U;
  tau_sq_a_ += tau_a_N_m * tau_a_N_m;
  tau_sq_e_ += tau_e_N_m * tau_e_N_m;
}

SeriesRecord TruthFigures::record(const TruthAt& truth, const est::AttitudeBiasEkf& ekf,
                                  const sim::plant::GimbalState& state, double tau_a_N_m,
                                  double tau_e_N_m, double last_nis) const {
  SeriesRecord r;
  r.t_s = truth.t_s;
  r.drift_az_deg = last_d_az_ * kRadToDeg;
  r.drift_el_deg = last_drift_.el_rad * kRadToDeg;
  r.drift_total_deg = last_drift_.total_rad * kRadToDeg;
  r.jitter_az_urad = last_j_az_ * 1e6;
  r.jitter_el_urad = last_j_el_ * 1e6;
  r.bias_true_y_deg_h = truth.dtg_bias_rad_s.x() * kRadSToDegH;
  r.bias_true_z_deg_h = truth.dtg_bias_rad_s.y() * kRadSToDegH;
  const est::Vec3& b_hat = ekf.bias_rad_s();
  r.bias_est_x_deg_h = b_hat.x() * kRadSToDegH;
  r.bias_est_y_deg_h = b_hat.y() * kRadSToDegH;
  r.bias_est_z_deg_h = b_hat.z() * kRadSToDegH;
  const est::Vec3 sig = ekf.bias_sigma_rad_s();
  r.bias_sigma_y_deg_h = sig.y() * kRadSToDegH;
  r.bias_sigma_z_deg_h = sig.z() * kRadSToDegH;
  r.att_err_deg = last_att_err_deg_;
  r.nis = last_nis;
  r.psi_m_deg = state.psi_m_rad * kRadToDeg;
  r.theta_m_deg = state.theta_m_rad * kRadToDeg;
  r.tau_a_N_m = tau_a_N_m;
  r.tau_e_N_m = tau_e_N_m;
  return r;
}

void TruthFigures::finish(RunSummary& s, std::uint64_t total_steps, double inner_period_s) const {
  s.los_drift_az_deg = last_d_az_ * kRadToDeg;
  s.los_drift_el_deg = last_drift_.el_rad * kRadToDeg;
  s.los_drift_total_deg = last_drift_.total_rad * kRadToDeg;
  s.los_drift_max_deg = drift_max_deg_;
  s.bias_error_rms_y_deg_h = bias_y_.rms();
  s.bias_error_rms_z_deg_h = bias_z_.rms();
  s.bias_convergence_y_s = bias_y_.converged_s;
  s.bias_convergence_z_s = bias_z_.converged_s;
  if (jitter_n_ > 0) {
    s.los_jitter_az_rms_urad = std::sqrt(jitter_sq_az_ / static_cast<double>(jitter_n_)) * 1e6;
    s.los_jitter_el_rms_urad = std::sqrt(jitter_sq_el_ / static_cast<double>(jitter_n_)) * 1e6;
  }
  s.los_jitter_rms_urad = std::hypot(s.los_jitter_az_rms_urad, s.los_jitter_el_rms_urad);
  for (std::size_t i = 0; i < tone_az_.size(); ++i) {
    s.jitter_tone_az_urad[i] = tone_az_[i].amplitude() * 1e6;
    s.jitter_tone_el_urad[i] = tone_el_[i].amplitude() * 1e6;
    s.base_tone_az_urad[i] = base_tone_az_[i].amplitude() * 1e6;
    s.base_tone_el_urad[i] = base_tone_el_[i].amplitude() * 1e6;
  }
  const double n_steps = static_cast<double>(total_steps + 1);
  s.torque_rms_a_N_m = std::sqrt(tau_sq_a_ / n_steps);
  s.torque_rms_e_N_m = std::sqrt(tau_sq_e_ / n_steps);
  s.saturated_steps = saturated_steps_;
  s.attitude_error_max_deg = attitude_error_max_deg_;
  s.elevation_max_abs_deg = elevation_max_abs_deg_;
  s.gimbal_lock_s = gimbal_lock_s_;
  s.sim_s = static_cast<double>(total_steps) * inner_period_s;
}

}  // namespace gimbal::sim::closed_loop
