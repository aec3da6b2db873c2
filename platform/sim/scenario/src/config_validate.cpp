// Range and consistency checks of a SimConfig. Per-key ranges come from config_schema.hpp;
// the cross-field rules are below. Every message names the TOML key path.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "config_format.hpp"
#include "config_schema.hpp"
#include "gimbal/control/linear_model.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {

namespace {

using detail::Choice;
using detail::format_double;
using detail::Range;
using detail::to_toml_unit;

std::string bound(double b) { return detail::format_bound(b); }

std::string describe(const Range& r) {
  const bool has_lo = std::isfinite(r.lo);
  const bool has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi) {
    return "must be in " + std::string(r.lo_open ? "(" : "[") + bound(r.lo) + ", " + bound(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  if (has_lo) {
    return std::string("must be ") + (r.lo_open ? "> " : ">= ") + bound(r.lo);
  }
  if (has_hi) {
    return std::string("must be ") + (r.hi_open ? "< " : "<= ") + bound(r.hi);
  }
  return "must be a finite number";
}

class Validator {
 public:
  [[nodiscard]] std::vector<std::string>& errors() { return errors_; }

  template <class F>
  void section(std::string_view key, F&& fn) {
    path_.emplace_back(key);
    fn();
    path_.pop_back();
  }

  void number(std::string_view key, double field, double unit, const Range& range) {
    check(path_of(key), to_toml_unit(field, unit), range);
  }

  template <class Vec>
  void vector(std::string_view key, const Vec& field, double unit, const Range& range) {
    for (Eigen::Index i = 0; i < field.size(); ++i) {
      check(path_of(key) + "[" + std::to_string(i) + "]", to_toml_unit(field[i], unit), range);
    }
  }

  void matrix3(std::string_view key, const Eigen::Matrix3d& field, double unit) {
    for (Eigen::Index r = 0; r < 3; ++r) {
      for (Eigen::Index c = 0; c < 3; ++c) {
        check(path_of(key) + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
              to_toml_unit(field(r, c), unit), detail::kAny);
      }
    }
  }

  void boolean(std::string_view /*key*/, bool /*field*/) {}

  template <class I>
  void integer(std::string_view key, const I& field, std::int64_t lo, std::int64_t hi) {
    check_integer(path_of(key), field, lo, hi);
  }

  template <class I, std::size_t N>
  void integer_array(std::string_view key, const std::array<I, N>& field, std::int64_t lo,
                     std::int64_t hi) {
    for (std::size_t i = 0; i < N; ++i) {
      check_integer(path_of(key) + "[" + std::to_string(i) + "]", field[i], lo, hi);
    }
  }

  template <class E>
  void choice(std::string_view key, const E& field, std::span<const Choice<E>> choices) {
    for (const Choice<E>& c : choices) {
      if (c.value == field) {
        return;
      }
    }
    add(path_of(key), "not one of the known values");
  }

  void preset(std::string_view key, const std::string& name, const MotionProfile& /*motion*/) {
    if (auto p = motion_preset(name); !p) {
      add(path_of(key), p.error());
    }
  }

  template <class T, class F>
  void table_array(std::string_view key, const std::vector<T>& list, F&& fn) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      path_.push_back(std::string(key) + "[" + std::to_string(i) + "]");
      fn(*this, list[i]);
      path_.pop_back();
    }
  }

  void add(const std::string& path, const std::string& reason) {
    errors_.push_back(path + ": " + reason);
  }

 private:
  [[nodiscard]] std::string path_of(std::string_view key) const {
    std::string p;
    for (const std::string& part : path_) {
      p += part + ".";
    }
    return p + std::string(key);
  }

  void check(const std::string& path, double v, const Range& r) {
    if (std::isnan(v) || (std::isinf(v) && !r.allow_inf)) {
      add(path, "must be a finite number (got " + format_double(v) + ")");
      return;
    }
    const bool lo_ok = r.lo_open ? v > r.lo : v >= r.lo;
    const bool hi_ok = r.hi_open ? v < r.hi : v <= r.hi;
    if (!lo_ok || !hi_ok) {
      add(path, describe(r) + " (got " + format_double(v) + ")");
      return;
    }
    if (std::isfinite(v) && (v < r.sane_lo || v > r.sane_hi)) {
      add(path,
          describe(Range{.lo = r.sane_lo, .hi = r.sane_hi}) + " (got " + format_double(v) + ")");
    }
  }

  template <class I>
  void check_integer(const std::string& path, I v, std::int64_t lo, std::int64_t hi) {
    // Compare in the widest types: v may be unsigned 64-bit.
    const bool below = std::cmp_less(v, lo);
    const bool above = std::cmp_greater(v, hi);
    if (below || above) {
      add(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                    std::to_string(v) + ")");
    }
  }

