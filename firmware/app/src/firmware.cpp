#include "gimbal/firmware/app/firmware.hpp"

#include <algorithm>
#include <cmath>

#include "gimbal/control/linear_model.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/tune_messages.hpp"
#include "gimbal/firmware/params/param_blob.hpp"
#include "gimbal/firmware/store/param_store.hpp"

namespace gimbal::fw {

namespace can = drivers::can;
namespace dtg = drivers::dtg;
namespace enc = drivers::encoder;

namespace {

using est::units::kSPerNs;

// A run within its limits never saturates its sample frames (TuneLimits' ceilings).
static_assert(kTuneAmplitudeCeiling_N_m <= can::spec::tune_excitation().max);
static_assert(kTuneTorqueCeiling_N_m <= can::spec::tune_torque().max);
static_assert(kTuneJointRateCeiling_rad_s <= can::spec::tune_joint_rate().max * can::kRadPerDeg);
static_assert(kTuneJointRateCeiling_rad_s <= can::spec::tune_gyro_rate().max * can::kRadPerDeg);

GuidanceMode guidance_mode(Mode m, Mode tune_base, bool hold) {
  if (m == Mode::kTune) {
    m = tune_base;  // the loop the excitation runs under
  }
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

Firmware::Firmware(const FirmwareDevices& devices) : dev_(devices) {}

gimbal::Result<void, StartError> Firmware::start(const FirmwareConfig& config,
                                                 std::uint64_t min_period_ns) {
  started_ = false;
  if (auto ok = validate(config, min_period_ns); !ok) {
    problem_ = ok.error();
    return std::unexpected(StartError::kBadConfig);
  }
  config_ = config;
  load_saved_params(config_, min_period_ns);
  load_saved_bias();
  inner_period_ns_ = kNsPerS / config_.rates.inner_hz;
  dtg_divider_ = dtg_poll_divider(config_);
  stall_ = StallErrorModel({.accel_max_rad_s2 = config_.missed_tick_accel_rad_s2,
                            .max_error_rad = config_.missed_tick_max_error_rad,
                            .accel_time_constant_s = config_.missed_tick_accel_time_constant_s});
  const std::uint64_t now_ns = dev_.clock.now_ns();

  receiver_ = can::GimbalReceiver(config_.can_rx);
  // Hardware filters: the INS frames (0x100-0x103), the commands (0x120-0x122; 0x123,
  // which the mask also lets through, is no message and is counted as unknown) and the
  // parameter requests (0x124, queued by ParamLink).
  const std::array<hal::CanFilter, 3> filters = {hal::CanFilter{0x100, 0x7FC, false},
                                                 hal::CanFilter{0x120, 0x7FC, false},
                                                 hal::CanFilter{can::ParamReq::kId, 0x7FF, false}};
  if (!dev_.can.set_filters(filters)) {
    return std::unexpected(StartError::kCanFilters);
  }

  dtg_at_start_ = config_.dtg;
  dtg_.emplace(dev_.dtg_spi, dtg_at_start_);
  encoders_.emplace(dev_.encoder_edges, config_.encoders);
  if (!encoders_->init(now_ns)) {
    return std::unexpected(StartError::kEncoderInit);
  }
  InnerLoopConfig loop_config;
  loop_config.controller = config_.controller;
  loop_config.model = ctl::linearize_at_paper_point(config_.model);
  loop_config.guidance = config_.guidance;
  loop_config.joint_rate_cutoff_hz = config_.joint_rate_cutoff_hz;
  loop_config.sample_rate_hz = static_cast<double>(config_.rates.inner_hz);
  if (auto ok = loop_.configure(loop_config); !ok) {
    return std::unexpected(ok.error() == InnerLoopError::kGuidance ? StartError::kGuidance
                                                                   : StartError::kStabilizer);
  }
  if (!dev_.torque.set_limits(config_.controller.tau_max_a_N_m, config_.controller.tau_max_e_N_m)) {
    return std::unexpected(StartError::kTorqueLimits);
  }
  (void)dev_.torque.enable(false);
  if (!estimator_.configure(
          {.ekf = config_.estimator,
           .fusion = config_.fusion,
           .ins_outage_roll_rate_psd_rad2_s = config_.ins_outage_roll_rate_psd_rad2_s})) {
    return std::unexpected(StartError::kEstimator);
  }
  if (!health_.configure(config_.health)) {
    return std::unexpected(StartError::kHealth);
  }
  ins_.reset(config_.health.ins_timeout_ns);
  modes_.reset(now_ns);
  if (!tune_.configure(config_.tune, static_cast<double>(config_.rates.inner_hz))) {
    return std::unexpected(StartError::kBadConfig);  // validate() checked the limits
  }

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
  have_inner_index_ = false;
  counters_ = FirmwareCounters{};
  telemetry_.reset_counters();
  start_ns_ = now_ns;
  params_.start(config, config_, min_period_ns);
  started_ = true;
  return {};
}

const char* to_string(StoreStatus s) {
  switch (s) {
    case StoreStatus::kNoStore:
      return "no store";
    case StoreStatus::kEmpty:
      return "empty";
    case StoreStatus::kLoaded:
      return "loaded";
    case StoreStatus::kCorrupt:
      return "corrupt";
    case StoreStatus::kRefused:
      return "refused";
    case StoreStatus::kUnreadable:
      return "unreadable";
  }
  return "?";
}

void Firmware::apply_params() {
  const ParamChange change = params_.take(config_, mode());
  if (change.config == nullptr) {
    return;
  }
  const FirmwareConfig& next = *change.config;
  // Checked by the service with the same rules the parts apply: none can refuse it here; if
  // one did, it keeps running on the config it had, the rest is not applied, and it is counted.
  if (next.controller != config_.controller || next.model != config_.model) {
    if (!loop_.retune(next.controller, ctl::linearize_at_paper_point(next.model)) ||
        !dev_.torque.set_limits(next.controller.tau_max_a_N_m, next.controller.tau_max_e_N_m)) {
      ++counters_.param_apply_failures;
      return;
    }
  }
  if (next.estimator != config_.estimator || next.fusion != config_.fusion) {
    // Live keys (the noise model, the gate): the estimate kept. Any other: the estimator
    // starts again and re-aligns (allowed only in CAGE or SAFE).
    const bool kept = change.only_any_mode && estimator_.retune(next.estimator);
    if (!kept && !estimator_.configure(
                     {.ekf = next.estimator,
                      .fusion = next.fusion,
                      .ins_outage_roll_rate_psd_rad2_s = next.ins_outage_roll_rate_psd_rad2_s})) {
      ++counters_.param_apply_failures;
      return;
    }
  }
  if (!(next.tune == config_.tune)) {
    // Not live: the mode is CAGE or SAFE, no run is going on.
    if (!tune_.configure(next.tune, static_cast<double>(config_.rates.inner_hz))) {
      ++counters_.param_apply_failures;
      return;
    }
  }
  // The restart keys (firmware_schema.hpp) are the config's from here, for get and a save;
  // the parts read them only at start().
  config_ = next;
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
  answer_param_request();
  apply_params();
  read_dtg(tick);
  read_encoders(now_ns);
  drivers_up_ = drivers_up_ || mode_conditions().drivers_ready;
  // The time this tick stands for: one period, or more when the scheduler skipped missed
  // deadlines (its tick index stays on the time grid), so that the increments integrate the
  // held rates over the time that really passed.
  const std::uint64_t periods =
      have_inner_index_ && tick.index > last_inner_index_ ? tick.index - last_inner_index_ : 1U;
  last_inner_index_ = tick.index;
  have_inner_index_ = true;
  run_loop(now_ns, periods);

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
  sync_counters();
}

void Firmware::sync_counters() {
  const InsInputCounters& ic = ins_.counters();
  counters_.ins_samples = ic.samples;
  counters_.ins_unusable = ic.unusable;
  counters_.ins_queue_overflows = ic.queue_overflows;
  counters_.aligns = estimator_.aligns();
  counters_.tx_frames = telemetry_.counters().tx_frames;
  counters_.tx_failures = telemetry_.counters().tx_failures;
}

void Firmware::read_can() {
  const std::size_t n =
      can::drain(dev_.can, receiver_, config_.can_rx_budget_per_tick,
                 [this](const hal::CanFrame& f, can::RxVerdict v) {
                   if (f.id == can::ParamReq::kId && !f.extended) {
                     param_link_.on_frame(v, receiver_.latest<can::ParamReq>().value, f);
                   }
                 });
  counters_.can_frames_read += n;
  if (n == config_.can_rx_budget_per_tick) {
    ++counters_.can_budget_exhausted;
  }
  ins_.poll(receiver_);
}

void Firmware::handle_commands(std::uint64_t now_ns) {
  // Frames the CAN checks refused (CRC, counter, range): answered, never acted on.
  const can::RxCounters& cm = receiver_.counters_of<can::CmdMode>();
  const can::RxCounters& cc = receiver_.counters_of<can::CmdCage>();
  const can::RxCounters& ct = receiver_.counters_of<can::CmdTune>();
  const std::uint32_t range = cm.out_of_range + cc.out_of_range + ct.out_of_range;
  const std::uint32_t rejected = cm.rejected() + cc.rejected() + ct.rejected();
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
  const auto& tune_cmd = receiver_.latest<can::CmdTune>();
  if (tune_cmd.updates != cmd_tune_updates_) {
    cmd_tune_updates_ = tune_cmd.updates;
    last_cmd_result_ = tune_command(tune_cmd.value, now_ns);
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

can::CmdResult Firmware::tune_command(const can::CmdTune& cmd, std::uint64_t now_ns) {
  if (!cmd.start) {
    tune_.stop();
    return modes_.tune_command(false, mode_conditions(), now_ns);
  }
  const ModeConditions c = mode_conditions();
  // The mode first (the mode machine's rule): a run is refused in the wrong mode whatever its
  // values.
  if (!modes_.tune_start_legal(c)) {
    return can::CmdResult::kRejectedTransition;
  }
  const TuneRequest r{.axis = cmd.axis == 0 ? TuneAxis::kAzimuth : TuneAxis::kElevation,
                      .kind = static_cast<ctl::ExcitationKind>(cmd.kind),
                      .amplitude_N_m = cmd.amplitude_N_m,
                      .f_start_hz = cmd.f_start_hz,
                      .f_end_hz = cmd.f_end_hz,
                      .duration_s = cmd.duration_s};
  const double angle =
      r.axis == TuneAxis::kAzimuth ? inner_.encoders.psi_m_rad : inner_.encoders.theta_m_rad;
  if (tune_.start(r, angle) != TuneRefusal::kNone) {
    return can::CmdResult::kRejectedRange;
  }
  const can::CmdResult m = modes_.tune_command(true, c, now_ns);
  if (m != can::CmdResult::kAccepted) {
    tune_.stop();
    return m;
  }
  ++counters_.tune_runs;
  return m;
}

void Firmware::read_dtg(const TickInfo& tick) {
  if (!dtg_ || tick.index % dtg_divider_ != 0) {
    return;  // between two DTG samples: the last rate holds (no driver before start())
  }
  const dtg::DtgSample s = dtg_->poll(dev_.clock.now_ns());
  inner_.dtg_valid = s.valid;
  if (s.valid) {
    dtg_temperature_c_ = s.temperature_c;
    dtg_temperature_known_ = true;
    // The temperature model's feed-forward (0 while inactive): the EKF sees the residual.
    dtg_feed_forward_rad_s_ = temp_model_.bias_at(s.temperature_c);
    held_q_rad_s_ = s.rate_y_rad_s - dtg_feed_forward_rad_s_.x();
    held_r_rad_s_ = s.rate_z_rad_s - dtg_feed_forward_rad_s_.y();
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
  if (!encoders_) {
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
      uncertainty_rad = std::max(uncertainty_rad, r.uncertainty_rad);
    }
    inner_.encoders_referenced = referenced;
    inner_.encoder_uncertainty_rad = uncertainty_rad;
    if (!referenced) {
      // The joint angles may be off from this tick on: a fusion would pull the attitude by the
      // error. The firmware stops saying aligned now, and the estimator step re-aligns only once
      // the counts are referenced again (an index); it never fuses on them.
      estimator_.request_align();
    }
    if (valid) {
      inner_.encoders = {rt.continuous_angle_rad, ra.continuous_angle_rad, re.continuous_angle_rad};
      have_encoders_ = true;
    }
  }
  inner_.encoders_valid = valid;
  if (valid) {
    inner_.encoder_consecutive_invalid = 0;
  } else {
    ++counters_.encoder_held_ticks;
    ++inner_.encoder_consecutive_invalid;
  }
}

void Firmware::run_loop(std::uint64_t now_ns, std::uint64_t periods) {
  const double dt_s = static_cast<double>(periods * inner_period_ns_) * kSPerNs;
  double missed_var_rad2 = 0.0;
  if (periods > 1U) {
    const double tau_s = static_cast<double>((periods - 1U) * inner_period_ns_) * kSPerNs;
    missed_var_rad2 = stall_.variance_rad2(tau_s, dt_s, held_q_rad_s_, held_r_rad_s_);
  }
  const ModeOutputs out = modes_.outputs();
  InnerLoopInput in;
  in.dt_ns = periods * inner_period_ns_;
  in.time_s = static_cast<double>(now_ns - start_ns_) * kSPerNs;
  in.missed_var_rad2 = missed_var_rad2;
  in.dtg_q_rad_s = held_q_rad_s_;
  in.dtg_r_rad_s = held_r_rad_s_;
  in.joints = inner_.encoders;
  in.ins = ins_.at(now_ns);
  in.bias_correction = config_.bias_correction && out.bias_correction;
  in.torque_enabled = out.torque_enabled;
  in.mode = guidance_mode(modes_.mode(), modes_.tune_base_mode(), out.hold_active);
  in.earth_fixed = out.earth_fixed;
  in.slew_q_rad_s = modes_.slew_q_rad_s();
  in.slew_r_rad_s = modes_.slew_r_rad_s();
  in.cage_psi_m_rad = modes_.cage_psi_m_rad();
  in.cage_theta_m_rad = modes_.cage_theta_m_rad();
  const InnerLoopOutput o = loop_.step(in, estimator_);
  stall_.observe(o.raw_w_m_0_m_rad_s, dt_s);
  inner_.raw_w_m_0_m_rad_s = o.raw_w_m_0_m_rad_s;
  inner_.loop_w_m_0_m_rad_s = o.loop_w_m_0_m_rad_s;
  inner_.joint_rates = o.joint_rates;
  inner_.psi_t_rate_rad_s = o.psi_t_rate_rad_s;
  inner_.setpoint = o.setpoint;
  inner_.saturated_a = o.torque.saturated_a;
  inner_.saturated_e = o.torque.saturated_e;

  if (!out.torque_enabled) {
    if (dev_.torque.enabled()) {
      (void)dev_.torque.enable(false);
    }
    inner_.torque = hal::TorqueCommand{};
    return;
  }
  if (o.torque.status != ctl::StabilizerStatus::kOk) {
    ++counters_.stabilizer_bad_input;  // zero torque, integrators held
  }
  hal::TorqueCommand cmd{o.torque.tau_a_N_m, o.torque.tau_e_N_m};
  apply_tuning(out, now_ns, cmd);
  if (!dev_.torque.enabled() && !dev_.torque.enable(true)) {
    ++counters_.torque_failures;
  }
  if (!dev_.torque.command(cmd)) {
    ++counters_.torque_failures;  // a failed write disables the amplifiers; re-armed next tick
  }
  inner_.torque = dev_.torque.commanded();
}

void Firmware::apply_tuning(const ModeOutputs& out, std::uint64_t now_ns, hal::TorqueCommand& cmd) {
  if (!out.tune_active) {
    tune_.stop();  // TUNE left by a fault or a mode request: the run ends with it
    return;
  }
  const bool az = tune_.request().axis == TuneAxis::kAzimuth;
  double& tau = az ? cmd.tau_a_N_m : cmd.tau_e_N_m;
  const TuneTick t =
      tune_.step(tau, az ? inner_.joint_rates.psi_m_rad_s : inner_.joint_rates.theta_m_rad_s,
                 az ? inner_.encoders.psi_m_rad : inner_.encoders.theta_m_rad);
  const double limit = az ? config_.controller.tau_max_a_N_m : config_.controller.tau_max_e_N_m;
  tau = std::clamp(tau + t.excitation_N_m, -limit, limit);
  telemetry_.publish_tune_sample(
      dev_.can, az,
      {.excitation_N_m = t.excitation_N_m,
       .torque_N_m = tau,
       .gyro_rate_rad_s = az ? held_r_rad_s_ : held_q_rad_s_,
       .joint_rate_rad_s = az ? inner_.joint_rates.psi_m_rad_s : inner_.joint_rates.theta_m_rad_s},
      last_inner_index_);
  if (t.abort != TuneAbort::kNone) {
    ++counters_.tune_aborts;
    modes_.tune_finished(true, now_ns);
  } else if (t.done || !tune_.active()) {
    modes_.tune_finished(false, now_ns);
  }
}

ModeConditions Firmware::mode_conditions() const {
  ModeConditions c;
  c.drivers_ready =
      dtg_ && dtg_->running() && encoders_ && encoders_->initialized() && have_encoders_;
  c.ins_healthy = ins_.seen() && !health_.reactions().estimator_coast;  // live, not the held flag
  c.encoders_healthy = inner_.encoders_valid && inner_.encoders_referenced;
  c.estimator_aligned = estimator_.aligned();
  c.fatal_fault = health_.reactions().fatal;
  return c;
}

void Firmware::apply_mode_outputs() {
  const ModeOutputs out = modes_.outputs();
  if (out.request_align) {
    estimator_.request_align();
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
  // ever correct it). Its counts, and their uncertainty, go on. The DTG gets the config it
  // started with: its reset threshold follows health.dtg_fatal_consecutive, a restart key that
  // the health monitor, too, keeps from start() (firmware_schema.hpp).
  dtg_.emplace(dev_.dtg_spi, dtg_at_start_);
  drivers_up_ = false;
  inner_.dtg_consecutive_invalid = 0;
  inner_.encoder_consecutive_invalid = 0;
  health_.acknowledge_fatal();
  estimator_.request_align();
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
  const bool coast = health_.reactions().estimator_coast;
  offer_warm_prior();
  const est::RateIncrement inc = estimator_.take_increment(inner_.encoders.theta_m_rad);
  const EstimatorStepContext ctx{
      .encoders = inner_.encoders,
      .may_align = inner_.encoders_valid && inner_.encoders_referenced && !coast,
      .may_fuse = !coast};
  const EstimatorStepResult r = estimator_.step(now_ns, inc, ctx, ins_.fixes(), &health_);
  ins_.clear_fixes();
  if (r.tried > 0) {
    last_nis_ = r.nis_last_tried;
  }
  if (config_.publish_estimator_inputs) {
    telemetry_.publish_estimator_inputs(dev_.can, {.step = estimator_step_,
                                                   .step_ns = now_ns,
                                                   .increment = inc,
                                                   .encoders = inner_.encoders,
                                                   .fused = r.aligned || r.fused > 0,
                                                   .fix_validity_ns = r.fix_validity_ns,
                                                   .fix_rx_ns = r.fix_rx_ns});
  }
  ++estimator_step_;
  sync_counters();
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
  const ModeOutputs out = modes_.outputs();
  TelemetrySnapshot s;
  s.ekf = &estimator_.ekf();
  s.encoders = inner_.encoders;
  s.psi_t_rate_rad_s = inner_.psi_t_rate_rad_s;
  s.joint_rates = inner_.joint_rates;
  s.mode = static_cast<std::uint32_t>(modes_.mode());
  s.flags = health_.flags();
  s.aligned = estimator_.aligned();
  s.hold_active = out.hold_active && loop_.guidance().hold_engaged();
  s.param_store_fault = store_status_ == StoreStatus::kCorrupt ||
                        store_status_ == StoreStatus::kRefused ||
                        store_status_ == StoreStatus::kUnreadable;
  s.earth_fixed = out.earth_fixed;
  s.last_cmd_result = static_cast<std::uint32_t>(last_cmd_result_);
  s.commands_rejected = counters_.commands_rejected;
  s.uptime_ns = now_ns - start_ns_;
  s.health = &health_.counters();
  s.ins_rejects = ins_rejects_seen_;
  s.can_rx_rejects = receiver_.counters().rejected();
  s.overruns = scheduler_.counters().overruns;
  s.inner_exec = &scheduler_.task_exec(kInnerTask);
  s.estimator_exec = &scheduler_.task_exec(kEstimatorTask);
  s.lateness = &scheduler_.lateness();
  telemetry_.publish(dev_.can, s);
  sync_counters();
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
  const std::uint64_t ins_rejected = InsInput::rejected_total(receiver_);
  ins_rejects_seen_ = ins_rejected;
  if (!dtg_ || !encoders_) {
    return;  // built by start()
  }
  const hal::CanCounters bus = dev_.can.counters();
  SlowHealthSample s;
  s.now_ns = now_ns;
  s.ins_seen = ins_.seen();
  s.ins_last_rx_ns = ins_.last_rx_ns();
  s.ins_attitude_valid = ins_.latest_usable();
  s.ins_rates_valid = ins_.seen() && ins_.latest().rates_valid;
  s.ins_rejected_total = ins_rejected;
  s.can_rx_rejected_total = rx.rejected();
  s.bus_state = dev_.can.state();
  s.bus_off_events = bus.bus_off_events;
  s.overruns_total = scheduler_.counters().overruns;
  s.dtg_faults_total = dtg_->health().rejected_total();
  s.encoder_faults_total = encoders_->fault_total();
  s.commands_rejected_total = counters_.commands_rejected;
  health_.on_slow(s);
  if (health_.reactions().can_recover) {
    if (dev_.can.recover()) {
      receiver_.reset_sequence();
    }
    ++counters_.can_recoveries;
  }
  observe_temperature(now_ns);
  run_saves(now_ns);
}

void Firmware::answer_param_request() {
  std::array<can::ParamRsp, ParamLink::kMaxFramesPerAnswer> out{};
  const std::size_t n = param_link_.answer(params_, mode(), out);
  for (std::size_t i = 0; i < n; ++i) {
    telemetry_.publish_param_response(dev_.can, out[i]);
  }
}

}  // namespace gimbal::fw
