// The inner-loop step, once per inner tick (docs/architecture.md):
//
//   eq. (4)     p_m from the INS p, q (while fresh and valid), the encoders and the DTG's r_m;
//               raw w_m_0_m = [p_m, q_m, r_m]
//   increment   raw * dt into the estimator step's increment
//   correction  the estimated bias removed (eq. 26's coupling), once the estimator is aligned
//   joint rates the encoders' low-passed derivatives (eq. 30's A' x), and the turret's
//   guidance    the rate setpoint of the mode (STABILIZE, HOLD, SLEW, CAGE)
//   stabilizer  PI with dynamic inversion (eqs. 29-32) on the corrected q_m, r_m
//
// The world applies the torque: the firmware through its amplifiers, a model-level run to
// its plant. With the torque off, the stabilizer's integrators and guidance are reset and the
// output is zero torque.
//
// Every world calls this one step: the firmware's inner task, the model-level closed loop
// and the Cortex-M7 self-test.
//
// Portable: no heap, no clock (time comes in), no exceptions.
#pragma once

#include <cstdint>

#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "gimbal/firmware/ins/ins_input.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw {

struct InnerLoopConfig {
  ctl::StabilizerConfig controller{};
  ctl::LinearModel model{};  ///< the gimbal model the dynamic inversion uses
  GuidanceConfig guidance{};
  double joint_rate_cutoff_hz = ctl::kJointRateCutoff_hz;
  double sample_rate_hz = 2000.0;  ///< the inner rate (the joint-rate filters' sample rate)
};

enum class InnerLoopError : std::uint8_t {
  kStabilizer,  ///< the stabilizer refused its config or the model
  kGuidance,    ///< guidance refused its config
  kJointRates,  ///< the cutoff or the sample rate is not positive and finite
};

/// One tick's inputs.
struct InnerLoopInput {
  std::uint64_t dt_ns = 0;  ///< the time this tick stands for (more than a period after a skip)
  double time_s = 0.0;      ///< since start (guidance's hold reference)
  /// Attitude variance of the deadlines this tick stands for but missed (the increment's).
  double missed_var_rad2 = 0.0;
  double dtg_q_rad_s = 0.0;  ///< the DTG's rates (held between two valid samples)
  double dtg_r_rad_s = 0.0;
  est::JointAngles joints{};  ///< continuous encoder angles
  InsNow ins{};
  bool bias_correction = true;  ///< the config and the mode allow the correction
  bool torque_enabled = true;
  GuidanceMode mode = GuidanceMode::kStabilize;
  bool earth_fixed = false;
  double slew_q_rad_s = 0.0;
  double slew_r_rad_s = 0.0;
  double cage_psi_m_rad = 0.0;
  double cage_theta_m_rad = 0.0;
};

struct InnerLoopOutput {
  est::Vec3 raw_w_m_0_m_rad_s = est::Vec3::Zero();   ///< [p_m eq. 4, q_m, r_m]
  est::Vec3 loop_w_m_0_m_rad_s = est::Vec3::Zero();  ///< what the PI used (bias-corrected)
  ctl::JointRateEstimate joint_rates{};
  double psi_t_rate_rad_s = 0.0;
  RateSetpoint setpoint{};
  ctl::StabilizerOutput torque{};  ///< zero with the torque off
};

class InnerLoopStep {
 public:
  [[nodiscard]] gimbal::Result<void, InnerLoopError> configure(const InnerLoopConfig& config);
  /// New gains, limits or model on the running loop (ctl::Stabilizer::retune: bumpless when
  /// only the gains and limits changed). Refused: unchanged.
  [[nodiscard]] gimbal::Result<void, InnerLoopError> retune(const ctl::StabilizerConfig& controller,
                                                            const ctl::LinearModel& model);
  /// One tick; integrates raw * dt into estimator's increment and reads its estimate.
  [[nodiscard]] InnerLoopOutput step(const InnerLoopInput& in, EstimatorStep& estimator);

  [[nodiscard]] const Guidance& guidance() const { return guidance_; }

 private:
  ctl::Stabilizer stabilizer_;
  Guidance guidance_;
  ctl::JointRateFilter joint_rates_{ctl::kJointRateCutoff_hz, 2000.0};
  ctl::JointRateFilter turret_rate_{ctl::kJointRateCutoff_hz, 2000.0};
};

}  // namespace gimbal::fw
