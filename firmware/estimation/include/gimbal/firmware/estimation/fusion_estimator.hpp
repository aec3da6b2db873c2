// INS latency compensation around the attitude and bias EKF: each INS
// attitude is fused at its validity time, on a delayed horizon kept in a bounded history, as
// PX4 EKF2 fuses delayed measurements (docs/firmware/estimation.md).
//
// Time: every time is in ns on the gimbal's monotonic clock (the simulated clock in
// simulation). The INS validity time must be on that base (docs/protocols/can.md, "Time
// base"); the caller converts it. Steps are given in increasing time.
//
// History: a fixed ring of the last history_steps estimator steps. Each entry holds the EKF as
// it was at the start of the step (the object is copied: no heap), the raw-rate increment of
// the step, the encoder angles at its end and the INS attitudes fused inside it. A late
// measurement valid at v, t_start < v <= t_end of step j, is fused by rolling back to the
// snapshot of step j, propagating the part (v - t_start) / (t_end - t_start) of the increment,
// fusing with the encoder angles interpolated to v, propagating the rest, and re-running steps
// j+1 .. last with their stored increments and their stored measurements (re-fused in validity
// order, so an out-of-order arrival is also exact). A measurement at the last step's time is
// fused directly (the same result, bit for bit, without replay).
//
// A measurement valid after the last step, by at most one step period (the INS frame arrived
// just after the tick), is kept (kDeferred, up to kMaxPending) and fused at its validity time
// inside the next propagate(); further ahead it is kBadInput (the time bases disagree).
//
// Gap rule: the estimator coasts through an INS silence (propagation
// only; with the default bias_state_tau_s = inf the bias estimate is constant). The first
// measurement valid more than gap_ns after the last fused one is fused attitude-only
// (est::AttitudeBiasEkf::update_attitude_only, bias rows of the gain zeroed): it re-anchors the
// sight-line attitude without moving the bias; bias estimation resumes with the next one. The
// innovation gate applies to it as to every fusion.
//
// Compensation off (the paper's way): every measurement is fused on arrival at the last step
// with the last encoder angles, whatever its validity time; nothing is replayed and nothing is
// too old. The gap rule applies in both modes.
//
// Portable core: no heap, no exceptions, no clock. The object is large (64.6 kB with
// kMaxHistorySteps = 64): give it static storage on the board.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>

#include "gimbal/estimator/ekf.hpp"
#include "gimbal/estimator/warm_start.hpp"
#include "gimbal/firmware/containers/fixed_ring.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw {

inline constexpr std::size_t kMaxHistorySteps = 64;
/// INS attitudes stored per step for the replay (INS rate up to 4x the estimator rate).
inline constexpr std::size_t kMaxFusionsPerStep = 4;
/// Measurements valid after the last step kept for the next propagate().
inline constexpr std::size_t kMaxPending = 4;

struct FusionConfig {
  bool latency_compensation = true;
  std::uint32_t history_steps = 32;  ///< 1 .. kMaxHistorySteps
  std::uint64_t step_period_ns = 5'000'000;
  /// A silence longer than this makes the next measurement "after a gap".
  std::uint64_t gap_ns = 500'000'000;
  bool operator==(const FusionConfig&) const = default;
};

/// INS Euler angles: C_n_b = R3(heading) R2(pitch) R1(roll).
struct InsAttitude {
  double roll_rad = 0;
  double pitch_rad = 0;
  double heading_rad = 0;
};

enum class FusionError : std::uint8_t {
  kBadEkfConfig,
  kBadHistory,     ///< history_steps not in 1 .. kMaxHistorySteps
  kBadPeriod,      ///< step_period_ns zero
  kBadGap,         ///< gap_ns shorter than one step period
  kNotConfigured,  ///< retune() before a successful configure()
};

enum class FuseVerdict : std::uint8_t {
  kFused,       ///< accepted by the filter
  kGated,       ///< refused by the innovation gate (or S not positive definite)
  kTooOld,      ///< valid before the oldest step of the history: nothing changed
  kNotAligned,  ///< align() has not been called
  kBadInput,    ///< not finite, too far ahead, or no room left in its step / the pending list
  kDeferred,    ///< valid after the last step: fused inside the next propagate()
};

struct FuseOutcome {
  FuseVerdict verdict = FuseVerdict::kBadInput;
  est::UpdateResult update{};
  std::uint64_t delay_ns = 0;  ///< last step time - validity (0 if valid after the last step)
  bool after_gap = false;      ///< fused attitude-only under the gap rule
};

struct FusionCounters {
  std::uint64_t fused = 0;
  std::uint64_t gated = 0;
  std::uint64_t too_old = 0;
  std::uint64_t bad_input = 0;
  std::uint64_t after_gap = 0;
  std::uint64_t replayed_steps = 0;
  std::uint64_t deferred = 0;
  std::uint64_t warm_priors = 0;          ///< alignments that started from a warm prior
  std::uint64_t warm_prior_rejected = 0;  ///< of those, priors the updates contradicted
};

