#include "gimbal/closed_loop/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <optional>
#include <vector>

#include "gimbal/closed_loop/loop_steps.hpp"
#include "gimbal/closed_loop/truth_figures.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"
#include "gimbal/plant/integrator.hpp"
#include "gimbal/scenario/firmware_inputs.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim::closed_loop {

static_assert(config::kMaxFusionHistorySteps == fw::kMaxHistorySteps,
              "the config's fusion.history_steps range must be the firmware's");

namespace {}  // namespace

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
  const sim::VehicleMotion motion(sc.motion, sc.motion_track, sc.earth_rate_enabled,
                                  sc.latitude_rad);
  const sim::plant::GimbalDynamics dyn(sim::true_plant(config));
  sim::DtgModel dtg(config.sensors.dtg, T, sc.seed);
  sim::InsModel ins(config.sensors.ins, sc.seed);
  sim::EncoderModel encoders(config.sensors.encoders, sc.seed);

  // Firmware side: the inner-loop step and the estimator step, as the firmware runs them.
  const std::uint64_t T_ns = sim::to_ns(T);
  auto loop = std::make_unique<fw::InnerLoopStep>();
  if (!loop->configure({.controller = config.controller,
                        .model = ctl::linearize_at_paper_point(config.plant),
                        .guidance = {},
                        .joint_rate_cutoff_hz = ctl::kJointRateCutoff_hz,
                        .sample_rate_hz = 1.0 / T})) {
    return std::unexpected("controller: configuration refused (rate, gains, limits or model)");
  }
  fw::FusionConfig fusion_config;
  fusion_config.latency_compensation = config.fusion.latency_compensation;
  fusion_config.history_steps = config.fusion.history_steps;
  fusion_config.step_period_ns = sim::to_ns(T * steps_per_est);
  auto estimator = std::make_unique<fw::EstimatorStep>();
  if (!estimator->configure({.ekf = config.estimator, .fusion = fusion_config})) {
    return std::unexpected("estimator: configuration refused");
  }
  if (options.warm_prior) {
    estimator->set_warm_prior(*options.warm_prior);
  }
  const est::AttitudeBiasEkf& ekf = estimator->ekf();

  sim::plant::GimbalState state{sc.initial_psi_m_rad, sc.initial_theta_m_rad,
                                sc.initial_psi_m_rate_rad_s, sc.initial_theta_m_rate_rad_s};
  sim::plant::DriveState drive_state{};
  auto base_at = [&motion](double t_s) { return sim::base_motion(motion.sample(t_s)); };

  // Figures.
  RunOutput out;
  RunSummary& s = out.summary;
  s.seed = sc.seed;
  s.bias_estimation = sc.bias_estimation;
  if (options.record_series) {
    out.series.reserve(series_capacity(total_steps, sc.output_decimation));
  }
  TruthFigures figures(sc);
  if (options.record_inner_truth) {
    figures.keep_inner_rates(sc);
  }
  double last_nis = 0.0;

  std::optional<sim::InsSample> latest_ins;
  // Attitudes received since the last estimator tick, fused (in arrival order) after its
  // propagation; more than one only when the INS is faster than the estimator.
  std::vector<fw::InsFix> pending_ins;
  pending_ins.reserve(8);
  const auto progress_every = std::max<std::uint64_t>(1, total_steps / 200);

  for (std::uint64_t k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const sim::MotionSample ms = motion.sample(t);
    const sim::plant::BaseMotion base = sim::base_motion(ms);
    const sim::plant::GimbalKinematics kin = dyn.kinematics(state, base);
    const est::JointAngles joints_true{ms.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};
    const est::JointAngles enc = encoders.measure(joints_true);

    // 1. The INS message received at t_k, if any (ALIGN on the first one).
    bool aligned_now = false;
    if (auto msg = ins.poll(t, motion)) {
      latest_ins = *msg;
      const fw::InsFix fix = sim::fix_of(*msg);
      if (!estimator->fusion().aligned()) {
        if (estimator->align_now(sim::to_ns(t), fix, enc) != est::EkfStatus::kOk) {
          return std::unexpected(diverged(t, "the first attitude measurement"));
        }
        aligned_now = true;
      } else {
        pending_ins.push_back(fix);
      }
    }

    // 2. Estimator tick: propagate over [t_k - T_est, t_k), then fuse what arrived by t_k,
    //    each message at its validity time (fusion.latency_compensation) or at t_k.
    if (k > 0 && k % static_cast<std::uint64_t>(steps_per_est) == 0 &&
        estimator->fusion().aligned() && !aligned_now) {
      const est::RateIncrement inc = estimator->take_increment(enc.theta_m_rad);
      const fw::EstimatorStepResult r =
          estimator->step(sim::to_ns(t), inc, {.encoders = enc}, pending_ins, nullptr);
      if (r.propagate_status != est::EkfStatus::kOk) {
        return std::unexpected(diverged(t, "the estimator's rate increment"));
      }
      s.updates_accepted += r.fused;
      s.updates_rejected += r.gated;
      if (r.fused + r.gated > 0) {
        last_nis = r.nis_last_decided;
      }
      pending_ins.clear();
      if (!ekf.C_n_m().allFinite() || !ekf.covariance().allFinite()) {
        return std::unexpected(diverged(t, "the estimator state"));
      }
    }

    // 3. DTG, and the inner-loop step: eq. (4) with the latest INS p, q, the raw increment,
    //    the bias correction, the joint rates, guidance (STABILIZE: zero inertial rate) and
    //    the stabilizer.
    const sim::DtgReading gyro = dtg.measure(kin.w_m_0_m_rad_s);
    const fw::InnerLoopInput in =
        sim::inner_input(T_ns, t, gyro, enc, latest_ins, sc.bias_estimation);
    const ctl::StabilizerOutput u = loop->step(in, *estimator).torque;

    // Truth figures at t_k.
    const Eigen::Matrix3d c_0_n = motion.C_0_n(t);
    const Eigen::Vector2d b_true = dtg.true_bias_rad_s();
    const TruthAt truth{t, c_0_n, ms, joints_true, b_true};
    figures.observe(truth, ekf);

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
    const sim::plant::JointTorques torque{u.tau_a_N_m, u.tau_e_N_m};
    if (!advance_plant(dyn, config.truth.drive, state, drive_state, t, h, sc.plant_substeps, torque,
                       base_at)) {
      return std::unexpected(diverged(t + T, "the plant state"));
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(total_steps));
    }
  }

  figures.finish(s, total_steps, T);
  s.warm_prior_rejected = estimator->fusion().counters().warm_prior_rejected;
  if (options.record_inner_truth) {
    out.inner_truth = figures.inner_rates();
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace gimbal::sim::closed_loop
