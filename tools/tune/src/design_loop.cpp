// The designed loop of one axis and its figures (design.hpp): the grid, L = C J N G, the margins
// over every crossover and the closed loop's natural frequency.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "gimbal/control/pole_matching.hpp"
#include "gimbal/tune/design.hpp"
#include "plant_model.hpp"

namespace gimbal::tune {

namespace {

using DesignComplex = std::complex<double>;

constexpr double kDesignInf = std::numeric_limits<double>::infinity();
constexpr double kDesignNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDesignRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDesignTinyMagnitude = 1e-300;     // as margins.cpp: log |L| finite
constexpr std::size_t kDesignResonancePoints = 65;  // across each resonance
constexpr double kDesignResonanceSpanDampings = 8.0;
constexpr double kDesignMinResonanceSpan = 0.002;  // relative, each side

bool design_finite(DesignComplex v) { return std::isfinite(v.real()) && std::isfinite(v.imag()); }

std::expected<void, std::string> design_check_settings(const LoopSettings& s) {
  if (!std::isfinite(s.sample_rate_hz) || !(s.sample_rate_hz > 0.0)) {
    return std::unexpected(
        fmt::format("sample rate must be finite and > 0 (got {} Hz)", s.sample_rate_hz));
  }
  if (!std::isfinite(s.inertia_kg_m2) || !(s.inertia_kg_m2 > 0.0)) {
    return std::unexpected(
        fmt::format("model inertia must be finite and > 0 (got {} kg m^2)", s.inertia_kg_m2));
  }
  const double wn_limit_hz = s.sample_rate_hz / (2.0 * std::numbers::pi);
  if (!std::isfinite(s.wn_hz) || !(s.wn_hz > 0.0) || !(s.wn_hz < wn_limit_hz)) {
    return std::unexpected(fmt::format(
        "wn_hz must be finite, > 0 and below fs / (2 pi) = {:.6g} Hz, the stabilizer's limit "
        "(got {} Hz)",
        wn_limit_hz, s.wn_hz));
  }
  if (!std::isfinite(s.xi) || !(s.xi > 0.0)) {
    return std::unexpected(fmt::format("xi must be finite and > 0 (got {})", s.xi));
  }
  if (s.notches.size() > ctl::kMaxNotchesPerAxis) {
    return std::unexpected(fmt::format("at most {} notches per axis (got {})",
                                       ctl::kMaxNotchesPerAxis, s.notches.size()));
  }
  for (std::size_t i = 0; i < s.notches.size(); ++i) {
    ctl::BiquadCoefficients q;
    if (const ctl::NotchStatus st = ctl::design_notch(s.notches[i], s.sample_rate_hz, q);
        st != ctl::NotchStatus::kOk) {
      return std::unexpected(fmt::format(
          "notch {} (center {} Hz, bandwidth {} Hz, depth {} dB): {}", i, s.notches[i].center_hz,
          s.notches[i].bandwidth_hz, s.notches[i].depth_db, ctl::to_string(st)));
    }
  }
  return {};
}

/// The smallest margins over every crossover (design.hpp), with margins.cpp's interpolation:
/// log |L| and the phase linear in log f, the phase unwrapped along the grid from the lowest
/// frequency, where it is taken in (-270, 90] deg.
void design_worst_margins(std::span<const double> f, std::span<const DesignComplex> l,
                          LoopResponse& r) {
  std::vector<double> log_f(f.size());
  std::vector<double> log_mag(f.size());
  std::vector<double> phase(f.size());
  const double turn = 2.0 * std::numbers::pi;
  double previous_arg = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    log_f[i] = std::log(f[i]);
    log_mag[i] = std::log(std::max(std::abs(l[i]), kDesignTinyMagnitude));
    const double a = std::arg(l[i]);
    if (i == 0) {
      phase[i] = a > 0.5 * std::numbers::pi ? a - turn : a;
    } else {
      double d = a - previous_arg;
      d -= turn * std::round(d / turn);
      phase[i] = phase[i - 1] + d;
    }
    previous_arg = a;
  }
  r.worst_gain_margin_db = kDesignInf;
  r.worst_phase_margin_deg = kDesignNaN;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    const double ma = log_mag[i];
    const double mb = log_mag[i + 1];
    const double pa = phase[i];
    const double pb = phase[i + 1];
    if ((ma >= 0.0) != (mb >= 0.0)) {
      const double t = ma / (ma - mb);
      const double p = kDesignRadToDeg * (pa + t * (pb - pa));
      const double pm = std::min(180.0 + p, 180.0 - p);
      if (std::isnan(r.worst_phase_margin_deg) || pm < r.worst_phase_margin_deg) {
        r.worst_phase_margin_deg = pm;
      }
    }
    if (pa == pb) {
      continue;
    }
    const double lo = std::min(pa, pb);
    const double hi = std::max(pa, pb);
    for (double k = std::ceil((lo + std::numbers::pi) / turn); - std::numbers::pi + k * turn < hi;
         k += 1.0) {
      const double t = (-std::numbers::pi + k * turn - pa) / (pb - pa);
      const double gm = -20.0 * (ma + t * (mb - ma)) / std::numbers::ln10;
      r.worst_gain_margin_db = std::min(r.worst_gain_margin_db, gm);
    }
  }
}

