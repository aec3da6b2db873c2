#include "gimbal/closed_loop/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "gimbal/closed_loop/joint_rate_filter.hpp"
#include "gimbal/closed_loop/los_metrics.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/plant/integrator.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::loop {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kRadSToDegH = 1.0 / est::units::kDegPerHour;
constexpr double kJitterHighPass_hz = 5.0;  // below 60 rad/s (9.5 Hz), above the vehicle motion
constexpr double kJitterSettle_s = 5.0;     // high-pass and loop transients excluded
constexpr double kConvergenceBand_deg_h = 10.0;
constexpr double kBiasRmsWindow_s = 60.0;

/// Sums for the per-axis bias error RMS over the last window and the first convergence time.
struct BiasErrorStats {
  double sum_sq = 0.0;
  std::uint64_t n = 0;
  double converged_s = std::numeric_limits<double>::infinity();
  void add(double t_s, double err_deg_h, bool in_window) {
    if (std::isinf(converged_s) && std::abs(err_deg_h) < kConvergenceBand_deg_h) {
      converged_s = t_s;
    }
    if (in_window) {
      sum_sq += err_deg_h * err_deg_h;
      ++n;
    }
  }
  [[nodiscard]] double rms() const {
    return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
  }
};

std::string diverged(double t_s, const char* what) {
  return fmt::format("simulation diverged at t = {:.4f} s: {} is not finite", t_s, what);
}

}  // namespace

