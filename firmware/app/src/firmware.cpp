#include "gimbal/firmware/app/firmware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/estimator/rotation.hpp"

namespace gimbal::fw {

namespace can = drivers::can;
namespace dtg = drivers::dtg;
namespace enc = drivers::encoder;

namespace {

constexpr double kSPerNs = 1e-9;

double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::uint32_t low_byte(std::uint64_t n) { return static_cast<std::uint32_t>(n & 0xFFU); }

GuidanceMode guidance_mode(Mode m, bool hold) {
  switch (m) {
    case Mode::kSlew:
      return GuidanceMode::kSlew;
    case Mode::kCage:
      return GuidanceMode::kCage;
    case Mode::kStabilize:
      return hold ? GuidanceMode::kHold : GuidanceMode::kStabilize;
    default:
      return GuidanceMode::kStabilize;
  }
}

}  // namespace

const char* to_string(StartError e) {
  switch (e) {
    case StartError::kBadConfig:
      return "the config was refused";
    case StartError::kEncoderInit:
      return "the encoder driver refused its config or its lines";
    case StartError::kStabilizer:
      return "the stabilizer refused its config or the gimbal model";
    case StartError::kEstimator:
      return "the estimator refused its config";
    case StartError::kGuidance:
      return "guidance refused its config";
    case StartError::kHealth:
      return "the health monitor refused its config";
    case StartError::kScheduler:
      return "the scheduler refused the rates";
    case StartError::kTorqueLimits:
      return "the amplifiers refused the torque limits";
    case StartError::kCanFilters:
      return "the CAN bus refused the receive filters";
  }
  return "unknown start error";
}

Firmware::Firmware(const FirmwareDevices& devices) : dev_(devices) {}

std::expected<void, StartError> Firmware::start(const FirmwareConfig& config,
                                                std::uint64_t min_period_ns) {
  started_ = false;
  if (auto ok = validate(config, min_period_ns); !ok) {
    problem_ = ok.error();
    return std::unexpected(StartError::kBadConfig);
  }
  config_ = config;
  inner_period_ns_ = kNsPerS / config_.rates.inner_hz;
  estimator_period_ns_ = kNsPerS / config_.rates.estimator_hz;
  dtg_divider_ = dtg_poll_divider(config_);
  const std::uint64_t now_ns = dev_.clock.now_ns();

  receiver_ = can::GimbalReceiver(config_.can_rx);
  // Hardware filters: the INS frames (0x100-0x103) and the commands (0x120-0x121).
  const std::array<hal::CanFilter, 2> filters = {hal::CanFilter{0x100, 0x7FC, false},
                                                 hal::CanFilter{0x120, 0x7FE, false}};
  if (!dev_.can.set_filters(filters)) {
    return std::unexpected(StartError::kCanFilters);
  }

  dtg_.emplace(dev_.dtg_spi, config_.dtg);
  encoders_.emplace(dev_.encoder_edges, config_.encoders);
  if (!encoders_->init(now_ns)) {
    return std::unexpected(StartError::kEncoderInit);
  }
  if (stabilizer_.configure(config_.controller, ctl::linearize_at_paper_point(config_.model)) !=
      ctl::StabilizerStatus::kOk) {
    return std::unexpected(StartError::kStabilizer);
  }
  if (!dev_.torque.set_limits(config_.controller.tau_max_a_N_m, config_.controller.tau_max_e_N_m)) {
    return std::unexpected(StartError::kTorqueLimits);
  }
  (void)dev_.torque.enable(false);
  if (!estimator_.configure(config_.estimator, config_.fusion)) {
    return std::unexpected(StartError::kEstimator);
  }
  if (guidance_.configure(config_.guidance) != GuidanceStatus::kOk) {
    return std::unexpected(StartError::kGuidance);
  }
  if (!health_.configure(config_.health)) {
    return std::unexpected(StartError::kHealth);
  }
  joint_rate_filter_.emplace(config_.joint_rate_cutoff_hz,
                             static_cast<double>(config_.rates.inner_hz));
  turret_rate_filter_.emplace(config_.joint_rate_cutoff_hz,
                              static_cast<double>(config_.rates.inner_hz));
  modes_.reset(now_ns);

  SchedulerConfig sc;
  sc.base_period_ns = inner_period_ns_;
  sc.policy = config_.overrun_policy;
  sc.fatal_consecutive_overruns = config_.fatal_consecutive_overruns;
  sc.fatal_lateness_ns = config_.fatal_tick_lateness_ns;
  scheduler_ = Scheduler{};
  if (!scheduler_.configure(sc, min_period_ns)) {
    return std::unexpected(StartError::kScheduler);
  }
  const std::uint32_t inner = config_.rates.inner_hz;
  const std::array<TaskSpec, 4> specs = {
      TaskSpec{"inner", 1, 0}, TaskSpec{"estimator", inner / config_.rates.estimator_hz, 0},
      TaskSpec{"telemetry", inner / config_.rates.telemetry_hz, 0},
      TaskSpec{"health", inner / config_.rates.health_hz, 0}};
  std::array<Task*, 4> tasks = {&inner_runner_, &estimator_runner_, &telemetry_runner_,
                                &health_runner_};
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!scheduler_.add_task(*tasks[i], specs[i])) {
      return std::unexpected(StartError::kScheduler);
    }
  }
  scheduler_.start(now_ns + inner_period_ns_);

  inner_ = InnerState{};
  have_encoders_ = false;
  drivers_up_ = false;
  held_q_rad_s_ = held_r_rad_s_ = 0.0;
  increment_rad_.setZero();
  step_dt_s_ = step_missed_var_rad2_ = 0.0;
  step_ticks_ = step_ticks_no_ins_rates_ = 0;
  have_inner_index_ = false;
  dtg_dtheta_q_rad_ = dtg_dtheta_r_rad_ = 0.0;
  have_ins_ = false;
  have_ins_r_ = false;
  ins_queue_size_ = 0;
  align_requested_ = true;
  counters_ = FirmwareCounters{};
  start_ns_ = now_ns;
  started_ = true;
  return {};
}

