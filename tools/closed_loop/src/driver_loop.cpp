#include "gimbal/closed_loop/driver_loop.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <optional>

#include "gimbal/closed_loop/loop_steps.hpp"
#include "gimbal/closed_loop/truth_figures.hpp"
#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/plant/integrator.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"
#include "gimbal/platform/sim/sim_encoder_source.hpp"
#include "gimbal/platform/sim/sim_ins_node.hpp"
#include "gimbal/platform/sim/sim_torque_output.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::loop {

namespace {

namespace dtg = drivers::dtg;
namespace enc = drivers::encoder;
namespace can = drivers::can;
namespace psim = platform::sim;

constexpr std::size_t kMaxFramesPerDrain = 64;
constexpr std::size_t kCanRxQueue = 64;

std::optional<dtg::Odr> odr_for(std::uint64_t period_ns) {
  dtg::Odr o{};
  return dtg::odr_for_period_ns(period_ns, o) ? std::optional<dtg::Odr>(o) : std::nullopt;
}

double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

/// A reading in [-pi, pi) made continuous against the previous one.
struct Unwrapper {
  double last = 0.0;
  double step(double wrapped) {
    last += wrap_pi(wrapped - last);
    return last;
  }
};

std::uint64_t channel_faults(const enc::ChannelCounters& c) {
  return c.illegal_no_change + c.illegal_both_lines + c.glitches + c.index_rejected +
         c.index_mismatches + c.storms + c.faults;
}

}  // namespace

std::uint64_t DriverHealth::fault_count() const {
  std::uint64_t n = 0;
  n += dtg.bus_errors + dtg.all_zero_frames + dtg.all_one_frames + dtg.crc_errors +
       dtg.marker_errors + dtg.repeated_samples + dtg.not_ready + dtg.over_range +
       dtg.temperature_faults + dtg.self_test_failures + dtg.config_mismatches +
       dtg.skipped_samples + dtg.command_errors + dtg.init_failures + dtg.timeouts + dtg.resets;
  n += dtg_running_at_end ? 0U : 1U;
  n += dtg_device_errors + dtg_held_steps;
  n += encoder.source_overflows + encoder.read_errors + encoder.unknown_line_events +
       encoder.truncated_polls + encoder.reinitializations + encoder_invalid_steps;
  for (const enc::ChannelCounters& c : encoder_channel) {
    n += channel_faults(c);
  }
  n += can_rx.rejected() + can_rx.accepted_after_gap + can_rx.frames_lost;
  n += can_bus.tx_dropped + can_bus.rx_dropped + can_bus.error_frames + can_bus.bus_off_events;
  n += can_frames_dropped_on_wire;
  n += torque.rejected;
  return n;
}

