// The health monitor: every fault's detection, telemetry flag, event counter and reaction
// (docs/firmware/health.md holds the table: fault, detection, counter, flag, reaction,
// recovery).
//
// Pure logic: no clock reads (now_ns in every sample), no heap, no exceptions. Three entry
// points at three rates: on_inner() every inner tick (cheap), on_estimator() every estimator
// tick, on_slow() at the health rate (10 Hz). Each may be called in any order.
//
// Rules shared by every fault:
// - the *condition* is the live fault; the telemetry *flag* is the condition, held up for
//   flag_hold_ns after it clears so a 20 ms telemetry frame never misses a one-tick fault;
// - the *event counter* counts rising edges of the condition (one per episode), except the
//   torque-saturation counters, which count saturated inner ticks;
// - reactions follow the live condition (not the held flag); fatal is latched until
//   acknowledge_fatal() finds its cause gone;
// - time going backwards (now_ns below the last now_ns of the same entry point) is counted
//   (time_regressions()) and the sample is processed at that previous time, so holds and
//   retries never run backwards (the INS age within a slow sample uses its own now_ns; a
//   receive time after it is age 0); NaN or infinite values count as the bad case (a NaN NIS
//   is a failed fusion, a NaN or negative sigma is divergence).
#pragma once

#include <cstddef>
#include <cstdint>

#include "gimbal/drivers/can/telemetry_messages.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/hal/can_bus.hpp"

