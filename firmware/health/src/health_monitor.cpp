#include "gimbal/firmware/health/health_monitor.hpp"

#include <cmath>
#include <limits>

namespace gimbal::fw {
namespace {

void inc(std::uint32_t& counter) {
  if (counter != std::numeric_limits<std::uint32_t>::max()) {
    ++counter;
  }
}

[[nodiscard]] std::uint64_t elapsed_ns(std::uint64_t since_ns, std::uint64_t now_ns) {
  return now_ns >= since_ns ? now_ns - since_ns : 0;
}

[[nodiscard]] bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool valid(const HealthConfig& c) {
  return c.ins_timeout_ns > 0 && c.dtg_fatal_consecutive > 0 && c.encoder_fatal_consecutive > 0 &&
         positive_finite(c.divergence_nis) && c.divergence_consecutive > 0 &&
         positive_finite(c.max_attitude_sigma_rad) &&
         positive_finite(c.encoder_fatal_uncertainty_rad);
}

bool HealthMonitor::Fault::update(bool now_active, std::uint64_t now_ns) {
  const bool rising = now_active && !active;
  active = now_active;
  if (now_active) {
    ever = true;
    last_active_ns = now_ns;
  }
  return rising;
}

bool HealthMonitor::Fault::flag(std::uint64_t now_ns, std::uint64_t hold_ns) const {
  return active || (ever && elapsed_ns(last_active_ns, now_ns) < hold_ns);
}

bool HealthMonitor::configure(const HealthConfig& c) {
  if (!valid(c)) {
    return false;
  }
  config_ = c;
  reset();
  return true;
}

void HealthMonitor::reset() {
  const HealthConfig keep = config_;
  *this = HealthMonitor{};
  config_ = keep;
}

std::uint64_t HealthMonitor::clamp_time(std::uint64_t& last_ns, std::uint64_t now_ns) {
  if (now_ns < last_ns) {
    inc(counters_.time_regressions);
    return last_ns;
  }
  last_ns = now_ns;
  return now_ns;
}

void HealthMonitor::latch_fatal(const char* reason) {
  if (!reactions_.fatal) {
    reactions_.fatal = true;
    reactions_.fatal_reason = reason;
  }
}

void HealthMonitor::advance(std::uint64_t total, std::uint64_t& last_total, bool have, bool& grew) {
  // A total that went down (a driver or counter restarted) is a new base, not growth.
  grew = have && total > last_total;
  last_total = total;
}

void HealthMonitor::on_inner(const InnerHealthSample& s) {
  const std::uint64_t t = clamp_time(last_inner_ns_, s.now_ns);
  inner_drivers_ready_ = s.drivers_ready;
  if (!s.drivers_ready) {
    dtg_consecutive_ = 0;
    encoder_consecutive_ = 0;
    encoder_armed_ = false;
    dtg_fatal_cause_ = false;
    encoder_fatal_cause_ = false;
    reference_fatal_cause_ = false;
    static_cast<void>(dtg_.update(false, t));
    static_cast<void>(encoder_.update(false, t));
    static_cast<void>(encoder_reference_.update(false, t));
  } else {
    // DTG: the driver's run of rejected frames, or ours if the caller passes none.
    if (s.dtg_valid) {
      dtg_consecutive_ = 0;
    } else {
      dtg_seen_since_slow_ = true;
      if (dtg_consecutive_ != std::numeric_limits<std::uint32_t>::max()) {
        ++dtg_consecutive_;
      }
    }
    const std::uint32_t dtg_run =
        s.dtg_valid ? 0U
                    : (s.dtg_consecutive_invalid > dtg_consecutive_ ? s.dtg_consecutive_invalid
                                                                    : dtg_consecutive_);
    if (dtg_.update(!s.dtg_valid, t)) {
      inc(counters_.dtg_fault_events);
    }
    const bool dtg_fatal = dtg_run >= config_.dtg_fatal_consecutive;
    if (dtg_fatal && !dtg_fatal_cause_) {
      inc(counters_.dtg_fatal_events);
      latch_fatal(kFatalDtg);
    }
    dtg_fatal_cause_ = dtg_fatal;

    // Encoders: judged once they have been valid since the drivers became ready.
    if (s.encoders_valid) {
      encoder_armed_ = true;
      encoder_consecutive_ = 0;
    } else if (encoder_armed_) {
      encoder_seen_since_slow_ = true;
      if (encoder_consecutive_ != std::numeric_limits<std::uint32_t>::max()) {
        ++encoder_consecutive_;
      }
    }
    if (encoder_.update(encoder_armed_ && !s.encoders_valid, t)) {
      inc(counters_.encoder_fault_events);
    }
    const bool encoder_fatal = encoder_consecutive_ >= config_.encoder_fatal_consecutive;
    if (encoder_fatal && !encoder_fatal_cause_) {
      inc(counters_.encoder_fatal_events);
      latch_fatal(kFatalEncoder);
    }
    encoder_fatal_cause_ = encoder_fatal;

    // The encoders' reference: a count that may be off is never an angle to align on; one off
    // by more than the limit (or unknown) is no angle to control with either.
    const bool unreferenced = encoder_armed_ && !s.encoders_referenced;
    if (encoder_reference_.update(unreferenced, t)) {
      inc(counters_.encoder_unreferenced_events);
    }
    // NaN counts as lost (the comparison is false).
    const bool lost =
        encoder_armed_ && !(s.encoder_uncertainty_rad <= config_.encoder_fatal_uncertainty_rad);
    if (lost && !reference_fatal_cause_) {
      inc(counters_.encoder_reference_fatal_events);
      latch_fatal(kFatalEncoderReference);
    }
    reference_fatal_cause_ = lost;
  }

  // The scheduler's stall verdict, every tick: a stalled loop is SAFE at its next tick.
  if (s.loop_stalled && !overrun_fatal_cause_) {
    inc(counters_.overrun_fatal_events);
    latch_fatal(kFatalOverrun);
  }
  overrun_fatal_cause_ = s.loop_stalled;

  static_cast<void>(sat_az_.update(s.torque_sat_az, t));
  static_cast<void>(sat_el_.update(s.torque_sat_el, t));
  if (s.torque_sat_az) {
    inc(counters_.torque_sat_az_ticks);
  }
  if (s.torque_sat_el) {
    inc(counters_.torque_sat_el_ticks);
  }
  refresh_flags(t);
}

void HealthMonitor::on_estimator(const EstimatorHealthSample& s) {
  const std::uint64_t t = clamp_time(last_est_ns_, s.now_ns);
  if (s.fused || s.gated) {
    const bool bad = s.gated || !std::isfinite(s.nis) || s.nis > config_.divergence_nis;
    bad_fusions_ = bad ? bad_fusions_ + 1 : 0;
  }
  bool sigma_bad = false;
  for (int i = 0; i < 3; ++i) {
    const double sigma = s.attitude_sigma_rad(i);
    sigma_bad =
        sigma_bad || !std::isfinite(sigma) || sigma < 0.0 || sigma > config_.max_attitude_sigma_rad;
  }
  const bool diverged =
      bad_fusions_ >= config_.divergence_consecutive || !s.covariance_healthy || sigma_bad;
  reactions_.estimator_realign = divergence_.update(diverged, t);
  if (reactions_.estimator_realign) {
    inc(counters_.divergence_events);
    bad_fusions_ = 0;  // the re-initialised filter gets N fresh fusions before the next request
  }
  refresh_flags(t);
}

void HealthMonitor::on_slow(const SlowHealthSample& s) {
  const std::uint64_t t = clamp_time(last_slow_ns_, s.now_ns);
  if (!have_slow_) {
    slow_start_ns_ = t;
  }

  // INS: silent from its last accepted sample (or from start if none), invalid if not silent
  // and a validity bit is clear. The age of the last sample is taken against the sample's own
  // now_ns (self-consistent even when the clock went back); a receive time after now reads as
  // age 0.
  const std::uint64_t ins_age_ns =
      s.ins_seen ? elapsed_ns(s.ins_last_rx_ns, s.now_ns) : elapsed_ns(slow_start_ns_, t);
  const bool silent = ins_age_ns > config_.ins_timeout_ns;
  const bool invalid = s.ins_seen && !silent && !(s.ins_attitude_valid && s.ins_rates_valid);
  if (ins_silent_.update(silent, t)) {
    inc(counters_.ins_silent_events);
  }
  if (ins_invalid_.update(invalid, t)) {
    inc(counters_.ins_invalid_events);
  }
  reactions_.estimator_coast = silent || invalid;

  bool ins_rej = false, can_rej = false, bus_off = false, overruns = false, dtg = false,
       enc = false, cmd = false;
  advance(s.ins_rejected_total, last_ins_rejected_, have_slow_, ins_rej);
  advance(s.can_rx_rejected_total, last_can_rejected_, have_slow_, can_rej);
  advance(s.bus_off_events, last_bus_off_, have_slow_, bus_off);
  advance(s.overruns_total, last_overruns_, have_slow_, overruns);
  advance(s.dtg_faults_total, last_dtg_faults_, have_slow_, dtg);
  advance(s.encoder_faults_total, last_encoder_faults_, have_slow_, enc);
  advance(s.commands_rejected_total, last_cmd_rejected_, have_slow_, cmd);
  have_slow_ = true;

  if (overrun_.update(overruns, t)) {
    inc(counters_.overrun_events);
  }

  // Bus-off: the state now, or a bus-off the hal counted since the last sample.
  const bool off_now = s.bus_state == hal::BusState::kBusOff;
  if (bus_off_.update(off_now || bus_off, t)) {
    inc(counters_.bus_off_events);
  }
  reactions_.can_recover = false;
  if (off_now) {
    if (!have_recover_ || elapsed_ns(last_recover_ns_, t) >= config_.bus_off_retry_ns) {
      reactions_.can_recover = true;
      have_recover_ = true;
      last_recover_ns_ = t;
      inc(counters_.bus_recover_requests);
    }
  } else {
    have_recover_ = false;
  }

  if (can_rx_.update(ins_rej || can_rej || s.bus_state == hal::BusState::kErrorPassive, t)) {
    inc(counters_.can_rx_error_events);
  }
  if (cmd_rejected_.update(cmd, t)) {
    inc(counters_.cmd_rejected_events);
  }

  // Faults the drivers counted that no inner tick reported (several frames in one poll):
  // a one-period pulse of the condition; the next inner tick sets the live state again.
  if (inner_drivers_ready_ && dtg && !dtg_seen_since_slow_ && dtg_.update(true, t)) {
    inc(counters_.dtg_fault_events);
  }
  if (inner_drivers_ready_ && encoder_armed_ && enc && !encoder_seen_since_slow_ &&
      encoder_.update(true, t)) {
    inc(counters_.encoder_fault_events);
  }
  dtg_seen_since_slow_ = false;
  encoder_seen_since_slow_ = false;
  refresh_flags(t);
}

void HealthMonitor::refresh_flags(std::uint64_t now_ns) {
  const std::uint64_t hold = config_.flag_hold_ns;
  flags_.ins_silent = ins_silent_.flag(now_ns, hold);
  flags_.ins_invalid = ins_invalid_.flag(now_ns, hold);
  flags_.dtg_fault = dtg_.flag(now_ns, hold);
  flags_.encoder_fault = encoder_.flag(now_ns, hold);
  flags_.encoder_unreferenced = encoder_reference_.flag(now_ns, hold);
  flags_.overrun = overrun_.flag(now_ns, hold);
  flags_.can_bus_off = bus_off_.flag(now_ns, hold);
  flags_.torque_sat_az = sat_az_.flag(now_ns, hold);
  flags_.torque_sat_el = sat_el_.flag(now_ns, hold);
  flags_.est_divergence = divergence_.flag(now_ns, hold);
  flags_.can_rx_errors = can_rx_.flag(now_ns, hold);
  flags_.cmd_rejected = cmd_rejected_.flag(now_ns, hold);
}

bool HealthMonitor::fatal_cause_active() const {
  return dtg_fatal_cause_ || encoder_fatal_cause_ || reference_fatal_cause_ || overrun_fatal_cause_;
}

void HealthMonitor::acknowledge_fatal() {
  if (reactions_.fatal && !fatal_cause_active()) {
    reactions_.fatal = false;
    reactions_.fatal_reason = nullptr;
    inc(counters_.fatal_acknowledged);
  }
}

}  // namespace gimbal::fw
