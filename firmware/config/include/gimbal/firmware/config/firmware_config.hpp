// Everything the firmware needs to start: the task rates, the overrun policy, the firmware's
// model of the gimbal, the estimator, fusion, guidance, health and driver settings
// (docs/firmware/app.md). Plain values with defaults that run the paper's scenario; the host
// builds it from TOML (tools/fw_config), the board from its config file, a bare-metal image
// from constants. validate() refuses an impossible config with the field and the reason.
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/control/gimbal_params.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/encoder/encoder_config.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/firmware/estimation/fusion_estimator.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/firmware/tune/tuning_run.hpp"
#include "gimbal/hal/result.hpp"

namespace gimbal::fw {

inline constexpr std::uint64_t kNsPerS = est::units::kNsPerS;

/// Task rates. The inner rate is the scheduler's tick; every other rate must divide it.
struct TaskRates {
  std::uint32_t inner_hz = 2000;     ///< DTG read, bias correction, guidance, PI, torque out
  std::uint32_t estimator_hz = 200;  ///< propagation, INS fusion, estimator-input frames
  std::uint32_t telemetry_hz = 50;   ///< GMB_Tlm* frames
  std::uint32_t health_hz = 10;      ///< slow health checks and their reactions
};

/// When the firmware saves its bias estimate for the next power-on (the bias store,
/// docs/firmware/store.md; the next start's prior: est::warm_start_prior, its model
/// est::WarmStartModel in [estimator]).
/// WarmStartPolicy::converged_sigma_rad_s at most (1e5 deg/h).
inline constexpr double kMaxWarmStartSigma_rad_s = 1e5 * est::units::kDegPerHour;

struct WarmStartPolicy {
  /// Converged: both DTG axes' bias sigma below this. A save needs it, the wall clock
  /// (hal::WallClock) and a DTG temperature.
  double converged_sigma_rad_s = 15.0 * est::units::kDegPerHour;
  /// The first save once converged, then one every save_period_s while it stays so; also one
  /// with each Save on CAN and one at an orderly end.
  double save_period_s = 600.0;
  bool operator==(const WarmStartPolicy&) const = default;
};

/// The DTG temperature model (fw::TemperatureModel; docs/estimator.md, "Temperature").
struct TemperaturePolicy {
  /// Learn the DTG's bias against its temperature and feed it forward.
  bool compensate = true;
  /// The bins must span this many kelvin before the model is applied.
  double min_span_k = 10.0;
  /// One observation per this period while the bias estimate has converged.
  double observe_period_s = 1.0;
  bool operator==(const TemperaturePolicy&) const = default;
};

struct FirmwareConfig {
  TaskRates rates;
  OverrunPolicy overrun_policy = OverrunPolicy::kSkip;
  std::uint32_t fatal_consecutive_overruns = 10;  ///< 0: never fatal
  /// A tick that wakes this late after its deadline is a stalled loop: fatal at once (0: never).
  /// 100 ms: the torques were held for 200 periods at 2 kHz, as long as the INS timeout.
  std::uint64_t fatal_tick_lateness_ns = 100'000'000;

  ctl::GimbalParams model;           ///< the firmware's model of the gimbal (eq. 29-31)
  ctl::StabilizerConfig controller;  ///< rate_hz is set from rates.inner_hz
  est::EkfConfig estimator;          ///< rate_hz is set from rates.estimator_hz
  FusionConfig fusion;               ///< step_period_ns is set from rates.estimator_hz
  GuidanceConfig guidance;
  HealthConfig health;
  TuneLimits tune;  ///< a tuning run's limits (TUNE, GMB_CmdTune)

  drivers::dtg::DtgDriverConfig dtg;  ///< its ODR must divide the inner rate
  drivers::encoder::EncoderDriverConfig encoders;
  drivers::can::RxConfig can_rx;

  /// While eq. (4) has no INS p, q (an INS silence), the roll rate of m misses the vehicle's
  /// part: the estimator is told so as white rate noise of this PSD on its x axis (rad^2/s;
  /// 1e-3 is a 0.1 rad/s roll-rate error with a 0.1 s correlation time), so that its roll
  /// covariance grows and the first INS sample after the silence passes the gate.
  double ins_outage_roll_rate_psd_rad2_s = 1e-3;
  /// When the scheduler skipped deadlines (an overrun), the inner loop held the last rates over
  /// the missed time tau while the gimbal went on moving. The attitude error that leaves is
  /// given to the estimator as variance on all three axes (StallErrorModel, stall_error.hpp):
  /// (a tau^2)^2 with a the sight line's RMS acceleration seen over the last
  /// missed_tick_accel_time_constant_s or the rate change across the stall, whichever is larger,
  /// at most missed_tick_accel_rad_s2 (the gimbal's torque limit over its inertia: 20 N m / 0.4
  /// kg m^2 = 50 rad/s^2 for the paper's sight), and the error at most missed_tick_max_error_rad
  /// per stall (the next INS fusions correct it). So a stall does not make the next fusions fail
  /// the gate, and a stabilized sight's stalls do not throw away what the filter knows.
  double missed_tick_accel_rad_s2 = 50.0;
  double missed_tick_max_error_rad = 0.02;
  double missed_tick_accel_time_constant_s = 0.5;
  double joint_rate_cutoff_hz = 20.0;         ///< encoder joint-rate low-pass (eq. 30's A' x)
  std::uint32_t can_rx_budget_per_tick = 16;  ///< frames read per inner tick at most
  bool publish_estimator_inputs = true;       ///< GMB_Est* frames at the estimator rate
  /// false: the estimator runs and reports, but the inner loop does not subtract its bias
  /// (the paper's Fig. 4 run).
  bool bias_correction = true;
  WarmStartPolicy warm_start{};
  TemperaturePolicy temperature{};
};

/// The first problem found: the config field and what is wrong with it (static strings).
struct ConfigProblem {
  const char* field = "";
  const char* message = "";
};

/// Copies the rates into the sub-configs that carry them (controller.rate_hz,
/// estimator.rate_hz, fusion.step_period_ns).
void apply_derived(FirmwareConfig& config);

/// Checks the rates against each other and against min_period_ns (the shortest period the
/// platform's clock keeps), then every sub-config. Call after apply_derived().
[[nodiscard]] gimbal::Result<void, ConfigProblem> validate(const FirmwareConfig& config,
                                                           std::uint64_t min_period_ns);

/// Inner ticks per DTG output sample (the DTG is read every that many ticks).
[[nodiscard]] std::uint32_t dtg_poll_divider(const FirmwareConfig& config);

}  // namespace gimbal::fw
