// The fault soak's invariants (docs/firmware/faults.md, "Soak"), checked at every tick on a
// TickObservation: plain data taken from the firmware, its telemetry and the board's truth
// (soak_observe.hpp), so a test can also feed the checker made-up ticks.
//
//  1. nothing non-finite in the firmware's state (estimator, inner loop, last NIS);
//  2. whenever the firmware says aligned with a valid encoder reading, each joint angle within
//     joint_tolerance_counts (one count: the decoder reads the cell centre) of the truth; the
//     same for the joints in its telemetry (plus the DBC's resolution; only inside the stops,
//     where the DBC's elevation range holds). A joint whose injected disturbance the decoder
//     has not flagged is not judged (an error no firmware could know of); those ticks are
//     counted (CheckStats::undetected_ticks);
//  3. SAFE within the documented time of every fatal condition (docs/firmware/health.md),
//     judged from the truth (what the devices were made to do) while the firmware runs (ALIGN,
//     STABILIZE, SLEW, CAGE): dtg_consecutive bad DTG frames in a row (SAFE at that tick); an
//     encoder storm or edges lost by the source (the count is lost: SAFE at that tick;
//     encoder_consecutive storm ticks in a row, the invalid-readings rule: also at the tick; a
//     joint truly faster than the decoder's max speed is a storm too, accepted as a cause but
//     not required, the decoder's margin may let it pass); overrun_consecutive overrunning
//     ticks in a row (SAFE at the tick after); a tick woken more than stall_lateness_ns late
//     (SAFE at that tick); and no SAFE without such a condition in the condition_window_s
//     before it (or the boot timeout);
//  4. recovery: after the host's ModeReq = Align with the cause gone (the tick is quiet: no
//     fault active or pending, the DTG's frames good, no joint faster than the decoder's limit
//     and all inside the mechanical stops; and the firmware's encoder counts referenced: on a
//     board without index a lost count never comes back, docs/firmware/health.md), STABILIZE
//     within recovery_s, unless the tick stops being quiet meanwhile;
//  5. no counter goes backwards (firmware, health, fusion, scheduler, CAN receiver totals, the
//     telemetry's uptime), and the telemetry's fault counts are the low bytes of the firmware's
//     totals (as they stood during the tick: between the last tick's and this one's);
//  6. each tick's wake-up lateness at most the CPU stall injected on it (lock-step: none else);
//  7. telemetry: every frame the host receives passes its checks (CRC, length, counter, DBC
//     range; counter gaps allowed: frames lost to bus-off), and the status it reports is the
//     firmware's (mode, aligned).
// A violation that persists is reported once, at its first tick, until it clears.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gimbal/firmware/modes/mode_machine.hpp"

