// The simulator's whole configuration, its defaults (the paper's values), and its TOML form.
//
// The structs hold SI units (rad, rad/s, s, Hz, kg, m). The TOML document uses degrees, deg/h,
// deg/sqrt(h), Hz and SI, with the unit in each key's name; docs/config.md lists every key,
// its unit, default and valid range. A document overlays the defaults: a key it leaves out
// keeps its default.
//
// Errors are values: loading returns every problem found (one per line), each naming the full
// key path (e.g. "sensors.dtg.fixed_bias_deg_h") and the reason: TOML syntax error (with
// line), unknown key, wrong type, wrong array length, non-finite number, out-of-range value.
// The document is read with the one TOML reader (gimbal/config/toml_reader.hpp), and the
// gimbal's own keys ([scenario]'s rates, [plant], [estimator], [fusion], [controller]) through
// the schema the board's gimbal-fw reads them with (gimbal/firmware/params/gimbal_schema.hpp); the
// sections of the gimbal-fw process (config::kHostSections) are left to it.
//
// Derived fields: the scenario's rates and latitude are the single source of
// estimator.rate_hz, estimator.latitude_rad and controller.rate_hz. apply_derived() copies
// them; the loader and default_config() call it; validate_config() refuses a config whose
// copies disagree.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "gimbal/config/gimbal_config.hpp"
#include "gimbal/control/gimbal_params.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/plant/drive_train.hpp"
#include "gimbal/scenario/fault_schedule.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/motion_track.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/encoder_model.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim {

struct ScenarioConfig {
  double duration_s = 120.0;
  std::uint64_t seed = 1;         ///< at most 2^63 - 1 (a TOML integer)
  double inner_rate_hz = 2000.0;  ///< DTG sampling and stabilizer step
  int plant_substeps = 1;  ///< plant integration steps per inner step (plant rate = inner * n)
  double estimator_rate_hz = 200.0;  ///< inner_rate_hz must be an integer multiple of it
  double latitude_rad = 39.9 * est::units::kDeg;
  bool earth_rate_enabled = true;  ///< the simulated world turns with the earth
  bool bias_estimation = true;     ///< feed the estimator's bias to the inner loop
  int output_decimation = 20;      ///< one output record every N inner steps
  double initial_psi_m_rad = 0.0;
  double initial_theta_m_rad = 0.0;
  double initial_psi_m_rate_rad_s = 0.0;
  double initial_theta_m_rate_rad_s = 0.0;
  std::string motion_preset = "paper";  ///< the preset `motion` started from (for the record)
  MotionProfile motion = paper_motion();
  /// Recorded vehicle motion (motion_track.hpp) played in place of motion's roll, pitch, yaw
  /// (and psi_t when the track has it); null: the analytic profile alone. Not in TOML: set by
  /// code (to_toml() leaves it out, the loader leaves it null); == compares the pointer.
  std::shared_ptr<const MotionTrack> motion_track;
  bool operator==(const ScenarioConfig&) const = default;
};

struct SensorsConfig {
  DtgConfig dtg;
  InsConfig ins;
  EncoderConfig encoders;
  bool operator==(const SensorsConfig&) const = default;
};

/// When a gimbal-sim run counts as failed (docs/results.md, "Verdict"): the filter diverged
/// (more of its INS updates gated out than max_rejected_fraction, or its attitude error above
/// max_attitude_error_deg at any time once aligned), or the elevation joint reached +-90 deg,
/// the two-axis gimbal's singular point, unless fail_on_gimbal_lock is off.
struct VerdictLimits {
  double max_rejected_fraction = 0.2;
  double max_attitude_error_rad = 0.17453292519943295;  ///< 10 deg
  bool fail_on_gimbal_lock = true;
  bool operator==(const VerdictLimits&) const = default;
};