// ---------------------------------------------------------------------------------------------
// Inner task.

void Firmware::inner_task(const TickInfo& tick) {
  if (!started_) {
    return;
  }
  ++counters_.inner_runs;
  const std::uint64_t now_ns = dev_.clock.now_ns();
  read_can();
  handle_commands(now_ns);
  read_dtg(tick, now_ns);
  read_encoders(now_ns);
  drivers_up_ = drivers_up_ || mode_conditions().drivers_ready;
  // The time this tick stands for: one period, or more when the scheduler skipped missed
  // deadlines (its tick index stays on the time grid), so that the increments integrate the
  // held rates over the time that really passed.
  const std::uint64_t periods =
      have_inner_index_ && tick.index > last_inner_index_ ? tick.index - last_inner_index_ : 1U;
  last_inner_index_ = tick.index;
  have_inner_index_ = true;
  if (periods > 1U) {
    const double tau_s = static_cast<double>((periods - 1U) * inner_period_ns_) * kSPerNs;
    const double err_rad = std::min(config_.missed_tick_accel_rad_s2 * tau_s * tau_s,
                                    config_.missed_tick_max_error_rad);
    step_missed_var_rad2_ += err_rad * err_rad;
  }
  run_loop(now_ns, static_cast<double>(periods * inner_period_ns_) * kSPerNs);

  health_.on_inner({.now_ns = now_ns,
                    .dtg_valid = inner_.dtg_valid,
                    .dtg_consecutive_invalid = inner_.dtg_consecutive_invalid,
                    .encoders_valid = inner_.encoders_valid,
                    .torque_sat_az = inner_.saturated_a,
                    .torque_sat_el = inner_.saturated_e,
                    .drivers_ready = drivers_up_,
                    .encoders_referenced = inner_.encoders_referenced,
                    .encoder_uncertainty_rad = inner_.encoder_uncertainty_rad,
                    .loop_stalled = scheduler_.stalled()});
  modes_.step(mode_conditions(), now_ns);
  apply_mode_outputs();
}