namespace gimbal::fw {

struct HealthConfig {
  std::uint64_t ins_timeout_ns = 100'000'000;
  std::uint32_t dtg_fatal_consecutive = 10;
  std::uint32_t encoder_fatal_consecutive = 20;
  /// An encoder count that may be off by more than this (a storm, lost events: unknown) is a
  /// joint angle the loop cannot use: fatal until a reference (the index) confirms the count.
  /// 0.5 deg: the dynamic inversion and the joint limits are still right within it.
  double encoder_fatal_uncertainty_rad = 0.008726646259971648;
  double divergence_nis = 30.0;
  std::uint32_t divergence_consecutive = 10;
  double max_attitude_sigma_rad = 0.05;
  std::uint64_t flag_hold_ns = est::units::kNsPerS;  ///< how long a transient flag stays up
  std::uint64_t bus_off_retry_ns = 100'000'000;
};

/// False for a zero consecutive count, a non-positive or non-finite NIS, sigma or encoder
/// uncertainty limit, a zero INS timeout.
[[nodiscard]] bool valid(const HealthConfig& c);

/// Every inner tick.
struct InnerHealthSample {
  std::uint64_t now_ns = 0;
  bool dtg_valid = false;                     ///< this tick's DTG sample accepted
  std::uint32_t dtg_consecutive_invalid = 0;  ///< DtgHealth::consecutive_faults
  bool encoders_valid = false;                ///< the three readings valid this tick
  bool torque_sat_az = false;
  bool torque_sat_el = false;
  /// False while the drivers are (re)starting (mode BOOT): DTG and encoder samples are then
  /// not judged and their consecutive counts restart. Encoder counting is further armed only
  /// by the first valid encoder sample after that (ALIGN legitimately waits for the index).
  bool drivers_ready = true;
  /// Every encoder's count is known exactly (EncoderReading::referenced).
  bool encoders_referenced = true;
  /// The largest angle any encoder's count may be off by (+inf: unknown).
  double encoder_uncertainty_rad = 0.0;
  /// The scheduler's live stall verdict (Scheduler::stalled()): consecutive overruns, or this
  /// tick woke later than the lateness limit.
  bool loop_stalled = false;
};

/// Every estimator tick; fused or gated tells whether an INS fusion was attempted.
struct EstimatorHealthSample {
  std::uint64_t now_ns = 0;
  bool fused = false;  ///< an INS measurement was fused this tick
  bool gated = false;  ///< an INS measurement was refused by the innovation gate
  double nis = 0.0;    ///< of the attempt (fused or gated)
  bool covariance_healthy = true;
  est::Vec3 attitude_sigma_rad = est::Vec3::Zero();
};

/// At the health rate (10 Hz). Totals are the drivers' and the scheduler's running counts.
struct SlowHealthSample {
  std::uint64_t now_ns = 0;
  bool ins_seen = false;             ///< at least one accepted INS sample since start
  std::uint64_t ins_last_rx_ns = 0;  ///< receive time of the last accepted INS sample
  bool ins_attitude_valid = false;
  bool ins_rates_valid = false;
  std::uint64_t ins_rejected_total = 0;
  std::uint64_t can_rx_rejected_total = 0;
  hal::BusState bus_state = hal::BusState::kErrorActive;
  std::uint64_t bus_off_events = 0;  ///< hal::CanCounters::bus_off_events
  std::uint64_t overruns_total = 0;
  std::uint64_t dtg_faults_total = 0;
  std::uint64_t encoder_faults_total = 0;
  std::uint64_t commands_rejected_total = 0;
};

/// The GMB_TlmStatus flags: one type with the message's (TlmStatus::health), so telemetry
/// carries them without a field-by-field copy.
using HealthFlags = drivers::can::StatusFlags;

struct HealthReactions {
  bool fatal = false;                  ///< latched -> SAFE (ModeConditions::fatal_fault)
  const char* fatal_reason = nullptr;  ///< the first cause, static string
  bool estimator_coast = false;        ///< INS silent or invalid: no fusion, biases frozen
  bool estimator_realign = false;      ///< one-shot: re-initialise from the next healthy INS
  bool can_recover = false;            ///< one-shot: call CanBus::recover()
};

struct HealthCounters {
  std::uint32_t ins_silent_events = 0;
  std::uint32_t ins_invalid_events = 0;
  std::uint32_t dtg_fault_events = 0;
  std::uint32_t dtg_fatal_events = 0;
  std::uint32_t encoder_fault_events = 0;
  std::uint32_t encoder_fatal_events = 0;
  std::uint32_t encoder_unreferenced_events = 0;  ///< a count became uncertain (episodes)
  std::uint32_t encoder_reference_fatal_events = 0;
  std::uint32_t overrun_events = 0;
  std::uint32_t overrun_fatal_events = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t bus_recover_requests = 0;
  std::uint32_t torque_sat_az_ticks = 0;
  std::uint32_t torque_sat_el_ticks = 0;
  std::uint32_t divergence_events = 0;
  std::uint32_t can_rx_error_events = 0;
  std::uint32_t cmd_rejected_events = 0;
  std::uint32_t fatal_acknowledged = 0;
  std::uint32_t time_regressions = 0;  ///< samples whose now_ns was below the previous one
};

/// Every counter of HealthCounters, in declaration order.
inline constexpr std::size_t kHealthCounterCount = 19;
static_assert(sizeof(HealthCounters) == kHealthCounterCount * sizeof(std::uint32_t),
              "a counter was added to HealthCounters: add it to for_each_counter() too");

/// Calls f(name, value) for every counter in declaration order, so a report or a log carries
/// them all (tests/firmware/health checks that none is left out).
template <class F>
void for_each_counter(const HealthCounters& c, F&& f) {
  f("ins_silent_events", c.ins_silent_events);
  f("ins_invalid_events", c.ins_invalid_events);
  f("dtg_fault_events", c.dtg_fault_events);
  f("dtg_fatal_events", c.dtg_fatal_events);
  f("encoder_fault_events", c.encoder_fault_events);
  f("encoder_fatal_events", c.encoder_fatal_events);
  f("encoder_unreferenced_events", c.encoder_unreferenced_events);
  f("encoder_reference_fatal_events", c.encoder_reference_fatal_events);
  f("overrun_events", c.overrun_events);
  f("overrun_fatal_events", c.overrun_fatal_events);
  f("bus_off_events", c.bus_off_events);
  f("bus_recover_requests", c.bus_recover_requests);
  f("torque_sat_az_ticks", c.torque_sat_az_ticks);
  f("torque_sat_el_ticks", c.torque_sat_el_ticks);
  f("divergence_events", c.divergence_events);
  f("can_rx_error_events", c.can_rx_error_events);
  f("cmd_rejected_events", c.cmd_rejected_events);
  f("fatal_acknowledged", c.fatal_acknowledged);
  f("time_regressions", c.time_regressions);
}

inline constexpr const char* kFatalDtg = "DTG: consecutive invalid samples";
inline constexpr const char* kFatalEncoder = "encoders: consecutive invalid samples";
inline constexpr const char* kFatalEncoderReference =
    "encoders: count lost, no reference to restore it";
inline constexpr const char* kFatalOverrun = "scheduler: the loop stalled or overran repeatedly";

class HealthMonitor {
 public:
  HealthMonitor() = default;

