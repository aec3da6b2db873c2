#include "soak_observe.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/telemetry_messages.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/modes/mode_machine.hpp"

namespace gimbal::soak {

namespace {

namespace can = drivers::can;

constexpr double kCountRad = 2.0 * std::numbers::pi / (4.0 * sim::lockstep::kEncoderLines);
/// After frames the gimbal could not send, how long a repeated telemetry counter is excused.
constexpr double kUnsentExcuseS = 1.0;

double count_error(double a_rad, double b_rad) {
  return std::abs(std::remainder(a_rad - b_rad, 2.0 * std::numbers::pi)) / kCountRad;
}

std::array<double, 3> joint_errors(const est::JointAngles& a, const est::JointAngles& truth) {
  return {count_error(a.psi_t_rad, truth.psi_t_rad), count_error(a.psi_m_rad, truth.psi_m_rad),
          count_error(a.theta_m_rad, truth.theta_m_rad)};
}

FatalCause cause_of(const char* reason) {
  if (reason == nullptr) {
    return FatalCause::kNone;
  }
  const std::string_view r(reason);
  if (r == fw::kFatalDtg) {
    return FatalCause::kDtg;
  }
  if (r.starts_with("encoders")) {  // consecutive invalid readings, and a lost count
    return FatalCause::kEncoder;
  }
  if (r.starts_with("scheduler")) {
    return FatalCause::kOverrun;
  }
  return FatalCause::kOther;
}

/// The first non-finite value of the firmware's state, or null.
const char* non_finite(const fw::Firmware& f) {
  const est::AttitudeBiasEkf& ekf = f.estimator().ekf();
  const fw::InnerState& in = f.inner();
  const std::array<std::pair<const char*, bool>, 12> checks = {{
      {"estimator C_n_m", ekf.C_n_m().allFinite()},
      {"estimator covariance", ekf.covariance().allFinite()},
      {"estimator bias", ekf.bias_rad_s().allFinite()},
      {"inner encoder angles", std::isfinite(in.encoders.psi_t_rad) &&
                                   std::isfinite(in.encoders.psi_m_rad) &&
                                   std::isfinite(in.encoders.theta_m_rad)},
      {"inner joint rates", std::isfinite(in.joint_rates.psi_m_rad_s) &&
                                std::isfinite(in.joint_rates.theta_m_rad_s) &&
                                std::isfinite(in.psi_t_rate_rad_s)},
      {"inner raw rates", in.raw_w_m_0_m_rad_s.allFinite()},
      {"inner loop rates", in.loop_w_m_0_m_rad_s.allFinite()},
      {"inner set-point",
       std::isfinite(in.setpoint.q_md_rad_s) && std::isfinite(in.setpoint.r_md_rad_s)},
      {"inner torque", std::isfinite(in.torque.tau_a_N_m) && std::isfinite(in.torque.tau_e_N_m)},
      {"last NIS", std::isfinite(f.last_nis())},
      {"estimator bias sigma", ekf.bias_sigma_rad_s().allFinite()},
      {"latest INS sample", std::isfinite(f.latest_ins().roll_rad) &&
                                std::isfinite(f.latest_ins().pitch_rad) &&
                                std::isfinite(f.latest_ins().heading_rad)},
  }};
  for (const auto& [name, ok] : checks) {
    if (!ok) {
      return name;
    }
  }
  return nullptr;
}

template <class Counters>
void add_rx(TickObservation& o, std::size_t& n, const char* const (&names)[12], const Counters& c) {
  const std::array<std::uint64_t, 12> v = {c.accepted,        c.accepted_after_gap,
                                           c.frames_lost,     c.unknown_id,
                                           c.wrong_length,    c.bad_crc,
                                           c.invalid_counter, c.repeated_counter,
                                           c.counter_jump,    c.out_of_range,
                                           c.stale,           c.future};
  for (std::size_t i = 0; i < v.size(); ++i) {
    o.counters[n++] = {names[i], v[i]};
  }
}

}  // namespace

FatalLimits fatal_limits(const fw::FirmwareConfig& c) {
  FatalLimits l;
  l.dtg_consecutive = c.health.dtg_fatal_consecutive;
  l.encoder_consecutive = c.health.encoder_fatal_consecutive;
  l.overrun_consecutive = c.fatal_consecutive_overruns;
  l.stall_lateness_ns = c.fatal_tick_lateness_ns;
  l.inner_period_s = 1.0 / static_cast<double>(c.rates.inner_hz);
  l.boot_timeout_s = static_cast<double>(fw::ModeConfig{}.boot_timeout_ns) * 1e-9;
  return l;
}

Observer::Observer(sim::lockstep::SimBoard& board, double recovery_s, double settle_s)
    : recovery_s_(recovery_s), settle_s_(settle_s) {
  // The host listens to the gimbal only: estimator inputs 0x180-0x183, telemetry 0x300-0x30F.
  const std::array<hal::CanFilter, 2> filters = {hal::CanFilter{0x180, 0x7FC, false},
                                                 hal::CanFilter{0x300, 0x7F0, false}};
  (void)board.host_can().set_filters(filters);
}

void Observer::observe(double t_s, const fw::Firmware& f, sim::lockstep::SimBoard& b,
                       const sim::lockstep::FaultInjector& faults, TickObservation& o) {
  o.t_s = t_s;
  o.mode = f.mode();
  o.aligned = f.aligned();
  o.encoders_valid = f.inner().encoders_valid;
  o.encoders_referenced = f.inner().encoders_referenced;
  o.encoder_backlog = b.encoder_edges().pending() > 0;
  const fw::HealthReactions& r = f.health().reactions();
  o.fatal_reason = r.fatal ? r.fatal_reason : nullptr;
  o.fatal = r.fatal ? cause_of(r.fatal_reason) : FatalCause::kNone;
  o.boot_timeout = f.modes().last_reason() == fw::TransitionReason::kBootTimeout;
  o.non_finite = non_finite(f);
  observe_joints(f, b, o);
  const fw::TimingStats& late = f.scheduler().lateness();
  o.lateness_ns = late.count > lateness_count_ ? late.sum_ns - lateness_sum_ns_ : 0;
  lateness_sum_ns_ = late.sum_ns;
  lateness_count_ = late.count;
  o.stall_ns = b.cpu().last_stall_ns();
  o.period_ns = f.scheduler().period_ns();
  o.dtg_bad_run = b.dtg_spi().stats().consecutive_faulted;
  o.storm_run = b.encoder_edges().consecutive_storm_steps();
  const auto& enc = f.config().encoders.encoders;
  const std::array<double, 3> true_rates = {
      b.motion_sample().psi_t.rate_rad_s, b.state().psi_m_rate_rad_s, b.state().theta_m_rate_rad_s};
  o.encoder_overspeed = false;
  for (std::size_t j = 0; j < true_rates.size(); ++j) {
    o.encoder_overspeed = o.encoder_overspeed || std::abs(true_rates[j]) > enc[j].max_speed_rad_s;
  }
  const fw::ModeConfig stops{};
  const est::JointAngles& truth = b.joints_true();
  o.in_envelope =
      truth.theta_m_rad >= stops.cage_theta_m_min_rad &&
      truth.theta_m_rad <= stops.cage_theta_m_max_rad &&
      std::abs(std::remainder(truth.psi_m_rad, 2.0 * std::numbers::pi)) <= stops.cage_psi_m_max_rad;
  // One tick's world may be several steps of the edge source (a stall): count the storm steps.
  o.encoder_storm = b.encoder_edges().stats().storm_steps != encoder_storm_steps_;
  encoder_storm_steps_ = b.encoder_edges().stats().storm_steps;
  o.encoder_events_lost = b.encoder_edges().overflows() != encoder_overflows_;
  encoder_overflows_ = b.encoder_edges().overflows();
  observe_counters(f, o);
  const fw::HealthCounters& h = f.health().counters();
  o.fault_totals = {h.dtg_fault_events,
                    h.encoder_fault_events,
                    0,
                    f.receiver().counters().rejected(),
                    f.scheduler().counters().overruns,
                    h.bus_off_events};
  observe_telemetry(t_s, b, f, o.telemetry);
  o.quiet = quiet(t_s, b, faults) && b.dtg_spi().stats().consecutive_faulted == 0 &&
            !o.encoder_overspeed && o.in_envelope;
}

double Observer::judged_error(const est::JointAngles& a, const est::JointAngles& truth) const {
  const std::array<double, 3> e = joint_errors(a, truth);
  double m = 0.0;
  for (std::size_t j = 0; j < e.size(); ++j) {
    m = taint_[j].undetected ? m : std::max(m, e[j]);
  }
  return m;
}

void Observer::observe_joints(const fw::Firmware& f, sim::lockstep::SimBoard& b,
                              TickObservation& o) {
  const std::array<double, 3> e = joint_errors(f.inner().encoders, b.joints_true());
  o.joint_error_counts = 0.0;
  o.undetected_joint_error_counts = 0.0;
  for (std::size_t j = 0; j < e.size(); ++j) {
    Taint& t = taint_[j];
    const std::uint64_t d = b.encoder_edges().disturbances(j);
    const std::uint64_t faults =
        f.encoders() != nullptr
            ? f.encoders()->counters(static_cast<drivers::encoder::Joint>(j)).faults
            : 0;
    t.undetected = (t.undetected || d != t.disturbances) && faults == t.faults;
    t.disturbances = d;
    t.faults = faults;
    (t.undetected ? o.undetected_joint_error_counts : o.joint_error_counts) =
        std::max(t.undetected ? o.undetected_joint_error_counts : o.joint_error_counts, e[j]);
  }
}

void Observer::observe_counters(const fw::Firmware& f, TickObservation& o) const {
  static const char* const kRx[12] = {"rx.accepted",        "rx.accepted_after_gap",
                                      "rx.frames_lost",     "rx.unknown_id",
                                      "rx.wrong_length",    "rx.bad_crc",
                                      "rx.invalid_counter", "rx.repeated_counter",
                                      "rx.counter_jump",    "rx.out_of_range",
                                      "rx.stale",           "rx.future"};
  const fw::FirmwareCounters& c = f.counters();
  const fw::HealthCounters& h = f.health().counters();
  const fw::FusionCounters& u = f.estimator().counters();
  const fw::SchedulerCounters& s = f.scheduler().counters();
  const std::array<Counter, 49> fixed = {{
      {"inner_runs", c.inner_runs},
      {"estimator_runs", c.estimator_runs},
      {"telemetry_runs", c.telemetry_runs},
      {"health_runs", c.health_runs},
      {"can_frames_read", c.can_frames_read},
      {"can_budget_exhausted", c.can_budget_exhausted},
      {"ins_samples", c.ins_samples},
      {"ins_unusable", c.ins_unusable},
      {"ins_queue_overflows", c.ins_queue_overflows},
      {"commands_accepted", c.commands_accepted},
      {"commands_rejected", c.commands_rejected},
      {"aligns", c.aligns},
      {"bias_resets", c.bias_resets},
      {"driver_restarts", c.driver_restarts},
      {"can_recoveries", c.can_recoveries},
      {"tx_frames", c.tx_frames},
      {"tx_failures", c.tx_failures},
      {"torque_failures", c.torque_failures},
      {"dtg_held_ticks", c.dtg_held_ticks},
      {"encoder_held_ticks", c.encoder_held_ticks},
      {"stabilizer_bad_input", c.stabilizer_bad_input},
      {"health.ins_silent_events", h.ins_silent_events},
      {"health.ins_invalid_events", h.ins_invalid_events},
      {"health.dtg_fault_events", h.dtg_fault_events},
      {"health.dtg_fatal_events", h.dtg_fatal_events},
      {"health.encoder_fault_events", h.encoder_fault_events},
      {"health.encoder_fatal_events", h.encoder_fatal_events},
      {"health.overrun_events", h.overrun_events},
      {"health.overrun_fatal_events", h.overrun_fatal_events},
      {"health.bus_off_events", h.bus_off_events},
      {"health.bus_recover_requests", h.bus_recover_requests},
      {"health.torque_sat_az_ticks", h.torque_sat_az_ticks},
      {"health.torque_sat_el_ticks", h.torque_sat_el_ticks},
      {"health.divergence_events", h.divergence_events},
      {"health.can_rx_error_events", h.can_rx_error_events},
      {"health.cmd_rejected_events", h.cmd_rejected_events},
      {"health.fatal_acknowledged", h.fatal_acknowledged},
      {"fusion.fused", u.fused},
      {"fusion.gated", u.gated},
      {"fusion.too_old", u.too_old},
      {"fusion.bad_input", u.bad_input},
      {"fusion.after_gap", u.after_gap},
      {"fusion.replayed_steps", u.replayed_steps},
      {"fusion.deferred", u.deferred},
      {"scheduler.ticks", s.ticks},
      {"scheduler.overruns", s.overruns},
      {"scheduler.skipped_ticks", s.skipped_ticks},
      {"scheduler.max_consecutive_overruns", s.max_consecutive_overruns},
      {"scheduler.next_index", f.scheduler().next_index()},
  }};
  o.counters.resize(fixed.size() + 12);
  std::size_t n = 0;
  for (const Counter& k : fixed) {
    o.counters[n++] = k;
  }
  add_rx(o, n, kRx, f.receiver().counters());
}

void Observer::observe_telemetry(double t_s, sim::lockstep::SimBoard& b, const fw::Firmware& f,
                                 TelemetryView& v) {
  (void)can::drain(b.host_can(), host_rx_, 4096);
  const can::RxCounters& rx = host_rx_.counters();
  struct Check {
    std::uint32_t now;
    std::uint32_t seen;
    const char* why;
  };
  const std::array<Check, 5> checks = {
      {{rx.bad_crc, host_seen_.bad_crc, "bad CRC"},
       {rx.wrong_length, host_seen_.wrong_length, "length"},
       {rx.invalid_counter, host_seen_.invalid_counter, "counter"},
       {rx.repeated_counter, host_seen_.repeated_counter, "repeated counter"},
       {rx.out_of_range, host_seen_.out_of_range, "range"}}};
  // Frames the gimbal could not send (bus-off) still advanced its E2E counters: a gap of a
  // multiple of 15 reads as a repeat, which the receiver rightly refuses. Excused then.
  if (f.counters().tx_failures != tx_failures_seen_) {
    tx_failures_seen_ = f.counters().tx_failures;
    unsent_at_s_ = t_s;
  }
  const bool unsent = t_s - unsent_at_s_ < kUnsentExcuseS;
  v.refused = 0;
  v.refused_why = "";
  for (const Check& c : checks) {
    const bool excused = unsent && c.why == std::string_view("repeated counter");
    if (c.now != c.seen && !excused) {
      v.refused += c.now - c.seen;
      v.refused_why = c.why;
    }
  }
  host_seen_ = rx;
  // A frame of this tick: received now (older ones were queued while the scenario waited).
  const std::uint64_t now_us = b.clock().time_ns() / 1000U;
  auto fresh = [now_us](const auto& latest, std::uint32_t& seen) {
    const bool is_new = latest.updates != seen && latest.rx_time_us == now_us;
    seen = latest.updates;
    return is_new;
  };
  const auto& st = host_rx_.latest<can::TlmStatus>();
  v.status = fresh(st, status_updates_);
  v.mode = st.value.mode;
  v.aligned = st.value.aligned;
  v.encoder_fault = st.value.health.encoder_fault;
  v.uptime_s = st.value.uptime_s;
  const auto& jt = host_rx_.latest<can::TlmJoints>();
  v.joints = fresh(jt, joints_updates_);
  v.joint_error_counts =
      judged_error({jt.value.psi_t_rad, jt.value.psi_m_rad, jt.value.theta_m_rad}, b.joints_true());
  const auto& fl = host_rx_.latest<can::TlmFaults>();
  v.faults = fresh(fl, faults_updates_);
  v.fault_counts = {fl.value.dtg_faults,     fl.value.encoder_faults, fl.value.ins_rejects,
                    fl.value.can_rx_rejects, fl.value.overruns,       fl.value.bus_off_events};
}

bool Observer::quiet(double t_s, sim::lockstep::SimBoard& b,
                     const sim::lockstep::FaultInjector& faults) const {
  sim::can::SimCanWire& wire = b.wire();
  return !faults.active() && faults.next_event_s() > t_s + recovery_s_ + settle_s_ &&
         t_s - faults.last_activity_s() >= settle_s_ && b.dtg_spi().pending_injections() == 0 &&
         b.encoder_edges().pending_faults() == 0 && wire.pending_rules() == 0 &&
         wire.floods_active() == 0 && wire.in_flight() == 0 &&
         b.gimbal_can().state() != hal::BusState::kBusOff && b.cpu().pending_ns() == 0;
}

}  // namespace gimbal::soak
