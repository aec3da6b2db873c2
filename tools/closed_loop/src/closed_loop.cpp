#include "gimbal/closed_loop/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "gimbal/closed_loop/joint_rate_filter.hpp"
#include "gimbal/closed_loop/loop_steps.hpp"
#include "gimbal/closed_loop/truth_figures.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/plant/integrator.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::loop {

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
  TruthFigures figures(sc);
  double last_nis = 0.0;

  std::optional<sim::InsSample> latest_ins;
  std::optional<sim::InsSample> pending_ins;
  est::Vec3 increment = est::Vec3::Zero();
  const auto progress_every = std::max<std::uint64_t>(1, total_steps / 200);

  for (std::uint64_t k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const sim::MotionSample ms = motion.sample(t);
    const plant::BaseMotion base = sim::base_motion(ms);
    const plant::GimbalKinematics kin = dyn.kinematics(state, base);
    const est::JointAngles joints_true{ms.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};
    const est::JointAngles enc = encoders.measure(joints_true);

    // 1. The INS message received at t_k, if any (ALIGN on the first one).
    bool aligned_now = false;
    if (auto msg = ins.poll(t, motion)) {
      latest_ins = *msg;
      if (!ekf.initialized()) {
        if (ekf.initialize({msg->roll_rad, msg->pitch_rad, msg->yaw_rad, enc}) !=
            est::EkfStatus::kOk) {
          return std::unexpected(diverged(t, "the first attitude measurement"));
        }
        increment.setZero();
        aligned_now = true;
      } else {
        pending_ins = *msg;
      }
    }

    // 2. Estimator tick: propagate over [t_k - T_est, t_k), then fuse what arrived by t_k.
    if (k > 0 && k % static_cast<std::uint64_t>(steps_per_est) == 0 && ekf.initialized() &&
        !aligned_now) {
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

    // 3. DTG, eq. (4) with the latest INS p, q, and the raw increment for the estimator.
    const sim::DtgReading gyro = dtg.measure(kin.w_m_0_m_rad_s);
    const est::Vec3 w_ins = latest_ins ? latest_ins->w_b_0_b_rad_s : est::Vec3::Zero();
    const double p_m = est::roll_rate_from_kinematics(w_ins.x(), w_ins.y(), gyro.r_m_rad_s, enc);
    const est::Vec3 raw(p_m, gyro.q_m_rad_s, gyro.r_m_rad_s);
    increment += raw * T;

    // Truth figures at t_k.
    const Eigen::Matrix3d c_0_n = motion.C_0_n(t);
    const Eigen::Vector2d b_true = dtg.true_bias_rad_s();
    const TruthAt truth{t, c_0_n, ms, joints_true, b_true};
    figures.observe(truth, ekf);

    // 4. Stabilizer on the corrected rates.
    const est::Vec3 w_loop = sc.bias_estimation ? ekf.corrected_rate(raw, enc.theta_m_rad) : raw;
    const JointRateEstimate jr = joint_rates.step(enc.psi_m_rad, enc.theta_m_rad);
    const ctl::StabilizerOutput u = stabilizer.step(stabilizer_input(w_loop, enc, jr));
    if (u.status != ctl::StabilizerStatus::kOk) {
      return std::unexpected(diverged(t, "the stabilizer input"));
    }
    figures.add_torque(u.tau_a_N_m, u.tau_e_N_m, u.saturated_a || u.saturated_e);
    if (options.record_series && k % static_cast<std::uint64_t>(sc.output_decimation) == 0) {
      out.series.push_back(figures.record(truth, ekf, state, u.tau_a_N_m, u.tau_e_N_m, last_nis));
    }
    if (k == total_steps) {
      break;
    }

    // 5. Plant from t_k to t_k+1 with the torque held.
    const plant::JointTorques torque{u.tau_a_N_m, u.tau_e_N_m};
    if (!advance_plant(dyn, state, t, h, sc.plant_substeps, torque, base_at)) {
      return std::unexpected(diverged(t + T, "the plant state"));
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(total_steps));
    }
  }

  figures.finish(s, total_steps, T);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace gimbal::loop