void Firmware::read_can() {
  const std::size_t n = can::drain(dev_.can, receiver_, config_.can_rx_budget_per_tick);
  counters_.can_frames_read += n;
  if (n == config_.can_rx_budget_per_tick) {
    ++counters_.can_budget_exhausted;
  }
  can::InsSample s;
  if (assembler_.poll(receiver_, s)) {
    ++counters_.ins_samples;
    latest_ins_ = s;
    have_ins_ = true;
    ins_last_rx_ns_ = s.rx_time_us * 1000U;
    if (!ins_usable(s)) {
      ++counters_.ins_unusable;
    } else if (ins_queue_size_ < kInsQueue) {
      ins_queue_[ins_queue_size_++] = s;
    } else {
      // Keep the newest: drop the oldest.
      for (std::size_t i = 1; i < kInsQueue; ++i) {
        ins_queue_[i - 1] = ins_queue_[i];
      }
      ins_queue_[kInsQueue - 1] = s;
      ++counters_.ins_queue_overflows;
    }
  }
  // INS_Rates2 is the sample's last frame: it may come a tick after the sample was published.
  if (have_ins_ && !latest_ins_.r_valid) {
    (void)can::InsSampleAssembler::complete_r(receiver_, latest_ins_);
  }
  if (have_ins_ && latest_ins_.r_valid) {
    ins_r_rad_s_ = latest_ins_.r_rad_s;
    ins_r_rx_ns_ = latest_ins_.rx_time_us * 1000U;
    have_ins_r_ = true;
  }
}

void Firmware::handle_commands(std::uint64_t now_ns) {
  // Frames the CAN checks refused (CRC, counter, range): answered, never acted on.
  const can::RxCounters& cm = receiver_.counters_of<can::CmdMode>();
  const can::RxCounters& cc = receiver_.counters_of<can::CmdCage>();
  const std::uint32_t range = cm.out_of_range + cc.out_of_range;
  const std::uint32_t rejected = cm.rejected() + cc.rejected();
  if (rejected != cmd_can_rejects_seen_) {
    counters_.commands_rejected += rejected - cmd_can_rejects_seen_;
    last_cmd_result_ = range != cmd_can_range_seen_ ? can::CmdResult::kRejectedRange
                                                    : can::CmdResult::kRejectedE2e;
    cmd_can_rejects_seen_ = rejected;
    cmd_can_range_seen_ = range;
  }
  const auto& mode_cmd = receiver_.latest<can::CmdMode>();
  if (mode_cmd.updates != cmd_mode_updates_) {
    cmd_mode_updates_ = mode_cmd.updates;
    if (modes_.mode() == Mode::kSafe &&
        mode_cmd.value.mode_req == static_cast<std::uint32_t>(Mode::kAlign)) {
      health_.acknowledge_fatal();  // leaving SAFE: accepted only if the cause is gone
    }
    last_cmd_result_ = modes_.command(mode_cmd.value, mode_conditions(), now_ns);
    (last_cmd_result_ == can::CmdResult::kAccepted ? counters_.commands_accepted
                                                   : counters_.commands_rejected) += 1;
  }
  const auto& cage_cmd = receiver_.latest<can::CmdCage>();
  if (cage_cmd.updates != cmd_cage_updates_) {
    cmd_cage_updates_ = cage_cmd.updates;
    last_cmd_result_ = modes_.cage_command(cage_cmd.value);
    (last_cmd_result_ == can::CmdResult::kAccepted ? counters_.commands_accepted
                                                   : counters_.commands_rejected) += 1;
  }
}

void Firmware::read_dtg(const TickInfo& tick, std::uint64_t now_ns) {
  if (!dtg_ || tick.index % dtg_divider_ != 0) {
    return;  // between two DTG samples: the last rate holds (no driver before start())
  }
  const dtg::DtgSample s = dtg_->poll(now_ns);
  inner_.dtg_valid = s.valid;
  if (s.valid) {
    held_q_rad_s_ = s.rate_y_rad_s;
    held_r_rad_s_ = s.rate_z_rad_s;
    inner_.dtg_consecutive_invalid = 0;
  } else {
    ++counters_.dtg_held_ticks;
    if (drivers_up_) {
      // Once the drivers have run since the last (re)start, a DTG read without a valid sample
      // counts, also while the driver resets itself: the loop is without its rate sensor.
      ++inner_.dtg_consecutive_invalid;
    }
  }
}