/// [truth]: the simulated gimbal where it differs from [plant], the firmware's model of it (the
/// plant is [plant] otherwise): its masses and inertias scaled, friction added, a torsional
/// mode in each axis's drive train.
struct TruthConfig {
  /// The simulated gimbal's own rigid-body parameters ([truth.plant], every [plant] key), used
  /// instead of [plant] when own_plant is set: then a change of [plant] (a gimbal-tune design
  /// overlay's inertia) changes the firmware's model and not the simulated gimbal.
  bool own_plant = false;
  ctl::GimbalParams plant{};
  double inertia_scale = 1.0;             ///< both gimbals' masses and inertia tensors times this
  double friction_add_a_N_m_s_rad = 0.0;  ///< added to [plant] b_a
  double friction_add_e_N_m_s_rad = 0.0;  ///< added to [plant] b_e
  plant::DriveTrain drive;
  bool operator==(const TruthConfig&) const = default;
};

struct SimConfig {
  ScenarioConfig scenario;
  SensorsConfig sensors;
  config::FusionSettings fusion;
  ctl::GimbalParams plant;
  est::EkfConfig estimator;
  ctl::StabilizerConfig controller;
  VerdictLimits verdict;
  TruthConfig truth;
  /// [faults]: what the runs through the firmware inject (empty: none).
  FaultSchedule faults;
};

/// The most elements a list of sinusoid terms may hold.
inline constexpr std::size_t kMaxTerms = 256;
/// The most records a run's output series may hold (duration x inner rate / decimation); at
/// about 150 bytes each in memory and as much again as CSV.
inline constexpr std::uint64_t kMaxSeriesRecords = 1'000'000;

/// The paper's values (derived fields applied).
[[nodiscard]] SimConfig default_config();

/// Overlay a TOML document on `base` (default_config() unless given), then validate.
/// source_name appears in syntax error messages. [[faults.event]] tables add to the base's.
[[nodiscard]] std::expected<SimConfig, std::string> load_config_string(
    std::string_view toml_text, std::string_view source_name = "<string>");
[[nodiscard]] std::expected<SimConfig, std::string> load_config_string(std::string_view toml_text,
                                                                       std::string_view source_name,
                                                                       const SimConfig& base);
[[nodiscard]] std::expected<SimConfig, std::string> load_config_file(
    const std::filesystem::path& path);
/// The files overlaid in order on default_config() (none: the defaults), each validated: a
/// later file's keys replace an earlier one's (`--config base.toml --config overlay.toml`).
[[nodiscard]] std::expected<SimConfig, std::string> load_config_files(
    std::span<const std::string> paths);
/// Copies scenario.estimator_rate_hz, scenario.latitude_rad and scenario.inner_rate_hz into
/// estimator.rate_hz, estimator.latitude_rad and controller.rate_hz.
void apply_derived(SimConfig& config);

/// The simulated gimbal: [plant] with [truth]'s scale and friction (the drive train is
/// truth.drive). [plant] itself when [truth] is at its defaults, bit for bit.
[[nodiscard]] ctl::GimbalParams true_plant(const SimConfig& config);

/// The gimbal's part of the config: what the board's gimbal-fw reads from the same file.
[[nodiscard]] config::GimbalConfig gimbal_part(const SimConfig& config);

/// Range and consistency checks of a config built in code (the loader runs them too).
[[nodiscard]] std::expected<void, std::string> validate_config(const SimConfig& config);

/// The full effective config as a TOML document (every key), which load_config_string() turns
/// back into the same struct bit for bit (for values that came from a TOML document or from
/// the defaults; a value set in code may come back 1 ulp off when its unit is converted).
[[nodiscard]] std::string to_toml(const SimConfig& config);

/// Inner-loop period, 1 / inner_rate_hz.
[[nodiscard]] double inner_period_s(const ScenarioConfig& s);
/// Inner steps per estimator step, inner_rate_hz / estimator_rate_hz (an integer once valid).
[[nodiscard]] int inner_steps_per_estimator_step(const ScenarioConfig& s);

}  // namespace gimbal::sim
