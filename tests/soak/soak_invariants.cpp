#include "soak_invariants.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <utility>

namespace gimbal::soak {

namespace {

// report() latches, one per invariant that persists.
enum Latch : std::size_t {
  kNonFinite,
  kJoints,
  kLateness,
  kTelemetryRefused,
  kTelemetryStatus,
  kTelemetryJoints,
  kTelemetryUptime,
  kTelemetryCounters,
  kLatchCount
};

ViolationKind joint_kind(const TickObservation& o) {
  return !o.encoders_referenced ? ViolationKind::kAlignedUnreferenced
         : o.encoder_backlog    ? ViolationKind::kAlignedStaleReading
                                : ViolationKind::kOther;
}

bool running(fw::Mode m) {
  return m == fw::Mode::kAlign || m == fw::Mode::kStabilize || m == fw::Mode::kSlew ||
         m == fw::Mode::kCage;
}

std::size_t idx(FatalCause c) { return static_cast<std::size_t>(c); }

const char* name_of(FatalCause c) {
  switch (c) {
    case FatalCause::kDtg:
      return "the DTG";
    case FatalCause::kEncoder:
      return "the encoders";
    case FatalCause::kOverrun:
      return "the loop's overruns";
    case FatalCause::kOther:
      return "an unknown cause";
    case FatalCause::kNone:
      break;
  }
  return "no fatal cause";
}

}  // namespace

InvariantChecker::InvariantChecker(const FatalLimits& fatal, const CheckLimits& limits)
    : fatal_(fatal), limits_(limits) {
  static_assert(kLatchCount <= 16);
  condition_at_s_.fill(-1e300);
}

void InvariantChecker::add(double t_s, std::string what, ViolationKind kind) {
  ++violation_count_;
  if (violations_.size() < limits_.max_violations) {
    violations_.push_back({t_s, std::move(what), kind});
  }
}

void InvariantChecker::report(std::size_t latch, bool bad, double t_s, const std::string& what,
                              ViolationKind kind) {
  if (bad && !latched_[latch]) {
    add(t_s, what, kind);
  }
  latched_[latch] = bad;
}

void InvariantChecker::expire(Expectation& e, bool met, double t_s) {
  if (!e.armed) {
    return;
  }
  if (met) {
    e.armed = false;
  } else if (e.ticks_left == 0 || t_s > e.deadline_s + 1e-9) {
    e.armed = false;
    add(t_s, e.what);
  } else if (e.ticks_left > 0) {
    --e.ticks_left;
  }
}

void InvariantChecker::check(const TickObservation& o) {
  ++stats_.ticks;
  if (first_) {
    prev_mode_ = o.mode;
    boot_since_s_ = o.t_s;
  }
  check_state(o);
  check_fatal(o);
  check_safe_entry(o);
  check_recovery(o);
  check_counters(o);
  check_telemetry(o);
  if (o.mode == fw::Mode::kBoot && prev_mode_ != fw::Mode::kBoot) {
    boot_since_s_ = o.t_s;
  }
  prev_mode_ = o.mode;
  prev_dtg_run_ = o.dtg_bad_run;
  prev_storm_run_ = o.storm_run;
  prev_count_lost_ = o.encoder_storm || o.encoder_events_lost;
  first_ = false;
}

void InvariantChecker::check_state(const TickObservation& o) {
  report(kNonFinite, o.non_finite != nullptr, o.t_s,
         fmt::format("non-finite {} in the firmware's state",
                     o.non_finite != nullptr ? o.non_finite : ""));
  const bool judged = o.aligned && o.encoders_valid;
  stats_.outside_envelope_ticks += o.in_envelope ? 0U : 1U;
  if (judged) {
    stats_.aligned_s += fatal_.inner_period_s;
    stats_.undetected_ticks +=
        o.undetected_joint_error_counts > limits_.joint_tolerance_counts ? 1U : 0U;
  }
  const bool off = judged && o.joint_error_counts > limits_.joint_tolerance_counts;
  // Told apart: the firmware knew its count was unreferenced; its reading was behind the
  // edges still queued (a poll that stopped at its event limit).
  const ViolationKind kind = joint_kind(o);
  const char* why = kind == ViolationKind::kAlignedUnreferenced
                        ? "; its own encoder count unreferenced"
                        : (kind == ViolationKind::kAlignedStaleReading
                               ? "; edge events still queued after its poll"
                               : "");
  report(kJoints, off, o.t_s,
         fmt::format("aligned with a joint angle {:.1f} counts from the truth (tolerance {:.1f}){}",
                     o.joint_error_counts, limits_.joint_tolerance_counts, why),
         kind);
  report(kLateness, o.lateness_ns > o.stall_ns, o.t_s,
         fmt::format("tick woke {} ns late with a CPU stall of {} ns", o.lateness_ns, o.stall_ns));
}

void InvariantChecker::check_fatal(const TickObservation& o) {
  overrun_run_ = o.stall_ns > o.period_ns ? overrun_run_ + 1U : 0U;
  const bool stall = fatal_.stall_lateness_ns != 0 && o.stall_ns > fatal_.stall_lateness_ns;
  struct Condition {
    FatalCause cause;
    std::uint32_t run;  ///< for the report: the run so far
    bool holds;         ///< the condition is met now
    bool onset;         ///< ... and was not at the last tick
    int ticks;          ///< SAFE due this many ticks after this one
    std::string what;
  };
  const std::array<Condition, 5> conditions = {{
      {FatalCause::kDtg, o.dtg_bad_run, o.dtg_bad_run >= fatal_.dtg_consecutive,
       prev_dtg_run_ < fatal_.dtg_consecutive, 0,
       fmt::format("{} bad DTG frames in a row", fatal_.dtg_consecutive)},
      {FatalCause::kEncoder, o.storm_run, o.encoder_storm || o.encoder_events_lost,
       !prev_count_lost_, 0, "an encoder storm or lost edge events (the count is lost)"},
      {FatalCause::kEncoder, o.storm_run, o.storm_run >= fatal_.encoder_consecutive,
       prev_storm_run_ < fatal_.encoder_consecutive, 0,
       fmt::format("{} encoder storm ticks in a row", fatal_.encoder_consecutive)},
      {FatalCause::kOverrun, overrun_run_, overrun_run_ >= fatal_.overrun_consecutive,
       overrun_run_ == fatal_.overrun_consecutive, 1,
       fmt::format("{} overrunning ticks in a row", fatal_.overrun_consecutive)},
      {FatalCause::kOverrun, overrun_run_, stall, true, 0,
       fmt::format("a tick woken {:.1f} ms late", static_cast<double>(o.stall_ns) * 1e-6)},
  }};
  if (o.encoder_overspeed) {
    condition_at_s_[idx(FatalCause::kEncoder)] = o.t_s;  // a real storm: may be SAFE, not must
  }
  for (std::size_t k = 0; k < conditions.size(); ++k) {
    const Condition& c = conditions[k];
    const std::size_t i = idx(c.cause);
    longest_run_[i] = std::max(longest_run_[i], c.run);
    if (c.holds) {
      condition_at_s_[i] = o.t_s;
    }
    if (c.holds && c.onset && running(prev_mode_)) {
      ++stats_.fatal_conditions;
      safe_due_[k] = {true, 1e300, c.ticks,
                      fmt::format("no SAFE by the {} tick after {} (from {:.4f} s)",
                                  c.ticks == 0 ? "same" : "next", c.what, o.t_s)};
    }
    expire(safe_due_[k], o.mode == fw::Mode::kSafe, o.t_s);
  }
}

void InvariantChecker::check_safe_entry(const TickObservation& o) {
  if (o.mode != fw::Mode::kSafe || prev_mode_ == fw::Mode::kSafe || first_) {
    return;
  }
  ++stats_.safe_entries;
  ++stats_.safe_by_cause[idx(o.fatal)];
  if (o.fatal == FatalCause::kNone || o.fatal == FatalCause::kOther) {
    const bool boot_timeout = o.boot_timeout && prev_mode_ == fw::Mode::kBoot &&
                              o.t_s - boot_since_s_ >= fatal_.boot_timeout_s - 1e-6;
    if (!boot_timeout) {
      add(o.t_s, fmt::format("SAFE without a documented fatal condition (reason: {})",
                             o.fatal_reason != nullptr ? o.fatal_reason : "none"));
    }
  } else {
    const std::size_t i = idx(o.fatal);
    const double window = limits_.condition_window_s;
    if (o.t_s - condition_at_s_[i] > window) {
      add(o.t_s, fmt::format("SAFE for {} without its documented condition in the {:.0f} ms "
                             "before (longest run since the last SAFE {}; reason: {})",
                             name_of(o.fatal), window * 1e3, longest_run_[i],
                             o.fatal_reason != nullptr ? o.fatal_reason : "none"));
    }
  }
  longest_run_.fill(0);
}

void InvariantChecker::check_recovery(const TickObservation& o) {
  if (stabilize_due_.armed && !o.quiet) {
    stabilize_due_.armed = false;  // a new fault: the recovery is not owed any more
  }
  if (stabilize_due_.armed && o.mode == fw::Mode::kStabilize) {
    ++stats_.recoveries;
    stats_.max_recovery_s = std::max(stats_.max_recovery_s, o.t_s - align_at_s_);
  }
  expire(stabilize_due_, o.mode == fw::Mode::kStabilize, o.t_s);
  if (o.align_commanded && o.quiet && !o.encoders_referenced) {
    ++stats_.unrecoverable_aligns;  // nothing owed: no index on this board to restore the count
  }
  if (o.align_commanded && o.quiet && o.encoders_referenced && !stabilize_due_.armed) {
    align_at_s_ = o.t_s;
    stabilize_due_ = {true, o.t_s + limits_.recovery_s, -1,
                      fmt::format("no STABILIZE within {:.0f} ms of ModeReq = Align with the "
                                  "cause gone (sent at {:.4f} s, SAFE reason: {})",
                                  limits_.recovery_s * 1e3, o.t_s,
                                  o.fatal_reason != nullptr ? o.fatal_reason : "none")};
  }
}

void InvariantChecker::check_counters(const TickObservation& o) {
  if (prev_counters_.size() == o.counters.size()) {
    for (std::size_t i = 0; i < o.counters.size(); ++i) {
      if (o.counters[i].value < prev_counters_[i].value) {
        add(o.t_s, fmt::format("counter {} went back from {} to {}", o.counters[i].name,
                               prev_counters_[i].value, o.counters[i].value));
      }
    }
  }
  prev_counters_ = o.counters;
}

void InvariantChecker::check_telemetry(const TickObservation& o) {
  const TelemetryView& v = o.telemetry;
  report(kTelemetryRefused, v.refused > 0, o.t_s,
         fmt::format("{} telemetry frames refused by the host ({})", v.refused, v.refused_why));
  // The rest is judged on the ticks its frames arrive (every 20 ms); the latches hold between.
  if (v.status) {
    const bool wrong = v.mode != static_cast<std::uint32_t>(o.mode) || v.aligned != o.aligned;
    report(kTelemetryStatus, wrong, o.t_s,
           fmt::format("telemetry says mode {} aligned {}, the firmware is in {} aligned {}",
                       v.mode, v.aligned, static_cast<unsigned>(o.mode), o.aligned));
  }
  if (v.joints && v.status) {
    const bool judged = v.aligned && !v.encoder_fault && o.in_envelope;
    const double tol = limits_.joint_tolerance_counts + limits_.telemetry_joint_lsb_counts;
    report(kTelemetryJoints, judged && v.joint_error_counts > tol, o.t_s,
           fmt::format("telemetry joint angle {:.1f} counts from the truth while aligned",
                       v.joint_error_counts),
           joint_kind(o));
  }
  if (v.status) {
    report(kTelemetryUptime, have_uptime_ && v.uptime_s < prev_uptime_s_, o.t_s,
           fmt::format("telemetry uptime went back from {} to {} s", prev_uptime_s_, v.uptime_s));
    have_uptime_ = true;
    prev_uptime_s_ = v.uptime_s;
  }
  if (v.faults) {
    static constexpr std::array<const char*, 6> kNames = {"DtgFaultCount",  "EncoderFaultCount",
                                                          "InsRejectCount", "CanRxRejectCount",
                                                          "OverrunCount",   "BusOffCount"};
    std::string wrong;
    for (const std::size_t i : kJudgedFaultCounts) {
      // Sent during the tick: the total then was between last tick's and this tick's.
      const std::uint64_t lo = first_ ? o.fault_totals[i] : prev_fault_totals_[i];
      const std::uint64_t grew = o.fault_totals[i] - std::min(lo, o.fault_totals[i]);
      const std::uint64_t ahead = (v.fault_counts[i] - lo) & 0xFFU;
      if (grew < 255U && ahead > grew) {
        wrong = fmt::format("telemetry {} is {}, the firmware's total was {} to {}", kNames[i],
                            v.fault_counts[i], lo, o.fault_totals[i]);
      }
    }
    report(kTelemetryCounters, !wrong.empty(), o.t_s, wrong);
  }
  prev_fault_totals_ = o.fault_totals;
}

}  // namespace gimbal::soak