void Firmware::read_encoders(std::uint64_t now_ns) {
  if (!encoders_ || !joint_rate_filter_ || !turret_rate_filter_) {
    return;  // built by start()
  }
  bool valid = false;
  if (encoders_->poll(now_ns)) {
    const enc::EncoderReading& rt = encoders_->reading(enc::Joint::kBase);
    const enc::EncoderReading& ra = encoders_->reading(enc::Joint::kAzimuth);
    const enc::EncoderReading& re = encoders_->reading(enc::Joint::kElevation);
    valid = rt.valid && ra.valid && re.valid;
    bool referenced = true;
    double uncertainty_rad = 0.0;
    for (std::size_t i = 0; i < enc::kEncoderCount; ++i) {
      const enc::EncoderReading& r = encoders_->reading(static_cast<enc::Joint>(i));
      referenced = referenced && r.referenced;
      const double count_rad = 2.0 * std::numbers::pi /
                               static_cast<double>(config_.encoders.encoders[i].counts_per_rev());
      uncertainty_rad =
          std::max(uncertainty_rad, r.uncertainty_counts == enc::kCountLost
                                        ? std::numeric_limits<double>::infinity()
                                        : static_cast<double>(r.uncertainty_counts) * count_rad);
    }
    inner_.encoders_referenced = referenced;
    inner_.encoder_uncertainty_rad = uncertainty_rad;
    if (!referenced) {
      // The joint angles may be off from this tick on: a fusion would pull the attitude by the
      // error. The firmware stops saying aligned now, and the estimator step re-aligns only once
      // the counts are referenced again (an index); it never fuses on them.
      align_requested_ = true;
    }
    if (valid) {
      const std::array<double, 3> wrapped = {rt.angle_rad, ra.angle_rad, re.angle_rad};
      std::array<double, 3> cont{};
      const std::array<double, 3> prev = {inner_.encoders.psi_t_rad, inner_.encoders.psi_m_rad,
                                          inner_.encoders.theta_m_rad};
      for (std::size_t i = 0; i < 3; ++i) {
        cont[i] = have_encoders_ ? prev[i] + wrap_pi(wrapped[i] - last_wrapped_[i]) : wrapped[i];
      }
      last_wrapped_ = wrapped;
      have_encoders_ = true;
      inner_.encoders = {cont[0], cont[1], cont[2]};
    }
  }
  inner_.encoders_valid = valid;
  if (valid) {
    inner_.encoder_consecutive_invalid = 0;
  } else {
    ++counters_.encoder_held_ticks;
    ++inner_.encoder_consecutive_invalid;
  }
  inner_.joint_rates =
      joint_rate_filter_->step(inner_.encoders.psi_m_rad, inner_.encoders.theta_m_rad);
  inner_.psi_t_rate_rad_s = turret_rate_filter_->step(inner_.encoders.psi_t_rad, 0.0).psi_m_rad_s;
}

bool Firmware::ins_usable(const can::InsSample& s) const {
  return s.attitude_valid && s.heading_valid && s.time_synced;
}

bool Firmware::ins_within_timeout(std::uint64_t rx_ns, std::uint64_t now_ns) const {
  return now_ns >= rx_ns && now_ns - rx_ns <= config_.health.ins_timeout_ns;
}

bool Firmware::ins_fresh(std::uint64_t now_ns) const {
  return have_ins_ && ins_within_timeout(ins_last_rx_ns_, now_ns);
}

