// The closed-loop self-test: a shortened paper scenario (docs/mcu.md) that runs the firmware's
// own steps (fw::InnerLoopStep, fw::EstimatorStep) against the simulated world's plant, motion
// and sensor models (platform/sim/plant, platform/sim/models: portable libraries, linked by
// the MCU image too), and reports a summary. The same source
// builds for the host (gimbal-selftest) and for the Cortex-M7 image (gimbal-selftest.elf);
// tools/run-mcu-selftest compares the two summaries.
//
// Loop: the timing of platform/sim/closed_loop's run_closed_loop (its header lists the steps of
// an inner period), with the summary's figures computed here (no std::vector, no I/O).
//
// Memory: the constructor allocates (the motion profile's term lists, std::vector); run()
// does not, so the image builds the self-test, locks the heap, then runs it.
#pragma once

#include <cstdint>
#include <optional>

#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/attitude_measurement.hpp"
#include "gimbal/estimator/ekf.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/estimation/fusion_estimator.hpp"
#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::selftest {

struct SelftestConfig {
  double duration_s = 5.0;  ///< simulated seconds (the paper's runs are 120 s)
  std::uint64_t seed = 1;
  bool bias_estimation = true;
  double inner_rate_hz = 2000.0;
  double estimator_rate_hz = 200.0;
};

/// The run's figures (degrees, deg/h, N m). Printed by format_summary().
struct SelftestSummary {
  double sim_s = 0.0;
  std::uint64_t inner_steps = 0;
  double los_drift_az_deg = 0.0;  ///< inertial sight-line azimuth change * cos(el0), at the end
  double los_drift_el_deg = 0.0;
  double los_drift_total_deg = 0.0;
  double los_drift_max_deg = 0.0;
  double bias_est_x_deg_h = 0.0;  ///< the estimate at the end (m axes)
  double bias_est_y_deg_h = 0.0;
  double bias_est_z_deg_h = 0.0;
  double bias_true_y_deg_h = 0.0;  ///< the simulated DTG's bias at the end
  double bias_true_z_deg_h = 0.0;
  double bias_error_rms_y_deg_h = 0.0;  ///< over the second half of the run
  double bias_error_rms_z_deg_h = 0.0;
  double bias_sigma_y_deg_h = 0.0;  ///< the filter's 1-sigma at the end
  double bias_sigma_z_deg_h = 0.0;
  double att_err_deg = 0.0;  ///< |log(C_hat C_true^T)| at the end
  double last_nis = 0.0;
  double torque_rms_a_N_m = 0.0;
  double torque_rms_e_N_m = 0.0;
  double psi_m_deg = 0.0;  ///< the joints at the end
  double theta_m_deg = 0.0;
  std::uint64_t saturated_steps = 0;
  std::uint64_t ins_messages = 0;
  std::uint64_t updates_accepted = 0;
  std::uint64_t updates_rejected = 0;
  const char* failure = nullptr;  ///< what diverged or which check failed; nullptr: passed
};

/// The parts of an inner period the image times and measures the stack of.
/// kEstimatorStep: fw::EstimatorStep::step (the EKF propagate with its history and the fusion of
/// the INS attitudes received since the last step); kInnerStep: fw::InnerLoopStep::step.
enum class Section : std::uint8_t { kEstimatorStep, kInnerStep };

/// Optional instrumentation around each Section (the image's SysTick and stack probes).
class SectionProbe {
 public:
  virtual ~SectionProbe() = default;
  virtual void begin(Section s) = 0;
  virtual void end(Section s) = 0;
};

class ClosedLoopSelftest {
 public:
  explicit ClosedLoopSelftest(const SelftestConfig& config);
  ClosedLoopSelftest(const ClosedLoopSelftest&) = delete;
  ClosedLoopSelftest& operator=(const ClosedLoopSelftest&) = delete;

  /// Runs the scenario once (call once). No heap.
  [[nodiscard]] SelftestSummary run(SectionProbe* probe = nullptr);

  [[nodiscard]] const fw::FusionEstimator& estimator() const { return estimator_.fusion(); }
  /// The last INS measurement with its encoder angles and the last estimator increment (for the
  /// image's per-call figures on a copy of the filter).
  [[nodiscard]] const est::AttitudeMeasurement& last_measurement() const { return last_z_; }
  [[nodiscard]] const est::RateIncrement& last_increment() const { return last_inc_; }
  [[nodiscard]] const SelftestConfig& config() const { return config_; }

 private:
  SelftestConfig config_;
  sim::VehicleMotion motion_;
  sim::plant::GimbalDynamics dyn_;
  sim::DtgModel dtg_;
  sim::InsModel ins_;
  sim::EncoderModel encoders_;
  fw::InnerLoopStep loop_;
  fw::EstimatorStep estimator_;
  const char* setup_failure_ = nullptr;
  est::AttitudeMeasurement last_z_{};
  est::RateIncrement last_inc_{};
};

/// Writes the summary as "selftest.<key> = <value>" lines (values in a fixed scientific format
/// of 10 significant digits, the same on every platform: no printf), then "selftest: PASS" or
/// "selftest: FAIL (<why>)". write() takes NUL-terminated text.
void format_summary(const SelftestConfig& config, const SelftestSummary& s,
                    void (*write)(const char*));

/// Formats v as [-]d.ddddddddde[+-]xx (digits significant digits, 1..17) into out (at least 32
/// bytes); "nan", "inf", "-inf" as such. Returns out.
char* format_double(double v, char* out, int digits = 10);
/// Decimal digits of n into out (at least 21 bytes). Returns out.
char* format_u64(std::uint64_t n, char* out);

}  // namespace gimbal::selftest