  /// Refuses an invalid config (keeps the old one) and returns false; resets on success.
  [[nodiscard]] bool configure(const HealthConfig& c);
  [[nodiscard]] const HealthConfig& config() const { return config_; }
  /// Everything cleared (flags, counters, latch); the INS timeout restarts at the next on_slow.
  void reset();

  /// DTG, encoders (validity, reference) and the scheduler's stall verdict: fatal at once.
  void on_inner(const InnerHealthSample& s);
  void on_estimator(const EstimatorHealthSample& s);
  void on_slow(const SlowHealthSample& s);

  [[nodiscard]] const HealthFlags& flags() const { return flags_; }
  [[nodiscard]] const HealthReactions& reactions() const { return reactions_; }
  [[nodiscard]] const HealthCounters& counters() const { return counters_; }

  /// True while a fatal cause is present now (DTG or encoder consecutive count at its limit, an
  /// encoder count lost, the scheduler's stall verdict set), latched or not.
  [[nodiscard]] bool fatal_cause_active() const;
  /// Clears the fatal latch if its cause is gone (else keeps it). Call it when the operator
  /// asks to leave SAFE, before ModeMachine::command() (which refuses while fatal is set).
  void acknowledge_fatal();
  /// Samples whose now_ns was below the previous one of the same entry point.
  [[nodiscard]] std::uint32_t time_regressions() const { return counters_.time_regressions; }

 private:
  /// One fault: live condition, the time it was last active, the event counter's edge.
  struct Fault {
    bool active = false;
    bool ever = false;
    std::uint64_t last_active_ns = 0;
    /// Returns true on a rising edge.
    bool update(bool now_active, std::uint64_t now_ns);
    [[nodiscard]] bool flag(std::uint64_t now_ns, std::uint64_t hold_ns) const;
  };

  [[nodiscard]] std::uint64_t clamp_time(std::uint64_t& last_ns, std::uint64_t now_ns);
  void latch_fatal(const char* reason);
  void refresh_flags(std::uint64_t now_ns);
  static void advance(std::uint64_t total, std::uint64_t& last_total, bool have, bool& grew);

  HealthConfig config_{};
  HealthFlags flags_{};
  HealthReactions reactions_{};
  HealthCounters counters_{};

  Fault ins_silent_, ins_invalid_, dtg_, encoder_, encoder_reference_, overrun_, bus_off_, sat_az_,
      sat_el_, divergence_, can_rx_, cmd_rejected_;

  std::uint64_t last_inner_ns_ = 0, last_est_ns_ = 0, last_slow_ns_ = 0;
  std::uint64_t slow_start_ns_ = 0;
  bool have_slow_ = false;
  std::uint32_t dtg_consecutive_ = 0;
  std::uint32_t encoder_consecutive_ = 0;
  bool encoder_armed_ = false;
  bool inner_drivers_ready_ = false;
  bool dtg_fatal_cause_ = false, encoder_fatal_cause_ = false, reference_fatal_cause_ = false,
       overrun_fatal_cause_ = false;
  bool dtg_seen_since_slow_ = false, encoder_seen_since_slow_ = false;
  std::uint32_t bad_fusions_ = 0;
  bool have_recover_ = false;
  std::uint64_t last_recover_ns_ = 0;
  std::uint64_t last_ins_rejected_ = 0, last_can_rejected_ = 0, last_bus_off_ = 0,
                last_overruns_ = 0, last_dtg_faults_ = 0, last_encoder_faults_ = 0,
                last_cmd_rejected_ = 0;
};

}  // namespace gimbal::fw
