// Range and consistency checks of a SimConfig. Per-key ranges come from config_schema.hpp;
// the cross-field rules are below. Every message names the TOML key path.
#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "config_schema.hpp"
#include "gimbal/config/format.hpp"
#include "gimbal/config/range_validator.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {

namespace {

using config::format_double;

std::string bound(double b) { return config::format_bound(b); }

/// The range validator, with the scenario's one key of its own: a motion preset.
class Validator : public config::RangeValidator {
 public:
  void preset(std::string_view key, const std::string& name, const MotionProfile& /*motion*/) {
    if (auto p = motion_preset(name); !p) {
      add(path_of(key), p.error());
    }
  }
};

/// The run's length against its rates: at least one estimator step, and an output series
/// that memory holds (kMaxSeriesRecords).
void check_duration(Validator& v, const ScenarioConfig& s) {
  if (!(s.duration_s > 0.0 && s.estimator_rate_hz > 0.0 && s.inner_rate_hz > 0.0) ||
      s.duration_s > detail::kMaxDuration_s || s.inner_rate_hz > detail::kMaxRate_hz) {
    return;  // reported by the per-key ranges
  }
  const double step_s = 1.0 / s.estimator_rate_hz;
  if (s.duration_s < step_s * (1.0 - 1e-9)) {
    v.add("scenario.duration_s", "must give at least one estimator step (" + format_double(step_s) +
                                     " s at scenario.estimator_rate_hz) (got " +
                                     format_double(s.duration_s) + ")");
    return;
  }
  const double records = std::floor(s.duration_s * s.inner_rate_hz / s.output_decimation) + 2.0;
  if (records > static_cast<double>(kMaxSeriesRecords)) {
    v.add("scenario.duration_s", "the output series would hold " + bound(records) +
                                     " records, at most " + std::to_string(kMaxSeriesRecords) +
                                     ": shorten the run or raise scenario.output_decimation (got " +
                                     format_double(s.duration_s) + " s)");
  }
}

/// A quantization step or an encoder resolution is either off (0) or a real one.
void check_resolutions(Validator& v, const SimConfig& c) {
  const double q_deg_s = c.sensors.dtg.quantization_rad_s / est::units::kDeg;
  if (q_deg_s > 0.0 && q_deg_s < detail::kMinQuantization_deg_s) {
    v.add("sensors.dtg.quantization_deg_s",
          "must be 0 (off) or >= " + format_double(detail::kMinQuantization_deg_s) + " (got " +
              format_double(q_deg_s) + ")");
  }
  const auto& counts = c.sensors.encoders.counts_per_rev;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] != 0 && std::cmp_less(counts[i], detail::kMinCountsPerRev)) {
      v.add("sensors.encoders.counts_per_rev[" + std::to_string(i) + "]",
            "must be 0 (off) or >= " + std::to_string(detail::kMinCountsPerRev) + " (got " +
                std::to_string(counts[i]) + ")");
    }
  }
}

double peak_abs_deg(const AngleProfile& a, const std::vector<SineTerm>& structural) {
  double peak = std::abs(a.offset_rad);
  for (const SineTerm& t : a.terms) {
    peak += std::abs(t.amplitude_rad);
  }
  for (const SineTerm& t : structural) {
    peak += std::abs(t.amplitude_rad);
  }
  return peak / est::units::kDeg;
}

/// A shaft with stiffness drives a rotor of some inertia.
void check_drive_train(Validator& v, const SimConfig& c) {
  const std::array<std::pair<const plant::TorsionalMode*, const char*>, 2> modes = {
      {{&c.truth.drive.azimuth, "truth.drive_azimuth.rotor_inertia_kg_m2"},
       {&c.truth.drive.elevation, "truth.drive_elevation.rotor_inertia_kg_m2"}}};
  for (const auto& [m, key] : modes) {
    if (m->stiffness_N_m_rad > 0.0 && !(m->rotor_inertia_kg_m2 > 0.0)) {
      v.add(key,
            "must be > 0 with a stiffness (got " + format_double(m->rotor_inertia_kg_m2) + ")");
    }
  }
}

/// [truth.plant]'s inertias, as [plant]'s are checked (symmetric, positive definite), when used.
void check_truth_plant(Validator& v, const SimConfig& c) {
  if (!c.truth.own_plant) {
    return;
  }
  const std::array<std::pair<const Eigen::Matrix3d*, const char*>, 2> inertias = {
      {{&c.truth.plant.J_Ga_a_kg_m2, "truth.plant.J_Ga_a_kg_m2"},
       {&c.truth.plant.J_Gm_m_kg_m2, "truth.plant.J_Gm_m_kg_m2"}}};
  for (const auto& [j, key] : inertias) {
    const bool symmetric =
        (*j - j->transpose()).cwiseAbs().maxCoeff() <= 1e-12 * j->cwiseAbs().maxCoeff();
    if (!symmetric || j->llt().info() != Eigen::Success) {
      v.add(key, "must be symmetric and positive definite");
    }
  }
}

void check_cross_field(Validator& v, const SimConfig& c) {
  const ScenarioConfig& s = c.scenario;
  if (c.sensors.ins.rate_hz > s.inner_rate_hz) {
    v.add("sensors.ins.rate_hz", "must not exceed scenario.inner_rate_hz (" +
                                     format_double(s.inner_rate_hz) + ") (got " +
                                     format_double(c.sensors.ins.rate_hz) + ")");
  }
  if (std::abs(s.initial_theta_m_rad) >= c.controller.max_elevation_rad) {
    v.add("scenario.initial.theta_m_deg", "must be inside controller.max_elevation_deg");
  }
  if (const double peak = peak_abs_deg(s.motion.pitch, s.motion.structural); !(peak < 90.0)) {
    v.add("scenario.motion.pitch",
          "the peak pitch (|offset| + sum of |amplitudes|, structural terms included) must stay "
          "below 90 deg (got " +
              format_double(peak) + ")");
  }
  // The history must reach back to a message's validity time: the latency plus the wait for
  // the next estimator tick (one period).
  if (c.fusion.latency_compensation && s.estimator_rate_hz > 0.0 &&
      c.sensors.ins.latency_s >= 0.0) {
    const double needed_steps =
        std::ceil(c.sensors.ins.latency_s * s.estimator_rate_hz - 1e-9) + 1.0;
    if (static_cast<double>(c.fusion.history_steps) < needed_steps) {
      v.add("fusion.history_steps",
            "the history must cover sensors.ins.latency_s plus one estimator period: at least " +
                bound(needed_steps) + " steps at scenario.estimator_rate_hz (got " +
                std::to_string(c.fusion.history_steps) + ")");
    }
  }
  check_duration(v, s);
  check_resolutions(v, c);
  check_drive_train(v, c);
  check_truth_plant(v, c);
}

}  // namespace

std::expected<void, std::string> validate_config(const SimConfig& config) {
  Validator v;
  detail::visit_config(v, config);
  const config::GimbalConfig gimbal = gimbal_part(config);
  config::check_gimbal_rules(v, gimbal);
  check_cross_field(v, config);
  if (v.errors().empty()) {
    config::check_gimbal_stabilizer(v, gimbal);
  }
  if (auto faults = validate_faults(config.faults); !faults) {
    v.errors().push_back(faults.error());
  }
  if (v.errors().empty()) {
    return {};
  }
  return std::unexpected(config::join_problems(v.errors()));
}

}  // namespace gimbal::sim