/// After a warm start, the prior is checked at every update (est::AttitudeBiasEkf::
/// bias_prior_consistency): a warm axis whose estimate has moved from the prior by more than
/// kWarmCheckSigmas standard deviations of the movement the model predicts contradicts the
/// save, and the bias starts again from the cold prior (every axis: one save, one verdict).
/// The check ends when every warm axis's variance is below kWarmCheckDoneFraction of its
/// prior's (the updates then outweigh the prior) or after kWarmCheckMaxUpdates updates.
inline constexpr double kWarmCheckSigmas = 4.0;
inline constexpr double kWarmCheckDoneFraction = 0.25;
inline constexpr std::uint32_t kWarmCheckMaxUpdates = 12000;

class FusionEstimator {
 public:
  [[nodiscard]] gimbal::Result<void, FusionError> configure(const est::EkfConfig& ekf,
                                                            const FusionConfig& fusion);
  /// The EKF's noise model and gate changed on the running estimator: the estimate, the
  /// history and the deferred measurements are kept, and every step of the history replays
  /// with the new model from then on. Refused (the EKF's checks): unchanged.
  [[nodiscard]] gimbal::Result<void, FusionError> retune(const est::EkfConfig& ekf);
  /// Initial attitude (eq. 22) at time t_ns from an INS attitude and the encoder angles at that
  /// time; clears the history.
  [[nodiscard]] est::EkfStatus align(std::uint64_t t_ns, const InsAttitude& ins,
                                     const est::JointAngles& enc);
  /// The bias prior of the next align() (a warm start, est::warm_start_prior): used once, by
  /// the first alignment after it is set; later alignments start cold.
  void set_warm_prior(const est::BiasPrior& prior) {
    warm_prior_ = prior;
    have_warm_prior_ = true;
  }
  /// One estimator period ending at t_ns (> last_step_ns()): the raw-rate increment over it and
  /// the encoder angles at t_ns. Stores the step in the history, then fuses the deferred
  /// measurements it now covers (their outcomes: last_deferred_outcome(), counters()).
  [[nodiscard]] est::EkfStatus propagate(std::uint64_t t_ns, const est::RateIncrement& inc,
                                         const est::JointAngles& enc_at_t);
  /// An INS attitude valid at validity_ns (see the file comment).
  [[nodiscard]] FuseOutcome fuse(std::uint64_t validity_ns, const InsAttitude& ins);
  /// Operator bias reset. The history is cleared (a replay would undo the reset), so a
  /// measurement valid before the reset is then too old.
  void reset_bias();

  [[nodiscard]] bool aligned() const { return aligned_; }
  /// The estimate at the last step.
  [[nodiscard]] const est::AttitudeBiasEkf& ekf() const { return ekf_; }
  [[nodiscard]] const FusionCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint64_t last_step_ns() const { return last_step_ns_; }
  [[nodiscard]] const FusionConfig& config() const { return config_; }
  /// Steps held in the history (at most config().history_steps).
  [[nodiscard]] std::size_t history_size() const { return history_.size(); }
  /// Earliest validity time fusable now (a measurement valid before it is too old).
  [[nodiscard]] std::uint64_t horizon_ns() const;
  [[nodiscard]] const FuseOutcome& last_deferred_outcome() const { return last_deferred_; }

 private:
  est::BiasPrior warm_prior_{};
  bool have_warm_prior_ = false;
  std::uint32_t warm_check_left_ = 0;  ///< updates the check may still run; 0: not checking
  void warm_check(const FuseOutcome& out);
  struct StoredFusion {
    std::uint64_t validity_ns = 0;
    InsAttitude ins{};
    bool attitude_only = false;
  };
  struct Step {
    std::uint64_t t_start_ns = 0;
    std::uint64_t t_end_ns = 0;
    est::RateIncrement inc{};
    est::JointAngles enc_start{};
    est::JointAngles enc_end{};
    est::AttitudeBiasEkf start{};  ///< the estimate at t_start_ns
    std::array<StoredFusion, kMaxFusionsPerStep> fusions{};
    std::size_t n_fusions = 0;
  };
  struct Pending {
    std::uint64_t validity_ns = 0;
    InsAttitude ins{};
  };

  [[nodiscard]] Step& step(std::size_t i) { return history_[i]; }
  [[nodiscard]] FuseOutcome fuse_at_last_step(std::uint64_t validity_ns, const InsAttitude& ins,
                                              const est::JointAngles& enc);
  [[nodiscard]] FuseOutcome fuse_in_history(std::uint64_t validity_ns, const InsAttitude& ins);
  /// Re-runs steps first .. count_-1 from the snapshot of step first; returns the result of
  /// the fusion at (step first, index marked) if marked < kMaxFusionsPerStep.
  est::UpdateResult replay(std::size_t first, std::size_t marked);
  est::UpdateResult run_step(Step& s, std::size_t marked);
  void fuse_pending();
  [[nodiscard]] bool is_after_gap(std::uint64_t validity_ns) const;
  void count(FuseOutcome& out);

  FusionConfig config_{};
  est::AttitudeBiasEkf ekf_{};
  FixedRing<Step, kMaxHistorySteps> history_;
  FixedRing<Pending, kMaxPending> pending_;
  std::uint64_t last_step_ns_ = 0;
  std::uint64_t align_ns_ = 0;
  std::uint64_t last_fused_validity_ns_ = 0;
  est::JointAngles enc_last_{};
  FusionCounters counters_{};
  FuseOutcome last_deferred_{};
  bool configured_ = false;
  bool aligned_ = false;
};

}  // namespace gimbal::fw