void Firmware::run_loop(std::uint64_t now_ns, double dt_s) {
  const est::JointAngles& e = inner_.encoders;

  // Eq. (4): the roll rate of m from the INS p, q (while fresh and valid), the encoders and r_m.
  const bool ins_rates = ins_fresh(now_ns) && latest_ins_.rates_valid;
  const double p_ins = ins_rates ? latest_ins_.p_rad_s : 0.0;
  const double q_ins = ins_rates ? latest_ins_.q_rad_s : 0.0;
  const double p_m = est::roll_rate_from_kinematics(p_ins, q_ins, held_r_rad_s_, e);
  const est::Vec3 raw(p_m, held_q_rad_s_, held_r_rad_s_);
  inner_.raw_w_m_0_m_rad_s = raw;
  increment_rad_ += raw * dt_s;
  step_dt_s_ += dt_s;
  ++step_ticks_;
  step_ticks_no_ins_rates_ += ins_rates ? 0U : 1U;
  dtg_dtheta_q_rad_ += held_q_rad_s_ * dt_s;
  dtg_dtheta_r_rad_ += held_r_rad_s_ * dt_s;

  const ModeOutputs out = modes_.outputs();
  const est::AttitudeBiasEkf& ekf = estimator_.ekf();
  const bool aligned = estimator_.aligned();
  const est::Vec3 w_loop = (config_.bias_correction && out.bias_correction && aligned)
                               ? ekf.corrected_rate(raw, e.theta_m_rad)
                               : raw;
  inner_.loop_w_m_0_m_rad_s = w_loop;

  if (!out.torque_enabled) {
    if (dev_.torque.enabled()) {
      (void)dev_.torque.enable(false);
    }
    stabilizer_.reset();
    guidance_.reset();
    inner_.setpoint = RateSetpoint{};
    inner_.torque = hal::TorqueCommand{};
    inner_.saturated_a = inner_.saturated_e = false;
    return;
  }

  GuidanceInput gi;
  gi.mode = guidance_mode(modes_.mode(), out.hold_active);
  gi.earth_fixed = out.earth_fixed;
  gi.dt_s = dt_s;
  gi.time_s = static_cast<double>(now_ns - start_ns_) * kSPerNs;
  gi.attitude_valid = aligned;
  gi.C_n_m_hat = ekf.C_n_m();
  gi.joints = e;
  gi.psi_t_rate_rad_s = inner_.psi_t_rate_rad_s;
  gi.ins_rates_valid = ins_rates;
  // r: the newest INS_Rates2 within the INS timeout (the sample before, until this one's
  // arrives); zero without one, as p and q without INS rates.
  const bool r_fresh = have_ins_r_ && ins_within_timeout(ins_r_rx_ns_, now_ns);
  gi.w_b_0_b_rad_s = est::Vec3(p_ins, q_ins, ins_rates && r_fresh ? ins_r_rad_s_ : 0.0);
  gi.ins_attitude_valid = ins_fresh(now_ns) && ins_usable(latest_ins_);
  if (gi.ins_attitude_valid) {
    gi.C_n_b =
        est::C_n_b_from_euler(latest_ins_.roll_rad, latest_ins_.pitch_rad, latest_ins_.heading_rad);
  }
  gi.slew_q_rad_s = modes_.slew_q_rad_s();
  gi.slew_r_rad_s = modes_.slew_r_rad_s();
  gi.cage_psi_m_rad = modes_.cage_psi_m_rad();
  gi.cage_theta_m_rad = modes_.cage_theta_m_rad();
  inner_.setpoint = guidance_.step(gi);

  ctl::StabilizerInput in;
  in.q_m_rad_s = w_loop.y();
  in.r_m_rad_s = w_loop.z();
  in.q_md_rad_s = inner_.setpoint.q_md_rad_s;
  in.r_md_rad_s = inner_.setpoint.r_md_rad_s;
  in.psi_m_rad = e.psi_m_rad;
  in.theta_m_rad = e.theta_m_rad;
  in.psi_m_rate_rad_s = inner_.joint_rates.psi_m_rad_s;
  in.theta_m_rate_rad_s = inner_.joint_rates.theta_m_rad_s;
  const ctl::StabilizerOutput u = stabilizer_.step(in);
  if (u.status != ctl::StabilizerStatus::kOk) {
    ++counters_.stabilizer_bad_input;  // zero torque, integrators held
  }
  if (!dev_.torque.enabled() && !dev_.torque.enable(true)) {
    ++counters_.torque_failures;
  }
  if (!dev_.torque.command({u.tau_a_N_m, u.tau_e_N_m})) {
    ++counters_.torque_failures;  // a failed write disables the amplifiers; re-armed next tick
  }
  inner_.torque = dev_.torque.commanded();
  inner_.saturated_a = u.saturated_a;
  inner_.saturated_e = u.saturated_e;
}

ModeConditions Firmware::mode_conditions() const {
  ModeConditions c;
  c.drivers_ready =
      dtg_ && dtg_->running() && encoders_ && encoders_->initialized() && have_encoders_;
  c.ins_healthy = have_ins_ && !health_.reactions().estimator_coast;  // live, not the held flag
  c.encoders_healthy = inner_.encoders_valid && inner_.encoders_referenced;
  c.estimator_aligned = estimator_.aligned() && !align_requested_;
  c.fatal_fault = health_.reactions().fatal;
  return c;
}

void Firmware::apply_mode_outputs() {
  const ModeOutputs out = modes_.outputs();
  if (out.request_align) {
    align_requested_ = true;
  }
  if (out.request_bias_reset) {
    estimator_.reset_bias();
    ++counters_.bias_resets;
  }
  if (out.request_driver_restart) {
    restart_drivers();
  }
}