namespace gimbal::soak {

/// The documented fatal conditions (the firmware's config holds the counts).
struct FatalLimits {
  std::uint32_t dtg_consecutive = 10;
  std::uint32_t encoder_consecutive = 20;
  std::uint32_t overrun_consecutive = 10;
  std::uint64_t stall_lateness_ns = 100'000'000;  ///< a wake-up this late is a stall; 0: never
  double inner_period_s = 0.0005;
  double boot_timeout_s = 10.0;
};

struct CheckLimits {
  double recovery_s = 0.5;  ///< Align with the cause gone -> STABILIZE
  double joint_tolerance_counts = 1.0;
  double telemetry_joint_lsb_counts = 1.0;  ///< the DBC angle's LSB (2 pi / 2^16) is 0.6 counts
  double condition_window_s = 0.25;         ///< how long before a SAFE its condition may have been
  std::size_t max_violations = 50;          ///< kept (all are counted)
};

enum class FatalCause : std::uint8_t { kNone, kDtg, kEncoder, kOverrun, kOther };
inline constexpr std::size_t kFatalCauses = 5;

struct Counter {
  const char* name = "";
  std::uint64_t value = 0;
};

struct TelemetryView {
  std::uint32_t refused = 0;  ///< frames refused this tick (CRC, length, counter, range)
  const char* refused_why = "";
  bool status = false;  ///< a GMB_TlmStatus arrived this tick:
  std::uint32_t mode = 0;
  bool aligned = false;
  bool encoder_fault = false;
  std::uint32_t uptime_s = 0;
  bool joints = false;              ///< a GMB_TlmJoints arrived this tick:
  double joint_error_counts = 0.0;  ///< largest |telemetry - truth| of the three, counts
  bool faults = false;              ///< a GMB_TlmFaults arrived this tick:
  std::array<std::uint32_t, 6> fault_counts{};  ///< modulo 256
};

/// GMB_TlmFaults' counts that the firmware's own totals give (InsRejectCount is refreshed at
/// the health rate only: not judged): DTG fault events, encoder fault events, CAN receiver
/// rejections, overruns, bus-off events.
inline constexpr std::array<std::size_t, 5> kJudgedFaultCounts = {0, 1, 3, 4, 5};

struct TickObservation {
  double t_s = 0.0;
  fw::Mode mode = fw::Mode::kBoot;
  bool aligned = false;
  bool encoders_valid = false;
  bool encoders_referenced = true;       ///< every count known since its reference
  bool encoder_backlog = false;          ///< edge events still queued after the tick's poll
  FatalCause fatal = FatalCause::kNone;  ///< the health monitor's first cause while latched
  const char* fatal_reason = nullptr;
  bool boot_timeout = false;         ///< the last mode transition was the boot timeout
  const char* non_finite = nullptr;  ///< the first non-finite value of the state; null: none
  double joint_error_counts = 0.0;   ///< largest |firmware - truth| of the three joints, counts
  /// ... of the joints whose injected disturbance the decoder has not flagged (yet): a count
  /// error nothing could know of (four edges lost in a row leave no illegal transition).
  double undetected_joint_error_counts = 0.0;
  std::uint64_t lateness_ns = 0;  ///< this tick's wake-up lateness
  std::uint64_t stall_ns = 0;     ///< the CPU stall injected on this tick
  std::uint64_t period_ns = 500'000;
  std::uint32_t dtg_bad_run = 0;     ///< DTG frames in a row the device sent faulted
  std::uint32_t storm_run = 0;       ///< encoder steps in a row that carried a storm
  bool encoder_storm = false;        ///< a storm reached the decoder this tick (the world's steps)
  bool encoder_events_lost = false;  ///< the edge source dropped events this tick (its queue)
  bool encoder_overspeed = false;    ///< a joint truly turns faster than the decoder's limit
  /// The true joints inside the gimbal's mechanical range (fw::ModeConfig's stops: elevation
  /// -20..+60 deg, azimuth +-170 deg). The simulated plant has no stops: with the torques off
  /// (SAFE) the gimbal can swing past them, where the real one would rest on a stop.
  bool in_envelope = true;
  /// The firmware's totals behind GMB_TlmFaults (same order; index 2 unused).
  std::array<std::uint64_t, 6> fault_totals{};
  std::vector<Counter> counters;  ///< the same names in the same order every tick
  TelemetryView telemetry;
  bool quiet = false;            ///< no fault active, pending or due within recovery_s
  bool align_commanded = false;  ///< the host sent ModeReq = Align on this tick
};

/// What a violation is, where it is one of a kind the soak tells apart (the joint-angle rule:
/// the firmware's own encoder count was unreferenced, or its reading behind the edges still
/// queued; docs/firmware/faults.md lists the ones open).
enum class ViolationKind : std::uint8_t { kOther, kAlignedUnreferenced, kAlignedStaleReading };

struct Violation {
  double t_s = 0.0;
  std::string what;
  ViolationKind kind = ViolationKind::kOther;
};

struct CheckStats {
  std::uint64_t ticks = 0;
  std::uint64_t safe_entries = 0;
  std::array<std::uint64_t, 5> safe_by_cause{};  ///< FatalCause order
  std::uint64_t fatal_conditions = 0;            ///< conditions that required SAFE
  std::uint64_t recoveries = 0;                  ///< STABILIZE reached after an Align
  std::uint64_t unrecoverable_aligns = 0;        ///< Aligns owed nothing: a count lost (no index)
  double max_recovery_s = 0.0;
  double aligned_s = 0.0;              ///< time the firmware said aligned (the joint check ran)
  std::uint64_t undetected_ticks = 0;  ///< aligned ticks with an undetected count error
  std::uint64_t outside_envelope_ticks = 0;  ///< ticks with the true joints past the stops
};

class InvariantChecker {
 public:
  explicit InvariantChecker(const FatalLimits& fatal, const CheckLimits& limits = {});

  void check(const TickObservation& o);

  [[nodiscard]] const std::vector<Violation>& violations() const { return violations_; }
  [[nodiscard]] std::uint64_t violation_count() const { return violation_count_; }
  [[nodiscard]] const CheckStats& stats() const { return stats_; }

 private:
  /// A condition that must bring SAFE (or STABILIZE) by a deadline: a time, or a number of
  /// ticks after this one (0: this tick), whichever comes first.
  struct Expectation {
    bool armed = false;
    double deadline_s = 0.0;
    int ticks_left = -1;  ///< -1: the time alone
    std::string what;
  };
  void add(double t_s, std::string what, ViolationKind kind = ViolationKind::kOther);
  /// Reports `what` at its first tick while `bad` holds, again only after it cleared.
  void report(std::size_t latch, bool bad, double t_s, const std::string& what,
              ViolationKind kind = ViolationKind::kOther);
  void check_state(const TickObservation& o);
  void check_fatal(const TickObservation& o);
  void check_safe_entry(const TickObservation& o);
  void check_recovery(const TickObservation& o);
  void check_counters(const TickObservation& o);
  void check_telemetry(const TickObservation& o);
  void expire(Expectation& e, bool met, double t_s);

  FatalLimits fatal_;
  CheckLimits limits_;
  std::vector<Violation> violations_;
  std::uint64_t violation_count_ = 0;
  CheckStats stats_{};
  std::array<bool, 16> latched_{};
  bool first_ = true;
  fw::Mode prev_mode_ = fw::Mode::kBoot;
  double boot_since_s_ = 0.0;
  std::uint32_t prev_dtg_run_ = 0;
  std::uint32_t prev_storm_run_ = 0;
  bool prev_count_lost_ = false;
  std::uint32_t overrun_run_ = 0;
  std::array<double, kFatalCauses> condition_at_s_{};  ///< last time a cause's condition held
  std::array<std::uint32_t, kFatalCauses> longest_run_{};
  std::array<Expectation, 5> safe_due_{};  ///< per condition of check_fatal()
  Expectation stabilize_due_{};
  double align_at_s_ = 0.0;
  std::vector<Counter> prev_counters_;
  bool have_uptime_ = false;
  std::uint32_t prev_uptime_s_ = 0;
  std::array<std::uint64_t, 6> prev_fault_totals_{};
};

}  // namespace gimbal::soak
