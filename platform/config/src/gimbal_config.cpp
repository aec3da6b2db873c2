#include "gimbal/config/gimbal_config.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "gimbal/config/range_validator.hpp"
#include "gimbal/config/toml_reader.hpp"
#include "gimbal/config/toml_writer.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/firmware/params/gimbal_rules.hpp"
#include "gimbal/firmware/params/gimbal_schema.hpp"

namespace gimbal::config {

namespace {

bool near_integer(double x) { return std::abs(x - std::round(x)) <= 1e-9 * std::max(1.0, x); }

void check_inertia(RangeValidator& v, const std::string& path, const Eigen::Matrix3d& j) {
  switch (inertia_problem(j)) {
    case InertiaProblem::kNone:
      return;
    case InertiaProblem::kNotSymmetric:
      v.add(path, "must be symmetric");
      return;
    case InertiaProblem::kNotPositiveDefinite:
      v.add(path, "must be positive definite");
      return;
    case InertiaProblem::kMomentsOutOfLimits: {
      const Eigen::Vector3d moments = principal_moments(j);
      v.add(path, "the principal moments must be in [" + format_bound(kMinInertia_kg_m2) + ", " +
                      format_bound(kMaxInertia_kg_m2) + "] kg m^2 (got " +
                      format_double(moments.minCoeff()) + " .. " +
                      format_double(moments.maxCoeff()) + ")");
      return;
    }
  }
}

/// Each notch as the stabilizer will design it at the inner rate (its own check, not a copy),
/// once its keys are in range.
void check_notches(RangeValidator& v, const std::string& path,
                   const std::array<ctl::NotchConfig, ctl::kMaxNotchesPerAxis>& notches,
                   std::size_t count, double inner_rate_hz) {
  if (!(inner_rate_hz > 0.0) || count > notches.size()) {
    return;  // reported by the per-key ranges
  }
  for (std::size_t i = 0; i < count; ++i) {
    const ctl::NotchConfig& n = notches[i];
    if (!(n.center_hz > 0.0 && n.bandwidth_hz > 0.0 && n.depth_db > 0.0 && n.depth_db <= 80.0)) {
      continue;  // reported by the per-key ranges
    }
    ctl::BiquadCoefficients q;
    if (const ctl::NotchStatus st = ctl::design_notch(n, inner_rate_hz, q);
        st != ctl::NotchStatus::kOk) {
      v.add(path + "[" + std::to_string(i) + "]",
            std::string(ctl::to_string(st)) + " at scenario.inner_rate_hz (center " +
                format_double(n.center_hz) + " Hz, bandwidth " + format_double(n.bandwidth_hz) +
                " Hz)");
    }
  }
}

}  // namespace

GimbalConfig default_gimbal_config() {
  GimbalConfig c;
  apply_derived(c);
  return c;
}

void apply_derived(GimbalConfig& c) {
  c.estimator.rate_hz = c.estimator_rate_hz;
  c.estimator.latitude_rad = c.latitude_rad;
  c.controller.rate_hz = c.inner_rate_hz;
}

void read_gimbal(TomlReader& r, GimbalConfig& c) { visit_gimbal(r, c); }

void check_gimbal_rules(RangeValidator& v, const GimbalConfig& c) {
  if (c.inner_rate_hz > 0.0 && c.estimator_rate_hz > 0.0) {
    const double ratio = c.inner_rate_hz / c.estimator_rate_hz;
    if (ratio < 1.0 - 1e-12 || !near_integer(ratio)) {
      v.add("scenario.estimator_rate_hz", "scenario.inner_rate_hz (" +
                                              format_double(c.inner_rate_hz) +
                                              ") must be an integer multiple of it (got " +
                                              format_double(c.estimator_rate_hz) + ")");
    }
  }
  for (const auto& [key, wn] : {std::pair{"controller.wn_hz", c.controller.wn_hz},
                                std::pair{"controller.wn_azimuth_hz", c.controller.wn_a_hz},
                                std::pair{"controller.wn_elevation_hz", c.controller.wn_e_hz}}) {
    if (!wn_below_half_rate(wn, c.inner_rate_hz)) {
      v.add(key, "must be below half of scenario.inner_rate_hz (got " + format_double(wn) + ")");
    }
  }
  check_inertia(v, "plant.J_Ga_a_kg_m2", c.plant.J_Ga_a_kg_m2);
  check_inertia(v, "plant.J_Gm_m_kg_m2", c.plant.J_Gm_m_kg_m2);
  check_notches(v, "controller.notch_azimuth", c.controller.notch_a, c.controller.notch_count_a,
                c.inner_rate_hz);
  check_notches(v, "controller.notch_elevation", c.controller.notch_e, c.controller.notch_count_e,
                c.inner_rate_hz);
  // Derived copies (apply_derived).
  if (c.estimator.rate_hz != c.estimator_rate_hz) {
    v.add("estimator.rate_hz", "differs from scenario.estimator_rate_hz (call apply_derived)");
  }
  if (c.estimator.latitude_rad != c.latitude_rad) {
    v.add("estimator.latitude_rad", "differs from scenario.latitude_deg (call apply_derived)");
  }
  if (c.controller.rate_hz != c.inner_rate_hz) {
    v.add("controller.rate_hz", "differs from scenario.inner_rate_hz (call apply_derived)");
  }
}

void check_gimbal_stabilizer(RangeValidator& v, const GimbalConfig& c) {
  ctl::Stabilizer stabilizer;
  const ctl::StabilizerStatus st =
      stabilizer.configure(c.controller, ctl::linearize_at_paper_point(c.plant));
  switch (st) {
    case ctl::StabilizerStatus::kOk:
      return;
    case ctl::StabilizerStatus::kBadGains:
      v.add("controller.wn_hz",
            "refused by the stabilizer with controller.xi at "
            "scenario.inner_rate_hz: 2 pi wn / inner_rate_hz must be < 1 for wn_hz and each "
            "axis's own wn_azimuth_hz / wn_elevation_hz (got " +
                format_double(c.controller.wn_hz) + ", " + format_double(c.controller.wn_a_hz) +
                ", " + format_double(c.controller.wn_e_hz) + ")");
      return;
    case ctl::StabilizerStatus::kSingularModel:
      v.add("plant",
            "refused by the stabilizer: the model linearized at the paper's point is "
            "singular");
      return;
    default:
      v.add("controller",
            "refused by the stabilizer (status " + std::to_string(static_cast<int>(st)) + ")");
      return;
  }
}

std::expected<void, std::string> validate_gimbal_config(const GimbalConfig& c) {
  RangeValidator v;
  visit_gimbal(v, c);
  check_gimbal_rules(v, c);
  if (v.errors().empty()) {
    check_gimbal_stabilizer(v, c);
  }
  if (v.errors().empty()) {
    return {};
  }
  return std::unexpected(join_problems(v.errors()));
}

std::string gimbal_to_toml(const GimbalConfig& c) {
  TomlWriter w;
  visit_gimbal(w, c);
  return w.text();
}

}  // namespace gimbal::config