void Firmware::restart_drivers() {
  // The DTG starts again from reset. The encoder driver is never rebuilt after start(): it
  // re-initializes itself after read errors, and a new one would count from the power-on
  // offset, wherever the joints are now (incremental encoders; without an index nothing would
  // ever correct it). Its counts, and their uncertainty, go on.
  dtg_.emplace(dev_.dtg_spi, config_.dtg);
  drivers_up_ = false;
  inner_.dtg_consecutive_invalid = 0;
  inner_.encoder_consecutive_invalid = 0;
  health_.acknowledge_fatal();
  align_requested_ = true;
  ++counters_.driver_restarts;
}

// ---------------------------------------------------------------------------------------------
// Estimator task.

void Firmware::estimator_task(const TickInfo& tick) {
  if (!started_) {
    return;
  }
  ++counters_.estimator_runs;
  // The step stands for the samples of this tick: its deadline (the clock's now in lock-step;
  // on the board, the DTG sample that paced the tick).
  const std::uint64_t now_ns = tick.deadline_ns;
  const double dt_s = step_dt_s_;  // what the inner ticks integrated since the last step
  const bool coast = health_.reactions().estimator_coast;
  bool fused = false;
  std::uint64_t fused_validity_ns = 0;
  std::uint64_t fused_rx_ns = 0;

  if (align_requested_ || !estimator_.aligned()) {
    // ALIGN: the newest usable sample and the encoders of now.
    if (ins_queue_size_ > 0 && inner_.encoders_valid && inner_.encoders_referenced && !coast) {
      const can::InsSample& s = ins_queue_[ins_queue_size_ - 1];
      if (estimator_.align(now_ns, {s.roll_rad, s.pitch_rad, s.heading_rad}, inner_.encoders) ==
          est::EkfStatus::kOk) {
        align_requested_ = false;
        ++counters_.aligns;
        fused = true;
        fused_validity_ns = s.validity_time_us * 1000U;
        fused_rx_ns = s.rx_time_us * 1000U;
      }
    }
    ins_queue_size_ = 0;
  } else {
    est::RateIncrement inc{increment_rad_, dt_s, inner_.encoders.theta_m_rad};
    if (step_ticks_no_ins_rates_ > 0 && step_ticks_ > 0) {
      inc.extra_rate_psd_rad2_s.x() = config_.ins_outage_roll_rate_psd_rad2_s *
                                      static_cast<double>(step_ticks_no_ins_rates_) /
                                      static_cast<double>(step_ticks_);
    }
    if (step_missed_var_rad2_ > 0.0 && dt_s > 0.0) {
      inc.extra_rate_psd_rad2_s.array() += step_missed_var_rad2_ / dt_s;  // variance = psd dt
    }
    if (estimator_.propagate(now_ns, inc, inner_.encoders) != est::EkfStatus::kOk) {
      align_requested_ = true;  // a non-finite increment: start again from the INS
    }
    for (std::size_t i = 0; i < ins_queue_size_ && !coast; ++i) {
      const can::InsSample& s = ins_queue_[i];
      const FuseOutcome r =
          estimator_.fuse(s.validity_time_us * 1000U, {s.roll_rad, s.pitch_rad, s.heading_rad});
      const bool ok = r.verdict == FuseVerdict::kFused;
      fused = fused || ok;
      fused_validity_ns = s.validity_time_us * 1000U;
      fused_rx_ns = s.rx_time_us * 1000U;
      last_nis_ = r.update.nis;
      const est::AttitudeBiasEkf& ekf = estimator_.ekf();
      health_.on_estimator({.now_ns = now_ns,
                            .fused = ok,
                            .gated = r.verdict == FuseVerdict::kGated,
                            .nis = r.update.nis,
                            .covariance_healthy = ekf.covariance_healthy(),
                            .attitude_sigma_rad = ekf.attitude_sigma_rad()});
      if (health_.reactions().estimator_realign) {
        align_requested_ = true;  // a one-shot of this on_estimator() call
        break;
      }
    }
    ins_queue_size_ = 0;
  }
  increment_rad_.setZero();
  step_dt_s_ = 0.0;
  step_missed_var_rad2_ = 0.0;
  step_ticks_ = 0;
  step_ticks_no_ins_rates_ = 0;
  if (config_.publish_estimator_inputs) {
    publish_estimator_inputs(now_ns, dt_s, fused, fused_validity_ns, fused_rx_ns);
  }
  dtg_dtheta_q_rad_ = dtg_dtheta_r_rad_ = 0.0;
  ++estimator_step_;
}