/// arg S falls through +90 deg: Re(1 + L) from < 0 to >= 0 with Im L < 0 on both sides.
double design_natural_frequency(std::span<const double> f, std::span<const DesignComplex> l) {
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    const double a = 1.0 + l[i].real();
    const double b = 1.0 + l[i + 1].real();
    if (a < 0.0 && b >= 0.0 && l[i].imag() < 0.0 && l[i + 1].imag() < 0.0) {
      const double t = a / (a - b);
      return std::exp(std::log(f[i]) + t * (std::log(f[i + 1]) - std::log(f[i])));
    }
  }
  return 0.0;
}

}  // namespace

const char* to_string(Axis a) { return a == Axis::kAzimuth ? "azimuth" : "elevation"; }

const char* to_string(NotchDecision d) {
  switch (d) {
    case NotchDecision::kNotched:
      return "notched";
    case NotchDecision::kHarmless:
      return "harmless (loop gain too low to reduce the margins)";
    case NotchDecision::kNoPeak:
      return "no resonant peak (damping >= 1/sqrt(2))";
    case NotchDecision::kTooHigh:
      return "at or above 0.45 x the sample rate: cannot be notched";
    case NotchDecision::kOverLimit:
      return "harmful, but the axis's notches are all used";
  }
  return "unknown";
}

std::expected<void, std::string> check_plant_fit(const PlantFit& f, const DesignOptions& o) {
  if (!std::isfinite(f.inertia_kg_m2) || !(f.inertia_kg_m2 > 0.0)) {
    return std::unexpected(
        fmt::format("inertia must be finite and > 0 (got {} kg m^2)", f.inertia_kg_m2));
  }
  if (!std::isfinite(f.sample_rate_hz) || !(f.sample_rate_hz > 0.0)) {
    return std::unexpected(fmt::format(
        "sample rate must be finite and > 0 (got {} Hz): the design models the hold and sampler",
        f.sample_rate_hz));
  }
  if (!std::isfinite(f.friction_N_m_s_rad)) {
    return std::unexpected(
        fmt::format("friction must be finite (got {} N m s/rad)", f.friction_N_m_s_rad));
  }
  const double unstable_rad_s = -f.friction_N_m_s_rad / f.inertia_kg_m2;
  if (unstable_rad_s >= 2.0 * std::numbers::pi * o.grid_min_hz) {
    return std::unexpected(fmt::format(
        "friction {} N m s/rad puts an unstable pole at {:.4g} Hz, not below the grid's {} Hz: "
        "the margins cannot judge that loop",
        f.friction_N_m_s_rad, unstable_rad_s / (2.0 * std::numbers::pi), o.grid_min_hz));
  }
  if (!std::isfinite(f.delay_s) || f.delay_s < -1.0 / f.sample_rate_hz) {
    return std::unexpected(
        fmt::format("delay must be finite and at least -1 sample ({} s) (got {} s)",
                    -1.0 / f.sample_rate_hz, f.delay_s));
  }
  for (std::size_t i = 0; i < f.resonances.size(); ++i) {
    const Resonance& r = f.resonances[i];
    if (!std::isfinite(r.frequency_hz) || !(r.frequency_hz > 0.0)) {
      return std::unexpected(fmt::format(
          "resonance {}: frequency must be finite and > 0 (got {} Hz)", i, r.frequency_hz));
    }
    if (!std::isfinite(r.damping) || r.damping < 0.0) {
      return std::unexpected(
          fmt::format("resonance {}: damping must be finite and >= 0 (got {})", i, r.damping));
    }
  }
  return {};
}

std::vector<double> frequency_grid(double sample_rate_hz, std::span<const Resonance> resonances,
                                   const DesignOptions& o) {
  const double nyquist = 0.5 * sample_rate_hz;
  if (!std::isfinite(sample_rate_hz) || !(o.grid_min_hz > 0.0) || !(nyquist > o.grid_min_hz) ||
      o.grid_points_per_decade == 0) {
    return {};
  }
  const double decades = std::log10(nyquist / o.grid_min_hz);
  const auto steps =
      static_cast<std::size_t>(std::ceil(decades * static_cast<double>(o.grid_points_per_decade)));
  std::vector<double> f;
  f.reserve(steps + 1 + kDesignResonancePoints * resonances.size());
  for (std::size_t i = 0; i <= steps; ++i) {
    f.push_back(i == steps ? nyquist
                           : o.grid_min_hz * std::pow(10.0, decades * static_cast<double>(i) /
                                                                static_cast<double>(steps)));
  }
  for (const Resonance& r : resonances) {
    if (!(r.frequency_hz > o.grid_min_hz && r.frequency_hz < nyquist)) {
      continue;
    }
    const double span = std::max(kDesignResonanceSpanDampings * r.damping, kDesignMinResonanceSpan);
    for (std::size_t i = 0; i < kDesignResonancePoints; ++i) {
      const double x =
          -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(kDesignResonancePoints - 1);
      const double fi = r.frequency_hz * (1.0 + span * x);
      if (fi > o.grid_min_hz && fi < nyquist) {
        f.push_back(fi);
      }
    }
  }
  std::sort(f.begin(), f.end());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  return f;
}

