// The estimator step: the fusion estimator and the bookkeeping of what it propagates.
//
// Between two steps the inner loop integrates its raw rates (eq. 4's p_m, the DTG's q_m, r_m)
// into one increment, with the time it covers and the share of ticks without INS p, q. At a
// step the estimator either aligns (ALIGN: the newest INS attitude and the encoders of now)
// or propagates the increment and fuses each INS attitude received since the last step at its
// validity time, with the health monitor's divergence rule after every fusion.
//
// Every world calls this one step: the firmware's estimator task, the model-level closed loop,
// the Cortex-M7 self-test and `gimbal-replay estimator`, which builds its increment from the
// recorded GMB_Est* frames instead (docs/architecture.md).
//
// Portable: no heap, no clock (times come in), no exceptions.
#pragma once

#include <cstdint>
#include <span>

#include "gimbal/estimator/ekf.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/estimation/fusion_estimator.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"

namespace gimbal::fw {

/// One INS attitude for the estimator: its Euler angles, when they were true and when they
/// were received (both on the estimator's ns time base).
struct InsFix {
  InsAttitude attitude{};
  std::uint64_t validity_ns = 0;
  std::uint64_t rx_ns = 0;
};

struct EstimatorStepConfig {
  est::EkfConfig ekf{};
  FusionConfig fusion{};
  /// White rate noise (rad^2/s) on eq. (4)'s roll axis, weighted by the share of the step's
  /// inner ticks that had no INS p, q: the covariance grows with the roll error it cannot see.
  double ins_outage_roll_rate_psd_rad2_s = 0.0;
};

/// What a step may use besides the increment and the fixes.
struct EstimatorStepContext {
  est::JointAngles encoders{};  ///< continuous joint angles at the step's time
  /// ALIGN may take a fix: the encoders are valid and referenced, the INS is not coasted.
  bool may_align = true;
  /// Fixes may be fused: the INS is not coasted.
  bool may_fuse = true;
};

/// What one step did.
struct EstimatorStepResult {
  bool aligned = false;     ///< ALIGN took a fix in this step
  bool propagated = false;  ///< the increment was propagated (aligned before this step)
  est::EkfStatus propagate_status = est::EkfStatus::kOk;
  std::uint32_t fused = 0;          ///< fixes fused
  std::uint32_t gated = 0;          ///< fixes the innovation gate refused
  std::uint32_t tried = 0;          ///< fixes handed to the fusion
  double nis_last_tried = 0.0;      ///< of the last fix tried (0 for one the fusion did not test)
  double nis_last_decided = 0.0;    ///< of the last fix fused or gated (0: none)
  bool divergence_realign = false;  ///< the health monitor's divergence rule asked for ALIGN
  /// The last fix taken (aligned on or tried); 0 when none.
  std::uint64_t fix_validity_ns = 0;
  std::uint64_t fix_rx_ns = 0;
};

class EstimatorStep {
 public:
  /// Configures the EKF and the fusion, drops the increment and requests ALIGN; false when
  /// either refuses its config (then the step stays unconfigured).
  [[nodiscard]] bool configure(const EstimatorStepConfig& config);
  /// The EKF's noise model and gate changed (FusionEstimator::retune): the estimate kept.
  [[nodiscard]] bool retune(const est::EkfConfig& ekf);

  // The inner loop's side.

  /// Adds raw * dt to the increment. ins_rates: eq. (4) had INS p, q this tick;
  /// missed_var_rad2: the attitude variance of the deadlines this tick stands for but missed.
  void integrate(const est::Vec3& raw_w_m_0_m_rad_s, std::uint64_t dt_ns, bool ins_rates,
                 double missed_var_rad2 = 0.0);
  [[nodiscard]] const est::Vec3& increment_rad() const { return increment_rad_; }
  [[nodiscard]] std::uint64_t increment_dt_ns() const { return dt_ns_; }
  /// The increment since the last take, with the outage and stall noise; clears it.
  [[nodiscard]] est::RateIncrement take_increment(double theta_m_rad);

  // The step.

  /// ALIGN from the newest fix (when requested or never aligned), else propagate inc and fuse
  /// every fix in order. health: its on_estimator() after each fusion; a divergence verdict
  /// requests ALIGN and ends the step's fusions (nullptr: no health rule).
  [[nodiscard]] EstimatorStepResult step(std::uint64_t step_ns, const est::RateIncrement& inc,
                                         const EstimatorStepContext& ctx,
                                         std::span<const InsFix> fixes, HealthMonitor* health);
  /// ALIGN now on one fix (a world that aligns on the fix's arrival) and clears the increment.
  [[nodiscard]] est::EkfStatus align_now(std::uint64_t t_ns, const InsFix& fix,
                                         const est::JointAngles& encoders);

  /// The next step aligns again (the joint angles or the attitude can no longer be trusted).
  void request_align() { align_requested_ = true; }
  [[nodiscard]] bool align_requested() const { return align_requested_; }
  /// Aligned, and no ALIGN pending: the attitude is the filter's.
  [[nodiscard]] bool aligned() const { return fusion_.aligned() && !align_requested_; }
  void reset_bias() { fusion_.reset_bias(); }
  /// The warm start's prior for the first alignment (FusionEstimator::set_warm_prior).
  void set_warm_prior(const est::BiasPrior& prior) { fusion_.set_warm_prior(prior); }

  [[nodiscard]] const FusionEstimator& fusion() const { return fusion_; }
  [[nodiscard]] const est::AttitudeBiasEkf& ekf() const { return fusion_.ekf(); }
  [[nodiscard]] std::uint64_t aligns() const { return aligns_; }

 private:
  void clear_increment();

  EstimatorStepConfig config_{};
  FusionEstimator fusion_;
  bool align_requested_ = true;
  std::uint64_t aligns_ = 0;
  // The increment since the last step.
  est::Vec3 increment_rad_ = est::Vec3::Zero();
  std::uint64_t dt_ns_ = 0;
  double missed_var_rad2_ = 0.0;
  std::uint32_t ticks_ = 0;
  std::uint32_t ticks_without_ins_rates_ = 0;
};

}  // namespace gimbal::fw