  std::vector<std::string> path_;
  std::vector<std::string> errors_;
};

bool near_integer(double x) { return std::abs(x - std::round(x)) <= 1e-9 * std::max(1.0, x); }

void check_inertia(Validator& v, const std::string& path, const Eigen::Matrix3d& j) {
  if (!j.allFinite()) {
    return;  // reported per element
  }
  const double scale = j.cwiseAbs().maxCoeff();
  if ((j - j.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    v.add(path, "must be symmetric");
    return;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(j);
  if (scale <= 0.0 || llt.info() != Eigen::Success ||
      llt.matrixL().toDenseMatrix().diagonal().minCoeff() <= 1e-12 * std::sqrt(scale)) {
    v.add(path, "must be positive definite");
    return;
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j).eigenvalues();
  if (moments.minCoeff() < detail::kMinInertia_kg_m2 ||
      moments.maxCoeff() > detail::kMaxInertia_kg_m2) {
    v.add(path, "the principal moments must be in [" + bound(detail::kMinInertia_kg_m2) + ", " +
                    bound(detail::kMaxInertia_kg_m2) + "] kg m^2 (got " +
                    format_double(moments.minCoeff()) + " .. " + format_double(moments.maxCoeff()) +
                    ")");
  }
}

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

void check_cross_field(Validator& v, const SimConfig& c) {
  const ScenarioConfig& s = c.scenario;
  if (s.inner_rate_hz > 0.0 && s.estimator_rate_hz > 0.0) {
    const double ratio = s.inner_rate_hz / s.estimator_rate_hz;
    if (ratio < 1.0 - 1e-12 || !near_integer(ratio)) {
      v.add("scenario.estimator_rate_hz", "scenario.inner_rate_hz (" +
                                              format_double(s.inner_rate_hz) +
                                              ") must be an integer multiple of it (got " +
                                              format_double(s.estimator_rate_hz) + ")");
    }
  }
  if (c.sensors.ins.rate_hz > s.inner_rate_hz) {
    v.add("sensors.ins.rate_hz", "must not exceed scenario.inner_rate_hz (" +
                                     format_double(s.inner_rate_hz) + ") (got " +
                                     format_double(c.sensors.ins.rate_hz) + ")");
  }
  if (c.controller.wn_hz >= 0.5 * s.inner_rate_hz) {
    v.add("controller.wn_hz", "must be below half of scenario.inner_rate_hz (got " +
                                  format_double(c.controller.wn_hz) + ")");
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
  check_inertia(v, "plant.J_Ga_a_kg_m2", c.plant.J_Ga_a_kg_m2);
  check_inertia(v, "plant.J_Gm_m_kg_m2", c.plant.J_Gm_m_kg_m2);
  // Derived copies (apply_derived).
  if (c.estimator.rate_hz != s.estimator_rate_hz) {
    v.add("estimator.rate_hz", "differs from scenario.estimator_rate_hz (call apply_derived)");
  }
  if (c.estimator.latitude_rad != s.latitude_rad) {
    v.add("estimator.latitude_rad", "differs from scenario.latitude_deg (call apply_derived)");
  }
  if (c.controller.rate_hz != s.inner_rate_hz) {
    v.add("controller.rate_hz", "differs from scenario.inner_rate_hz (call apply_derived)");
  }
}

/// What the run's stabilizer refuses (its own configure(), not a copy of its rules: e.g.
/// 2 pi wn_hz / inner_rate_hz must stay below 1), once every key is in its range.
void check_stabilizer(Validator& v, const SimConfig& c) {
  ctl::Stabilizer stabilizer;
  const ctl::StabilizerStatus st =
      stabilizer.configure(c.controller, ctl::linearize_at_paper_point(c.plant));
  switch (st) {
    case ctl::StabilizerStatus::kOk:
      return;
    case ctl::StabilizerStatus::kBadGains:
      v.add("controller.wn_hz",
            "refused by the stabilizer with controller.xi at "
            "scenario.inner_rate_hz: 2 pi wn_hz / inner_rate_hz must be < 1 "
            "(got " +
                format_double(c.controller.wn_hz) + ")");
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

}  // namespace

std::expected<void, std::string> validate_config(const SimConfig& config) {
  Validator v;
  detail::visit_config(v, config);
  check_cross_field(v, config);
  if (v.errors().empty()) {
    check_stabilizer(v, config);
  }
  if (auto faults = validate_faults(config.faults); !faults) {
    v.errors().push_back(faults.error());
  }
  if (v.errors().empty()) {
    return {};
  }
  return std::unexpected(detail::join_problems(v.errors()));
}

}  // namespace gimbal::sim