std::expected<RunOutput, std::string> run_closed_loop(const sim::SimConfig& config,
                                                      const RunOptions& options) {
  if (auto ok = sim::validate_config(config); !ok) {
    return std::unexpected(ok.error());
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::ScenarioConfig& sc = config.scenario;
  const double T = sim::inner_period_s(sc);
  const int steps_per_est = sim::inner_steps_per_estimator_step(sc);
  const auto total_steps = static_cast<std::uint64_t>(std::llround(sc.duration_s / T));
  const double h = T / sc.plant_substeps;

  // World, plant and sensors.
  const sim::VehicleMotion motion(sc.motion, sc.earth_rate_enabled, sc.latitude_rad);
  const plant::GimbalDynamics dyn(config.plant);
  sim::DtgModel dtg(config.sensors.dtg, T, sc.seed);
  sim::InsModel ins(config.sensors.ins, sc.seed);
  sim::EncoderModel encoders(config.sensors.encoders, sc.seed);

  // Firmware side: controller and estimator.
  ctl::Stabilizer stabilizer;
  if (stabilizer.configure(config.controller, ctl::linearize_at_paper_point(config.plant)) !=
      ctl::StabilizerStatus::kOk) {
    return std::unexpected("controller: configuration refused (rate, gains, limits or model)");
  }
  est::AttitudeBiasEkf ekf;
  if (ekf.configure(config.estimator) != est::EkfStatus::kOk) {
    return std::unexpected("estimator: configuration refused");
  }
  JointRateFilter joint_rates(kJointRateCutoff_hz, 1.0 / T);

  plant::GimbalState state{sc.initial_psi_m_rad, sc.initial_theta_m_rad,
                           sc.initial_psi_m_rate_rad_s, sc.initial_theta_m_rate_rad_s};
  auto base_at = [&motion](double t_s) { return sim::base_motion(motion.sample(t_s)); };

  // Figures.
  RunOutput out;
  RunSummary& s = out.summary;
  s.seed = sc.seed;
  s.bias_estimation = sc.bias_estimation;
  if (options.record_series) {
    out.series.reserve(total_steps / static_cast<std::uint64_t>(sc.output_decimation) + 2);
  }
  DriftTracker drift;
  HighPass2 hp_az(kJitterHighPass_hz, 1.0 / T);
  HighPass2 hp_el(kJitterHighPass_hz, 1.0 / T);
  std::array<ToneAmplitude, 3> tone_az{ToneAmplitude(kJitterTones_rad_s[0]),
                                       ToneAmplitude(kJitterTones_rad_s[1]),
                                       ToneAmplitude(kJitterTones_rad_s[2])};
  std::array<ToneAmplitude, 3> tone_el = tone_az;
  std::array<ToneAmplitude, 3> base_tone_az = tone_az;
  std::array<ToneAmplitude, 3> base_tone_el = tone_az;
  DriftTracker base_drift;
  HighPass2 hp_base_az(kJitterHighPass_hz, 1.0 / T);
  HighPass2 hp_base_el(kJitterHighPass_hz, 1.0 / T);
  double jitter_sq_az = 0.0;
  double jitter_sq_el = 0.0;
  std::uint64_t jitter_n = 0;
  double tau_sq_a = 0.0;
  double tau_sq_e = 0.0;
  BiasErrorStats bias_y;
  BiasErrorStats bias_z;
  const double window_start_s = std::max(0.0, sc.duration_s - kBiasRmsWindow_s);
  double last_nis = 0.0;

  std::optional<sim::InsSample> latest_ins;
  std::optional<sim::InsSample> pending_ins;
  est::Vec3 increment = est::Vec3::Zero();
  double cos_el0 = 1.0;
  const auto progress_every = std::max<std::uint64_t>(1, total_steps / 200);

  for (std::uint64_t k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const sim::MotionSample ms = motion.sample(t);
    const plant::BaseMotion base = sim::base_motion(ms);
    const plant::GimbalKinematics kin = dyn.kinematics(state, base);
    const est::JointAngles joints_true{ms.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};

    // 1. Estimator tick: propagate over the last period, then fuse what arrived.
    const est::JointAngles enc = encoders.measure(joints_true);
    if (k > 0 && k % static_cast<std::uint64_t>(steps_per_est) == 0 && ekf.initialized()) {
      if (ekf.propagate({increment, T * steps_per_est, enc.theta_m_rad}) != est::EkfStatus::kOk) {
        return std::unexpected(diverged(t, "the estimator's rate increment"));
      }
      increment.setZero();
      if (pending_ins) {
        const est::UpdateResult r =
            ekf.update({pending_ins->roll_rad, pending_ins->pitch_rad, pending_ins->yaw_rad, enc});
        (r.accepted ? s.updates_accepted : s.updates_rejected) += 1;
        last_nis = r.nis;
        pending_ins.reset();
      }
      if (!ekf.C_n_m().allFinite() || !ekf.covariance().allFinite()) {
        return std::unexpected(diverged(t, "the estimator state"));
      }
    }

    // 2. Sensors.
    const sim::DtgReading gyro = dtg.measure(kin.w_m_0_m_rad_s);
    if (auto msg = ins.poll(t, motion)) {
      latest_ins = *msg;
      pending_ins = *msg;
      if (!ekf.initialized()) {  // ALIGN: the first INS message and the encoders
        if (ekf.initialize({msg->roll_rad, msg->pitch_rad, msg->yaw_rad, enc}) !=
            est::EkfStatus::kOk) {
          return std::unexpected(diverged(t, "the first attitude measurement"));
        }
        pending_ins.reset();
        increment.setZero();
      }
    }

    // 3. Eq. (4) and the raw increment for the estimator.
    const est::Vec3 w_ins = latest_ins ? latest_ins->w_b_0_b_rad_s : est::Vec3::Zero();
    const double p_m = est::roll_rate_from_kinematics(w_ins.x(), w_ins.y(), gyro.r_m_rad_s, enc);
    const est::Vec3 raw(p_m, gyro.q_m_rad_s, gyro.r_m_rad_s);
    increment += raw * T;

    // Truth figures at t_k.
    const Eigen::Matrix3d c_0_n = motion.C_0_n(t);
    const Eigen::Vector3d los_0 = c_0_n * ms.C_n_b * est::C_b_m(joints_true).col(0);
    if (k == 0) {
      drift.start(los_0);
      cos_el0 = std::cos(az_el_of(los_0).el_rad);
    }
    const Eigen::Vector3d base_x_0 = c_0_n * ms.C_n_t.col(0);
    if (k == 0) {
      base_drift.start(base_x_0);
    }
    const DriftSample bd = base_drift.sample(base_x_0);
    const double jb_az = hp_base_az.step(bd.az_rad * cos_el0);
    const double jb_el = hp_base_el.step(bd.el_rad);
    const DriftSample d = drift.sample(los_0);
    const double d_az = d.az_rad * cos_el0;
    s.los_drift_max_deg = std::max(s.los_drift_max_deg, d.total_rad * kRadToDeg);
    const double j_az = hp_az.step(d_az);
    const double j_el = hp_el.step(d.el_rad);
    if (t >= kJitterSettle_s) {
      jitter_sq_az += j_az * j_az;
      jitter_sq_el += j_el * j_el;
      ++jitter_n;
      for (std::size_t i = 0; i < tone_az.size(); ++i) {
        tone_az[i].add(t, j_az);
        tone_el[i].add(t, j_el);
        base_tone_az[i].add(t, jb_az);
        base_tone_el[i].add(t, jb_el);
      }
    }
    const Eigen::Vector2d b_true = dtg.true_bias_rad_s();
    const est::Vec3& b_hat = ekf.bias_rad_s();
    bias_y.add(t, (b_hat.y() - b_true.x()) * kRadSToDegH, t >= window_start_s);
    bias_z.add(t, (b_hat.z() - b_true.y()) * kRadSToDegH, t >= window_start_s);

    // 4. Stabilizer on the corrected rates.
    const est::Vec3 w_loop = sc.bias_estimation ? ekf.corrected_rate(raw, enc.theta_m_rad) : raw;
    const JointRateEstimate jr = joint_rates.step(enc.psi_m_rad, enc.theta_m_rad);
    ctl::StabilizerInput in;
    in.q_m_rad_s = w_loop.y();
    in.r_m_rad_s = w_loop.z();
    in.psi_m_rad = enc.psi_m_rad;
    in.theta_m_rad = enc.theta_m_rad;
    in.psi_m_rate_rad_s = jr.psi_m_rad_s;
    in.theta_m_rate_rad_s = jr.theta_m_rad_s;
    const ctl::StabilizerOutput u = stabilizer.step(in);
    if (u.status != ctl::StabilizerStatus::kOk) {
      return std::unexpected(diverged(t, "the stabilizer input"));
    }
    s.saturated_steps += (u.saturated_a || u.saturated_e) ? 1U : 0U;
    tau_sq_a += u.tau_a_N_m * u.tau_a_N_m;
    tau_sq_e += u.tau_e_N_m * u.tau_e_N_m;

    if (options.record_series && k % static_cast<std::uint64_t>(sc.output_decimation) == 0) {
      SeriesRecord r;
      r.t_s = t;
      r.drift_az_deg = d_az * kRadToDeg;
      r.drift_el_deg = d.el_rad * kRadToDeg;
      r.drift_total_deg = d.total_rad * kRadToDeg;
      r.jitter_az_urad = j_az * 1e6;
      r.jitter_el_urad = j_el * 1e6;
      r.bias_true_y_deg_h = b_true.x() * kRadSToDegH;
      r.bias_true_z_deg_h = b_true.y() * kRadSToDegH;
      r.bias_est_x_deg_h = b_hat.x() * kRadSToDegH;
      r.bias_est_y_deg_h = b_hat.y() * kRadSToDegH;
      r.bias_est_z_deg_h = b_hat.z() * kRadSToDegH;
      const est::Vec3 sig = ekf.bias_sigma_rad_s();
      r.bias_sigma_y_deg_h = sig.y() * kRadSToDegH;
      r.bias_sigma_z_deg_h = sig.z() * kRadSToDegH;
      const est::Mat3 c_true = ms.C_n_b * est::C_b_m(joints_true);
      r.att_err_deg = est::log_so3(ekf.C_n_m() * c_true.transpose()).norm() * kRadToDeg;
      r.nis = last_nis;
      r.psi_m_deg = state.psi_m_rad * kRadToDeg;
      r.theta_m_deg = state.theta_m_rad * kRadToDeg;
      r.tau_a_N_m = u.tau_a_N_m;
      r.tau_e_N_m = u.tau_e_N_m;
      out.series.push_back(r);
    }
    if (k == total_steps) {
      s.los_drift_az_deg = d_az * kRadToDeg;
      s.los_drift_el_deg = d.el_rad * kRadToDeg;
      s.los_drift_total_deg = d.total_rad * kRadToDeg;
      break;
    }

    // 5. Plant from t_k to t_k+1 with the torque held.
    const plant::JointTorques torque{u.tau_a_N_m, u.tau_e_N_m};
    for (int i = 0; i < sc.plant_substeps; ++i) {
      state = plant::rk4_step(dyn, state, t + i * h, h, torque, base_at);
    }
    if (!std::isfinite(state.psi_m_rad) || !std::isfinite(state.theta_m_rad) ||
        !std::isfinite(state.psi_m_rate_rad_s) || !std::isfinite(state.theta_m_rate_rad_s)) {
      return std::unexpected(diverged(t + T, "the plant state"));
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(total_steps));
    }
  }

  const double n_steps = static_cast<double>(total_steps + 1);
  s.bias_error_rms_y_deg_h = bias_y.rms();
  s.bias_error_rms_z_deg_h = bias_z.rms();
  s.bias_convergence_y_s = bias_y.converged_s;
  s.bias_convergence_z_s = bias_z.converged_s;
  if (jitter_n > 0) {
    s.los_jitter_az_rms_urad = std::sqrt(jitter_sq_az / static_cast<double>(jitter_n)) * 1e6;
    s.los_jitter_el_rms_urad = std::sqrt(jitter_sq_el / static_cast<double>(jitter_n)) * 1e6;
  }
  s.los_jitter_rms_urad = std::hypot(s.los_jitter_az_rms_urad, s.los_jitter_el_rms_urad);
  for (std::size_t i = 0; i < tone_az.size(); ++i) {
    s.jitter_tone_az_urad[i] = tone_az[i].amplitude() * 1e6;
    s.jitter_tone_el_urad[i] = tone_el[i].amplitude() * 1e6;
    s.base_tone_az_urad[i] = base_tone_az[i].amplitude() * 1e6;
    s.base_tone_el_urad[i] = base_tone_el[i].amplitude() * 1e6;
  }
  s.torque_rms_a_N_m = std::sqrt(tau_sq_a / n_steps);
  s.torque_rms_e_N_m = std::sqrt(tau_sq_e / n_steps);
  s.sim_s = static_cast<double>(total_steps) * T;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace gimbal::loop