template <class Msg>
void Firmware::send(const Msg& m) {
  if (dev_.can.send(can::to_hal(transmitter_.template encode_next<Msg>(m)))) {
    ++counters_.tx_frames;
  } else {
    ++counters_.tx_failures;
  }
}

void Firmware::publish_estimator_inputs(std::uint64_t step_ns, double step_dt_s, bool fused,
                                        std::uint64_t validity_ns, std::uint64_t rx_ns) {
  const std::uint32_t step = estimator_step_ % 16U;
  send(can::EstDtg{
      .step = step, .dtheta_q_rad = dtg_dtheta_q_rad_, .dtheta_r_rad = dtg_dtheta_r_rad_});
  send(can::EstEncoders{.step = step,
                        .psi_t_rad = wrap_pi(inner_.encoders.psi_t_rad),
                        .psi_m_rad = wrap_pi(inner_.encoders.psi_m_rad),
                        .theta_m_rad = inner_.encoders.theta_m_rad});
  send(can::EstTime{.step = step,
                    .step_time_us = static_cast<std::uint32_t>((step_ns / 1000U) & 0xFFFFFFFFU),
                    .step_dt_us = static_cast<std::uint32_t>(std::llround(step_dt_s * 1e6))});
  const double latency_s =
      rx_ns >= validity_ns ? static_cast<double>(rx_ns - validity_ns) * kSPerNs : 0.0;
  send(can::EstIns{
      .step = step,
      .ins_valid_time_us = static_cast<std::uint32_t>((validity_ns / 1000U) & 0xFFFFFFFFU),
      .ins_fused = fused,
      .ins_rx_latency_s = latency_s});
}

// ---------------------------------------------------------------------------------------------
// Telemetry task.

void Firmware::telemetry_task(const TickInfo& tick) {
  (void)tick;
  if (!started_) {
    return;
  }
  ++counters_.telemetry_runs;
  const std::uint64_t now_ns = dev_.clock.now_ns();
  const est::AttitudeBiasEkf& ekf = estimator_.ekf();
  const est::Vec3 euler = est::euler_from_C_n_b(ekf.C_n_m());
  send(can::TlmAttitude{.roll_rad = euler.x(), .pitch_rad = euler.y(), .yaw_rad = euler.z()});
  const est::Vec3 b = ekf.bias_rad_s();
  send(can::TlmBias{.bx_rad_s = b.x(), .by_rad_s = b.y(), .bz_rad_s = b.z()});
  const est::Vec3 bs = ekf.bias_sigma_rad_s();
  send(can::TlmBiasStd{.bx_std_rad_s = bs.x(), .by_std_rad_s = bs.y(), .bz_std_rad_s = bs.z()});
  send(can::TlmJoints{.psi_t_rad = wrap_pi(inner_.encoders.psi_t_rad),
                      .psi_m_rad = wrap_pi(inner_.encoders.psi_m_rad),
                      .theta_m_rad = inner_.encoders.theta_m_rad});
  send(can::TlmJointRates{.psi_t_rate_rad_s = inner_.psi_t_rate_rad_s,
                          .psi_m_rate_rad_s = inner_.joint_rates.psi_m_rad_s,
                          .theta_m_rate_rad_s = inner_.joint_rates.theta_m_rad_s});

  const HealthFlags& f = health_.flags();
  const ModeOutputs out = modes_.outputs();
  can::TlmStatus st;
  st.mode = static_cast<std::uint32_t>(modes_.mode());
  st.ins_silent = f.ins_silent;
  st.ins_invalid = f.ins_invalid;
  st.dtg_fault = f.dtg_fault;
  st.encoder_fault = f.encoder_fault;
  st.encoder_unreferenced = f.encoder_unreferenced;
  st.overrun = f.overrun;
  st.can_bus_off = f.can_bus_off;
  st.torque_sat_az = f.torque_sat_az;
  st.torque_sat_el = f.torque_sat_el;
  st.est_divergence = f.est_divergence;
  st.can_rx_errors = f.can_rx_errors;
  st.cmd_rejected = f.cmd_rejected;
  st.aligned = estimator_.aligned() && !align_requested_;
  st.hold_active = out.hold_active && guidance_.hold_engaged();
  st.earth_fixed = out.earth_fixed;
  st.last_cmd_result = static_cast<std::uint32_t>(last_cmd_result_);
  st.cmd_reject_count = low_byte(counters_.commands_rejected);
  st.uptime_s = static_cast<std::uint32_t>(((now_ns - start_ns_) / kNsPerS) & 0xFFFFFU);
  send(st);

  const HealthCounters& hc = health_.counters();
  const can::RxCounters& rx = receiver_.counters();
  const SchedulerCounters& sc = scheduler_.counters();
  send(can::TlmFaults{.dtg_faults = low_byte(hc.dtg_fault_events),
                      .encoder_faults = low_byte(hc.encoder_fault_events),
                      .ins_rejects = low_byte(ins_rejects_seen_),
                      .can_rx_rejects = low_byte(rx.rejected()),
                      .overruns = low_byte(sc.overruns),
                      .bus_off_events = low_byte(hc.bus_off_events)});

  const TimingStats& inner_exec = scheduler_.task_exec(kInnerTask);
  const TimingStats& est_exec = scheduler_.task_exec(kEstimatorTask);
  const TimingStats& late = scheduler_.lateness();
  send(can::TlmTiming{.inner_exec_max_s = static_cast<double>(inner_exec.max_ns) * kSPerNs,
                      .inner_late_max_s = static_cast<double>(late.max_ns) * kSPerNs,
                      .est_exec_max_s = static_cast<double>(est_exec.max_ns) * kSPerNs});
  send(can::TlmTimingMean{.inner_exec_mean_s = inner_exec.mean_ns() * kSPerNs,
                          .inner_late_mean_s = late.mean_ns() * kSPerNs,
                          .est_exec_mean_s = est_exec.mean_ns() * kSPerNs});
}