std::expected<DriverRunOutput, std::string> run_closed_loop_through_drivers(
    const sim::SimConfig& config, const RunOptions& options, const DriverFaultPlan& faults) {
  if (auto ok = sim::validate_config(config); !ok) {
    return std::unexpected(ok.error());
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::ScenarioConfig& sc = config.scenario;
  const double T = sim::inner_period_s(sc);
  const int steps_per_est = sim::inner_steps_per_estimator_step(sc);
  const auto total_steps = static_cast<std::uint64_t>(std::llround(sc.duration_s / T));
  const double h = T / sc.plant_substeps;
  const auto T_ns = static_cast<std::uint64_t>(std::llround(T * 1e9));
  const std::optional<dtg::Odr> odr = odr_for(T_ns);
  if (!odr || std::abs(static_cast<double>(T_ns) * 1e-9 - T) > 1e-15) {
    return std::unexpected(fmt::format(
        "driver loop: inner rate {} Hz is not a DTG output data rate (500, 1000, 2000, 4000 Hz)",
        sc.inner_rate_hz));
  }
  const std::uint64_t epoch_ns = static_cast<std::uint64_t>(kBootSteps) * T_ns;
  auto clock_at = [&](std::uint64_t k) { return epoch_ns + k * T_ns; };

  // World and plant.
  const sim::VehicleMotion motion(sc.motion, sc.motion_track, sc.earth_rate_enabled,
                                  sc.latitude_rad);
  const plant::GimbalDynamics dyn(config.plant);
  plant::GimbalState state{sc.initial_psi_m_rad, sc.initial_theta_m_rad,
                           sc.initial_psi_m_rate_rad_s, sc.initial_theta_m_rate_rad_s};
  auto base_at = [&motion](double t_s) { return sim::base_motion(motion.sample(t_s)); };

  // Simulated devices.
  psim::SimClock clock(0);
  psim::SimDtgConfig dtg_dev_cfg;
  dtg_dev_cfg.odr = *odr;
  dtg_dev_cfg.errors = config.sensors.dtg;
  dtg_dev_cfg.errors.quantization_rad_s = 0.0;  // the frame's LSB quantizes
  dtg_dev_cfg.seed = sc.seed;
  psim::SimDtgDevice dtg_dev(dtg_dev_cfg);

  const sim::MotionSample ms0 = motion.sample(0.0);
  const std::array<double, 3> angles0 = {ms0.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};
  const double count_rad = 2.0 * std::numbers::pi / (4.0 * kEncoderLines);
  psim::SimEncoderConfig enc_src_cfg;
  enc::EncoderDriverConfig enc_cfg;
  for (std::size_t i = 0; i < enc::kEncoderCount; ++i) {
    // Start angle at the centre of cell 0; the driver's offset is that cell's lower boundary.
    const double cell0 = angles0[i] - 0.5 * count_rad;
    psim::SimEncoderChannel& ch = enc_src_cfg.channels[i];
    ch.has_index = false;
    ch.lines_per_rev = kEncoderLines;
    ch.direction = 1;
    ch.index_angle_rad = cell0;
    enc::EncoderConfig& e = enc_cfg.encoders[i];
    e.line_a = ch.line_a;
    e.line_b = ch.line_b;
    e.line_index = ch.line_index;
    e.has_index = false;
    e.lines_per_rev = kEncoderLines;
    e.direction = 1;
    e.offset_rad = cell0;
  }
  psim::SimEncoderSource enc_src(enc_src_cfg);

  sim::can::SimCanWire wire(clock);
  sim::can::SimCanNode ins_port(wire, kCanRxQueue);
  sim::can::SimCanNode gimbal_port(wire, kCanRxQueue);
  psim::SimInsNodeConfig ins_node_cfg;
  ins_node_cfg.scenario_epoch_ns = epoch_ns;
  psim::SimInsNode ins_node(ins_port, ins_node_cfg);
  sim::InsModel ins(config.sensors.ins, sc.seed);

  psim::SimTorqueOutput torque_out;

  // Firmware side: drivers, estimator, controller.
  dtg::DtgDriverConfig dtg_cfg;
  dtg_cfg.odr = *odr;
  dtg_cfg.filter = dtg::widest_filter_for(*odr);
  dtg::DtgDriver dtg_drv(dtg_dev, dtg_cfg);
  enc::EncoderDriver enc_drv(enc_src, enc_cfg);
  can::GimbalReceiver can_rx;
  can::InsSampleAssembler assembler;

  ctl::Stabilizer stabilizer;
  if (stabilizer.configure(config.controller, ctl::linearize_at_paper_point(config.plant)) !=
      ctl::StabilizerStatus::kOk) {
    return std::unexpected("controller: configuration refused (rate, gains, limits or model)");
  }
  if (!torque_out.set_limits(config.controller.tau_max_a_N_m, config.controller.tau_max_e_N_m)) {
    return std::unexpected("torque output: limits refused");
  }
  est::AttitudeBiasEkf ekf;
  if (ekf.configure(config.estimator) != est::EkfStatus::kOk) {
    return std::unexpected("estimator: configuration refused");
  }
  ctl::JointRateFilter joint_rates(ctl::kJointRateCutoff_hz, 1.0 / T);

  // Boot: bring the drivers up with the gimbal held at its initial state.
  const Eigen::Vector3d w0 = dyn.kinematics(state, sim::base_motion(ms0)).w_m_0_m_rad_s;
  enc_src.reset(clock.time_ns(), angles0);
  if (!enc_drv.init(clock.now_ns())) {
    return std::unexpected("encoder driver: init refused (config or lines)");
  }
  for (int j = 1; j <= kBootSteps; ++j) {
    clock.set_ns(static_cast<std::uint64_t>(j) * T_ns);
    dtg_dev.advance(T_ns, w0);
    enc_src.advance(clock.time_ns(), angles0);
    (void)dtg_drv.poll(clock.now_ns());
    (void)enc_drv.poll(clock.now_ns());
  }
  if (!dtg_drv.running()) {
    return std::unexpected(fmt::format("DTG driver not running after boot (state {})",
                                       dtg::to_string(dtg_drv.state())));
  }
  if (!torque_out.enable(true)) {
    return std::unexpected("torque output: enable refused");
  }

  // Figures (as run_closed_loop).
  DriverRunOutput result;
  RunOutput& out = result.run;
  DriverHealth& health = result.health;
  RunSummary& s = out.summary;
  s.seed = sc.seed;
  s.bias_estimation = sc.bias_estimation;
  if (options.record_series) {
    out.series.reserve(series_capacity(total_steps, sc.output_decimation));
  }
  TruthFigures figures(sc);
  double last_nis = 0.0;

  // Firmware state.
  // Plain values with flags (std::optional of this struct trips GCC 12's maybe-uninitialized).
  can::InsSample latest_ins{};
  bool have_latest_ins = false;
  can::InsSample pending_ins{};
  bool have_pending_ins = false;
  est::Vec3 increment = est::Vec3::Zero();
  std::array<Unwrapper, 3> unwrap{Unwrapper{angles0[0]}, Unwrapper{angles0[1]},
                                  Unwrapper{angles0[2]}};
  est::JointAngles enc_angles{angles0[0], angles0[1], angles0[2]};
  double held_q = 0.0;
  double held_r = 0.0;
  Eigen::Vector3d w_prev = w0;
  DueTimes crc_faults(faults.dtg_crc_error_s);
  DueTimes drop_faults(faults.ins_frame_drop_s);
  const auto progress_every = std::max<std::uint64_t>(1, total_steps / 200);

  for (std::uint64_t k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const sim::MotionSample ms = motion.sample(t);
    const plant::BaseMotion base = sim::base_motion(ms);
    const plant::GimbalKinematics kin = dyn.kinematics(state, base);
    const est::JointAngles joints_true{ms.psi_t.angle_rad, state.psi_m_rad, state.theta_m_rad};

    // Devices: physics up to t_k, faults, the INS on the bus.
    clock.set_ns(clock_at(k));
    for (int i = crc_faults.count(t); i > 0; --i) {
      dtg_dev.inject(psim::SimDtgInjection::kCorruptCrc, 1);
    }
    for (int i = drop_faults.count(t); i > 0; --i) {
      if (!wire.add_fault({.kind = sim::can::FaultKind::kDrop,
                           .id = can::InsAttitude1::kId,
                           .id_mask = 0x7FF,
                           .count = 1})) {
        return std::unexpected("CAN wire: too many fault rules");
      }
    }
    dtg_dev.advance(T_ns, 0.5 * (w_prev + kin.w_m_0_m_rad_s));
    w_prev = kin.w_m_0_m_rad_s;
    const std::array<double, 3> angles = {joints_true.psi_t_rad, joints_true.psi_m_rad,
                                          joints_true.theta_m_rad};
    enc_src.advance(clock.time_ns(), angles);
    if (auto msg = ins.poll(t, motion)) {
      (void)ins_node.send(*msg);  // refusals are counted by the node and the bus
      ++health.ins_samples_sent;
    }

    // Firmware: read the drivers.
    const dtg::DtgSample gyro = dtg_drv.poll(clock.now_ns());
    if (gyro.valid) {
      held_q = gyro.rate_y_rad_s;
      held_r = gyro.rate_z_rad_s;
    } else {
      ++health.dtg_held_steps;
    }
    if (enc_drv.poll(clock.now_ns())) {
      const enc::EncoderReading& rt = enc_drv.reading(enc::Joint::kBase);
      const enc::EncoderReading& ra = enc_drv.reading(enc::Joint::kAzimuth);
      const enc::EncoderReading& re = enc_drv.reading(enc::Joint::kElevation);
      if (rt.valid && ra.valid && re.valid) {
        enc_angles = {unwrap[0].step(rt.angle_rad), unwrap[1].step(ra.angle_rad),
                      unwrap[2].step(re.angle_rad)};
      } else {
        ++health.encoder_invalid_steps;
      }
    } else {
      ++health.encoder_invalid_steps;
    }
    (void)can::drain(gimbal_port, can_rx, kMaxFramesPerDrain);
    can::InsSample fresh;
    if (assembler.poll(can_rx, fresh)) {
      ++health.ins_samples_assembled;
      latest_ins = fresh;
      have_latest_ins = true;
      if (have_pending_ins) {
        ++health.ins_samples_superseded;
      }
      pending_ins = fresh;
      have_pending_ins = true;
    }
    const est::JointAngles& e = enc_angles;

    // Eq. (4) and the raw increment for the estimator.
    const est::Vec3 w_ins = have_latest_ins ? est::Vec3(latest_ins.p_rad_s, latest_ins.q_rad_s, 0.0)
                                            : est::Vec3::Zero();
    const double p_m = est::roll_rate_from_kinematics(w_ins.x(), w_ins.y(), held_r, e);
    const est::Vec3 raw(p_m, held_q, held_r);
    increment += raw * T;

    // Estimator: align on the first INS sample, then propagate and fuse at every tick.
    if (!ekf.initialized()) {
      if (have_pending_ins) {
        if (ekf.initialize({pending_ins.roll_rad, pending_ins.pitch_rad, pending_ins.heading_rad,
                            e}) != est::EkfStatus::kOk) {
          return std::unexpected(diverged(t, "the first attitude measurement"));
        }
        ++health.ins_samples_fused;
        have_pending_ins = false;
        increment.setZero();
      }
    } else if (k % static_cast<std::uint64_t>(steps_per_est) == 0) {
      if (ekf.propagate({increment, T * steps_per_est, e.theta_m_rad}) != est::EkfStatus::kOk) {
        return std::unexpected(diverged(t, "the estimator's rate increment"));
      }
      increment.setZero();
      if (have_pending_ins) {
        const est::UpdateResult r =
            ekf.update({pending_ins.roll_rad, pending_ins.pitch_rad, pending_ins.heading_rad, e});
        (r.accepted ? s.updates_accepted : s.updates_rejected) += 1;
        ++health.ins_samples_fused;
        last_nis = r.nis;
        have_pending_ins = false;
      }
      if (!ekf.C_n_m().allFinite() || !ekf.covariance().allFinite()) {
        return std::unexpected(diverged(t, "the estimator state"));
      }
    }

    // Truth figures at t_k (the same TruthFigures as run_closed_loop).
    const Eigen::Matrix3d c_0_n = motion.C_0_n(t);
    const Eigen::Vector2d b_true = dtg_dev.model().true_bias_rad_s();
    const TruthAt truth{t, c_0_n, ms, joints_true, b_true};
    figures.observe(truth, ekf);

    // Stabilizer on the corrected rates; torques through the amplifiers.
    const est::Vec3 w_loop = sc.bias_estimation ? ekf.corrected_rate(raw, e.theta_m_rad) : raw;
    const ctl::JointRateEstimate jr = joint_rates.step(e.psi_m_rad, e.theta_m_rad);
    const ctl::StabilizerOutput u = stabilizer.step(stabilizer_input(w_loop, e, jr));
    if (u.status != ctl::StabilizerStatus::kOk) {
      return std::unexpected(diverged(t, "the stabilizer input"));
    }
    if (!torque_out.command({u.tau_a_N_m, u.tau_e_N_m})) {
      (void)torque_out.enable(true);  // a failed write disables the amplifiers: re-arm
    }
    const hal::TorqueCommand applied = torque_out.applied();
    figures.add_torque(applied.tau_a_N_m, applied.tau_e_N_m, u.saturated_a || u.saturated_e);

    if (options.record_series && k % static_cast<std::uint64_t>(sc.output_decimation) == 0) {
      out.series.push_back(
          figures.record(truth, ekf, state, applied.tau_a_N_m, applied.tau_e_N_m, last_nis));
    }
    if (k == total_steps) {
      break;
    }

    // Plant from t_k to t_k+1 with the applied torque held.
    const plant::JointTorques torque{applied.tau_a_N_m, applied.tau_e_N_m};
    if (!advance_plant(dyn, state, t, h, sc.plant_substeps, torque, base_at)) {
      return std::unexpected(diverged(t + T, "the plant state"));
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(total_steps));
    }
  }

  figures.finish(s, total_steps, T);

  health.dtg = dtg_drv.health();
  health.dtg_running_at_end = dtg_drv.running();
  health.dtg_device_errors = dtg_dev.errors().size();
  health.encoder = enc_drv.counters();
  for (std::size_t i = 0; i < enc::kEncoderCount; ++i) {
    health.encoder_channel[i] = enc_drv.counters(static_cast<enc::Joint>(i));
  }
  health.can_rx = can_rx.counters();
  health.can_bus = gimbal_port.counters();
  health.can_frames_dropped_on_wire = wire.counters().dropped;
  health.torque = torque_out.counters();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace gimbal::loop
