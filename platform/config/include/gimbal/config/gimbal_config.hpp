// The gimbal's own configuration: the sections of the config file that describe the gimbal
// and its loops rather than a simulated world, and that the board's gimbal-fw therefore reads
// (docs/config.md):
//
//   [scenario]    inner_rate_hz, estimator_rate_hz, latitude_deg (its other keys are the
//                 world's: kWorldScenarioKeys)
//   [plant]       the gimbal's masses, inertias, levers and friction (dynamic inversion)
//   [estimator]   the EKF's noise model and priors
//   [fusion]      latency compensation and its history
//   [controller]  the PI stabilizer's bandwidth, damping, torque limits
//
// The world's sections ([sensors], [verdict], [faults], the rest of [scenario]) are gimbal-sim's
// (platform/sim/scenario, SimConfig), which reads these keys through the same schema; a file
// holds both, and each program leaves the other's alone. Host/board code; this header does
// not include toml++.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <string_view>

#include "gimbal/control/gimbal_params.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"

namespace gimbal::config {

class TomlReader;      // toml_reader.hpp
class RangeValidator;  // range_validator.hpp

/// The largest history the firmware's FusionEstimator holds (gimbal::fw::kMaxHistorySteps;
/// closed_loop.cpp checks that the two agree).
/// How the estimator fuses the INS (docs/firmware/estimation.md): at each message's validity
/// time from a history of history_steps estimator steps, or (off) at the last step on arrival,
/// as the paper does.
struct FusionSettings {
  bool latency_compensation = true;
  std::uint32_t history_steps = 32;  ///< 1 .. kMaxFusionHistorySteps
  bool operator==(const FusionSettings&) const = default;
};

struct GimbalConfig {
  double inner_rate_hz = 2000.0;     ///< DTG sampling and stabilizer step
  double estimator_rate_hz = 200.0;  ///< inner_rate_hz must be an integer multiple of it
  double latitude_rad = 39.9 * est::units::kDeg;
  ctl::GimbalParams plant;
  est::EkfConfig estimator;
  ctl::StabilizerConfig controller;
  FusionSettings fusion;
};

/// The paper's values (derived fields applied).
[[nodiscard]] GimbalConfig default_gimbal_config();

/// Copies estimator_rate_hz, latitude_rad and inner_rate_hz into estimator.rate_hz,
/// estimator.latitude_rad and controller.rate_hz (the rates and latitude are their one source).
void apply_derived(GimbalConfig& c);

/// Reads the gimbal's keys of the document into c (absent keys keep c's values), leaving the
/// world's and gimbal-fw's sections to their readers; problems go to r.errors().
void read_gimbal(TomlReader& r, GimbalConfig& c);

/// The cross-field rules of the gimbal's keys, each named by a key path: the estimator rate
/// divides the inner rate, the stabilizer's bandwidth is below half the inner rate, the
/// inertias are symmetric and positive definite with principal moments in range, and the
/// derived copies agree (apply_derived()).
void check_gimbal_rules(RangeValidator& v, const GimbalConfig& c);
/// What the stabilizer's own configure() refuses (not a copy of its rules), once every key is
/// in its range.
void check_gimbal_stabilizer(RangeValidator& v, const GimbalConfig& c);

/// Per-key ranges, then check_gimbal_rules(), then (when clean) check_gimbal_stabilizer().
[[nodiscard]] std::expected<void, std::string> validate_gimbal_config(const GimbalConfig& c);

/// The gimbal's keys as TOML (in [scenario], [plant], [estimator], [fusion], [controller]),
/// which read_gimbal() turns back into the same struct.
[[nodiscard]] std::string gimbal_to_toml(const GimbalConfig& c);

}  // namespace gimbal::config