// ---------------------------------------------------------------------------------------------
// Health task.

void Firmware::health_task(const TickInfo& tick) {
  (void)tick;
  if (!started_) {
    return;
  }
  ++counters_.health_runs;
  const std::uint64_t now_ns = dev_.clock.now_ns();
  const can::RxCounters& rx = receiver_.counters();
  std::uint64_t ins_rejected = 0;
  ins_rejected += receiver_.counters_of<can::InsAttitude1>().rejected();
  ins_rejected += receiver_.counters_of<can::InsAttitude2>().rejected();
  ins_rejected += receiver_.counters_of<can::InsRates1>().rejected();
  ins_rejected += receiver_.counters_of<can::InsRates2>().rejected();
  ins_rejects_seen_ = ins_rejected;
  if (!dtg_ || !encoders_) {
    return;  // built by start()
  }
  const dtg::DtgHealth& dh = dtg_->health();
  const std::uint64_t dtg_faults =
      static_cast<std::uint64_t>(dh.bus_errors) + dh.all_zero_frames + dh.all_one_frames +
      dh.crc_errors + dh.marker_errors + dh.repeated_samples + dh.not_ready + dh.over_range +
      dh.temperature_faults + dh.self_test_failures + dh.config_mismatches;
  const enc::DriverCounters& ec = encoders_->counters();
  std::uint64_t enc_faults = ec.source_overflows + ec.read_errors + ec.unknown_line_events +
                             ec.truncated_polls + ec.reinitializations;
  for (std::size_t i = 0; i < enc::kEncoderCount; ++i) {
    const enc::ChannelCounters& c = encoders_->counters(static_cast<enc::Joint>(i));
    enc_faults += c.illegal_no_change + c.illegal_both_lines + c.index_rejected +
                  c.index_mismatches + c.storms + c.faults;
  }
  const hal::CanCounters bus = dev_.can.counters();
  SlowHealthSample s;
  s.now_ns = now_ns;
  s.ins_seen = have_ins_;
  s.ins_last_rx_ns = ins_last_rx_ns_;
  s.ins_attitude_valid = have_ins_ && ins_usable(latest_ins_);
  s.ins_rates_valid = have_ins_ && latest_ins_.rates_valid;
  s.ins_rejected_total = ins_rejected;
  s.can_rx_rejected_total = rx.rejected();
  s.bus_state = dev_.can.state();
  s.bus_off_events = bus.bus_off_events;
  s.overruns_total = scheduler_.counters().overruns;
  s.dtg_faults_total = dtg_faults;
  s.encoder_faults_total = enc_faults;
  s.commands_rejected_total = counters_.commands_rejected;
  health_.on_slow(s);
  if (health_.reactions().can_recover) {
    if (dev_.can.recover()) {
      receiver_.reset_sequence();
    }
    ++counters_.can_recoveries;
  }
}

}  // namespace gimbal::fw
