#include "gimbal/closed_loop/report.hpp"

#include <cmath>
#include <fmt/format.h>

namespace gimbal::sim::closed_loop {

namespace {

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

std::string series_csv(const std::vector<SeriesRecord>& series) {
  std::string out =
      "t_s,drift_az_deg,drift_el_deg,drift_total_deg,jitter_az_urad,jitter_el_urad,"
      "bias_true_y_deg_h,bias_true_z_deg_h,bias_est_x_deg_h,bias_est_y_deg_h,bias_est_z_deg_h,"
      "bias_sigma_y_deg_h,bias_sigma_z_deg_h,att_err_deg,nis,psi_m_deg,theta_m_deg,tau_a_N_m,"
      "tau_e_N_m\n";
  out.reserve(out.size() + series.size() * 200);
  for (const SeriesRecord& r : series) {
    out += fmt::format(
        "{:.4f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
        "{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
        r.t_s, r.drift_az_deg, r.drift_el_deg, r.drift_total_deg, r.jitter_az_urad,
        r.jitter_el_urad, r.bias_true_y_deg_h, r.bias_true_z_deg_h, r.bias_est_x_deg_h,
        r.bias_est_y_deg_h, r.bias_est_z_deg_h, r.bias_sigma_y_deg_h, r.bias_sigma_z_deg_h,
        r.att_err_deg, r.nis, r.psi_m_deg, r.theta_m_deg, r.tau_a_N_m, r.tau_e_N_m);
  }
  return out;
}

std::string inner_truth_csv(const InnerRateTruth& truth) {
  std::string out = std::string(kInnerTruthCsvHeader) + "\n";
  out.reserve(out.size() + truth.sight_el_rad_s.size() * 64);
  for (std::size_t k = 0; k < truth.sight_el_rad_s.size(); ++k) {
    out += fmt::format("{:.6f},{:.9g},{:.9g},{:.9g},{:.9g}\n",
                       static_cast<double>(k) / truth.sample_rate_hz, truth.sight_el_rad_s[k],
                       truth.sight_az_rad_s[k], truth.base_el_rad_s[k], truth.base_az_rad_s[k]);
  }
  return out;
}

nlohmann::json figures_json(const RunSummary& s) {
  nlohmann::json j;
  j["los_drift_deg"] = {{"az", number(s.los_drift_az_deg)},
                        {"el", number(s.los_drift_el_deg)},
                        {"total", number(s.los_drift_total_deg)}};
  j["los_drift_max_deg"] = number(s.los_drift_max_deg);
  j["bias_error_rms_deg_h"] = {{"y", number(s.bias_error_rms_y_deg_h)},
                               {"z", number(s.bias_error_rms_z_deg_h)}};
  j["bias_convergence_s"] = {{"y", number(s.bias_convergence_y_s)},
                             {"z", number(s.bias_convergence_z_s)}};
  j["los_jitter_rms_urad"] = number(s.los_jitter_rms_urad);
  j["los_jitter_axis_rms_urad"] = {{"az", number(s.los_jitter_az_rms_urad)},
                                   {"el", number(s.los_jitter_el_rms_urad)}};
  nlohmann::json tones = nlohmann::json::object();
  for (std::size_t i = 0; i < kJitterTones_rad_s.size(); ++i) {
    const double los = std::hypot(s.jitter_tone_az_urad[i], s.jitter_tone_el_urad[i]);
    const double base = std::hypot(s.base_tone_az_urad[i], s.base_tone_el_urad[i]);
    tones[fmt::format("{:g}_rad_s", kJitterTones_rad_s[i])] = {
        {"los_az_urad", number(s.jitter_tone_az_urad[i])},
        {"los_el_urad", number(s.jitter_tone_el_urad[i])},
        {"base_urad", number(base)},
        {"isolation_db",
         number(base > 0.0 && los > 0.0 ? 20.0 * std::log10(los / base) : std::nan(""))}};
  }
  j["los_jitter_tones"] = tones;
  j["torque_rms_N_m"] = {{"az", number(s.torque_rms_a_N_m)}, {"el", number(s.torque_rms_e_N_m)}};
  j["attitude_error_max_deg"] = number(s.attitude_error_max_deg);
  j["elevation_max_abs_deg"] = number(s.elevation_max_abs_deg);
  j["gimbal_lock_s"] = number(s.gimbal_lock_s);
  j["sim_s"] = number(s.sim_s);
  j["wall_s"] = number(s.wall_s);
  return j;
}

nlohmann::json mode_json(const std::vector<RunSummary>& runs) {
  if (runs.size() == 1) {
    nlohmann::json j = figures_json(runs.front());
    j["seed"] = runs.front().seed;
    j["saturated_steps"] = runs.front().saturated_steps;
    j["updates"] = {{"accepted", runs.front().updates_accepted},
                    {"rejected", runs.front().updates_rejected}};
    return j;
  }
  const SummaryStats st = summarize(runs);
  nlohmann::json j = figures_json(st.median);
  j["statistic"] = "median over runs (drift components: of their magnitudes)";
  j["p95"] = figures_json(st.p95);
  nlohmann::json per_run = nlohmann::json::array();
  for (const RunSummary& r : runs) {
    nlohmann::json one = figures_json(r);
    one["seed"] = r.seed;
    one["updates"] = {{"accepted", r.updates_accepted}, {"rejected", r.updates_rejected}};
    per_run.push_back(one);
  }
  j["per_run"] = per_run;
  return j;
}

double closed_loop_bandwidth_hz(double wn_hz, double xi) {
  // |T(jw)|^2 = 1/2 for T = (2 xi wn s + wn^2) / (s^2 + 2 xi wn s + wn^2):
  // w^2 / wn^2 = 1 + 2 xi^2 + sqrt((1 + 2 xi^2)^2 + 1).
  const double a = 1.0 + 2.0 * xi * xi;
  return wn_hz * std::sqrt(a + std::sqrt(a * a + 1.0));
}

}  // namespace gimbal::sim::closed_loop