std::expected<LoopResponse, std::string> evaluate_loop_on(
    std::span<const double> f_hz, std::span<const std::complex<double>> plant_sampled,
    const LoopSettings& s) {
  if (auto ok = design_check_settings(s); !ok) {
    return std::unexpected(ok.error());
  }
  if (f_hz.size() != plant_sampled.size() || f_hz.size() < 2) {
    return std::unexpected(
        fmt::format("the grid has {} frequencies and {} plant values (need "
                    "the same number, at least 2)",
                    f_hz.size(), plant_sampled.size()));
  }
  const double nyquist = 0.5 * s.sample_rate_hz;
  for (std::size_t i = 0; i < f_hz.size(); ++i) {
    if (!std::isfinite(f_hz[i]) || !(f_hz[i] > 0.0) || (i > 0 && !(f_hz[i] > f_hz[i - 1])) ||
        f_hz[i] > nyquist * (1.0 + 1e-12)) {
      return std::unexpected(fmt::format(
          "grid frequency {} ({} Hz) is not finite, positive, increasing and at most fs / 2 = {} "
          "Hz",
          i, f_hz[i], nyquist));
    }
    if (!design_finite(plant_sampled[i])) {
      return std::unexpected(fmt::format("plant value {} (at {} Hz) is not finite", i, f_hz[i]));
    }
  }
  const double t = 1.0 / s.sample_rate_hz;
  const ctl::DiscretePiGains g =
      ctl::pole_matched_pi_gains(2.0 * std::numbers::pi * s.wn_hz, s.xi, t);
  std::vector<ctl::BiquadCoefficients> notches(s.notches.size());
  for (std::size_t i = 0; i < s.notches.size(); ++i) {
    (void)ctl::design_notch(s.notches[i], s.sample_rate_hz, notches[i]);  // checked above
  }
  LoopResponse r;
  r.kp_discrete_1_s = g.kp_1_s;
  r.ki_discrete_1_s2 = g.ki_1_s2;
  r.frequency_hz.assign(f_hz.begin(), f_hz.end());
  r.open_loop.resize(f_hz.size());
  for (std::size_t i = 0; i < f_hz.size(); ++i) {
    const DesignComplex z = std::polar(1.0, 2.0 * std::numbers::pi * f_hz[i] * t);
    const DesignComplex controller = g.kp_1_s + g.ki_1_s2 * t * z / (z - 1.0);
    DesignComplex n = 1.0;
    for (const ctl::BiquadCoefficients& q : notches) {
      const ctl::FrequencyPoint p = ctl::biquad_response(q, f_hz[i], s.sample_rate_hz);
      n *= std::polar(p.gain, p.phase_rad);
    }
    r.open_loop[i] = controller * s.inertia_kg_m2 * n * plant_sampled[i];
  }
  for (std::size_t i = 0; i < r.open_loop.size(); ++i) {
    if (!design_finite(r.open_loop[i])) {
      return std::unexpected(fmt::format("the loop is not finite at {} Hz", f_hz[i]));
    }
  }
  r.margins = loop_margins(r.frequency_hz, r.open_loop);
  design_worst_margins(r.frequency_hz, r.open_loop, r);
  r.natural_frequency_hz = design_natural_frequency(r.frequency_hz, r.open_loop);
  return r;
}

std::expected<LoopResponse, std::string> evaluate_loop(const PlantFit& plant, const LoopSettings& s,
                                                       const DesignOptions& grid) {
  if (auto ok = check_plant_fit(plant, grid); !ok) {
    return std::unexpected("plant: " + ok.error());
  }
  if (plant.sample_rate_hz != s.sample_rate_hz) {
    return std::unexpected(fmt::format("the plant is sampled at {} Hz, the loop runs at {} Hz",
                                       plant.sample_rate_hz, s.sample_rate_hz));
  }
  const std::vector<double> f = frequency_grid(s.sample_rate_hz, plant.resonances, grid);
  if (f.size() < 2) {
    return std::unexpected(
        fmt::format("no grid from {} Hz to fs / 2 = {} Hz with {} points per decade",
                    grid.grid_min_hz, 0.5 * s.sample_rate_hz, grid.grid_points_per_decade));
  }
  const detail::SampledPlant sampled(plant);
  std::vector<std::complex<double>> g(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    g[i] = sampled.at(f[i]);
  }
  return evaluate_loop_on(f, g, s);
}

bool margins_met(const LoopResponse& r, const DesignOptions& o) {
  return r.worst_gain_margin_db >= o.min_gain_margin_db &&
         r.worst_phase_margin_deg >= o.min_phase_margin_deg;
}

}  // namespace gimbal::tune
