// A tuning run on one axis (docs/tuning.md): while the mode machine is in TUNE, the firmware
// asks step() each inner tick for the excitation to add to that axis's torque command, and
// step() watches the hard limits:
//   - the axis's torque command with the excitation above max_torque_N_m,
//   - its joint rate above max_joint_rate_rad_s,
//   - its joint angle more than max_excursion_rad from where the run started;
// the first one reached aborts the run (its cause kept and counted), and the firmware takes
// TUNE back to its base mode. A run whose excitation has ended reports done.
//
// A request is refused before anything changes: an amplitude or a duration above the limits,
// an excitation its own configure() refuses (band, duration, taper: ctl::Excitation), or a run
// already going. Portable core: no heap, no clock, no exceptions.
#pragma once

#include <cstdint>

#include "gimbal/control/excitation.hpp"

namespace gimbal::fw {

struct TuneLimits {
  double max_amplitude_N_m = 2.0;
  double max_duration_s = 120.0;
  double max_torque_N_m = 10.0;
  double max_joint_rate_rad_s = 1.0;
  double max_excursion_rad = 0.08726646259971647;  ///< 5 deg
  double taper_s = 0.5;                            ///< sweep and multisine fade in and out
  std::uint32_t multisine_period_samples = 4096;
  bool operator==(const TuneLimits&) const = default;
};

/// The largest limits valid() takes: what the GMB_TuneSample frames carry with room to spare
/// (drivers/can/tune_messages.hpp; firmware.cpp asserts it), so that a run's samples do not
/// saturate on the bus.
inline constexpr double kTuneAmplitudeCeiling_N_m = 2.0;
inline constexpr double kTuneTorqueCeiling_N_m = 16.0;
inline constexpr double kTuneJointRateCeiling_rad_s = 1.1;

/// False for a limit that is not finite and > 0 (taper: >= 0), or above its ceiling.
[[nodiscard]] bool valid(const TuneLimits& l);

enum class TuneAxis : std::uint8_t { kAzimuth = 0, kElevation = 1 };

struct TuneRequest {
  TuneAxis axis = TuneAxis::kElevation;
  ctl::ExcitationKind kind = ctl::ExcitationKind::kSweep;
  double amplitude_N_m = 0.0;
  double f_start_hz = 1.0;
  double f_end_hz = 200.0;
  double duration_s = 30.0;
};

enum class TuneRefusal : std::uint8_t {
  kNone,
  kBusy,        ///< a run is going
  kAmplitude,   ///< above max_amplitude_N_m (or not > 0)
  kDuration,    ///< above max_duration_s
  kExcitation,  ///< refused by ctl::Excitation::configure() (excitation_status() says why)
};

enum class TuneAbort : std::uint8_t { kNone, kTorque, kJointRate, kExcursion };

[[nodiscard]] const char* to_string(TuneRefusal r);
[[nodiscard]] const char* to_string(TuneAbort a);

struct TuneTick {
  double excitation_N_m = 0.0;  ///< to add to the axis's torque command this tick
  bool done = false;            ///< the excitation ended with this tick
  TuneAbort abort = TuneAbort::kNone;
};

class TuningRun {
 public:
  /// Refuses invalid limits or inner rate (and keeps the old ones). Stops a run.
  [[nodiscard]] bool configure(const TuneLimits& limits, double inner_rate_hz);
  /// A new run from the axis's joint angle now; kNone: started.
  [[nodiscard]] TuneRefusal start(const TuneRequest& r, double joint_angle_rad);
  /// One inner tick of the tuned axis: its torque command from the loop, joint rate and angle.
  /// Not running: nothing to add. An abort adds nothing and ends the run.
  [[nodiscard]] TuneTick step(double loop_torque_N_m, double joint_rate_rad_s,
                              double joint_angle_rad);
  void stop() { active_ = false; }

  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const TuneRequest& request() const { return request_; }
  [[nodiscard]] ctl::ExcitationStatus excitation_status() const { return excitation_status_; }
  [[nodiscard]] std::uint32_t runs() const { return runs_; }
  [[nodiscard]] std::uint32_t aborts() const { return aborts_; }
  [[nodiscard]] TuneAbort last_abort() const { return last_abort_; }
  [[nodiscard]] const TuneLimits& limits() const { return limits_; }

 private:
  TuneLimits limits_{};
  double inner_rate_hz_ = 2000.0;
  TuneRequest request_{};
  ctl::Excitation excitation_;
  ctl::ExcitationStatus excitation_status_ = ctl::ExcitationStatus::kOk;
  double start_angle_rad_ = 0.0;
  bool active_ = false;
  std::uint32_t runs_ = 0;
  std::uint32_t aborts_ = 0;
  TuneAbort last_abort_ = TuneAbort::kNone;
};

}  // namespace gimbal::fw
