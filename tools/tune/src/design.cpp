// design_loop (design.hpp): the checks, the notch rule and the search over the target.
#include "gimbal/tune/design.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "gimbal/control/pole_matching.hpp"
#include "plant_model.hpp"

namespace gimbal::tune {

namespace {

/// Fixed-point steps of the PI's wn onto a target natural frequency: each step's error is about
/// -0.2 of the last (2 ms of delay: -0.23), so 8 leave under 1e-5 of the target.
constexpr int kDesignNaturalFrequencyIterations = 8;

constexpr double kDesignMaxNotchPoleDamping = 0.99;  // design_notch needs zeta_p <= 1
constexpr double kDesignMaxNotchDepth_db = 80.0;     // the config's and design_notch's limit
constexpr double kDesignNotchCenterFraction = 0.45;  // of fs: design_notch's limit
constexpr double kDesignMaxXi = 100.0;               // [controller] xi's range
constexpr double kDesignMinStep = 0.001;
constexpr double kDesignMaxStep = 0.5;
constexpr std::size_t kDesignMinPointsPerDecade = 10;
constexpr std::size_t kDesignMaxPointsPerDecade = 10000;

std::expected<void, std::string> design_check_options(const DesignOptions& o, double fs) {
  const double wn_limit_hz = fs / (2.0 * std::numbers::pi);
  if (!std::isfinite(o.wn_hz) || !(o.wn_hz > 0.0) || !(o.wn_hz < wn_limit_hz)) {
    return std::unexpected(fmt::format(
        "target wn_hz must be finite, > 0 and below fs / (2 pi) = {:.6g} Hz, the stabilizer's "
        "limit at {} Hz (the Nyquist frequency is {} Hz) (got {} Hz)",
        wn_limit_hz, fs, 0.5 * fs, o.wn_hz));
  }
  if (!std::isfinite(o.xi) || !(o.xi > 0.0) || o.xi > kDesignMaxXi) {
    return std::unexpected(fmt::format("target xi must be in (0, 100] (got {})", o.xi));
  }
  if (!std::isfinite(o.min_gain_margin_db) || o.min_gain_margin_db < 0.0) {
    return std::unexpected(fmt::format("min_gain_margin_db must be finite and >= 0 (got {} dB)",
                                       o.min_gain_margin_db));
  }
  if (!std::isfinite(o.min_phase_margin_deg) || o.min_phase_margin_deg < 0.0 ||
      o.min_phase_margin_deg >= 180.0) {
    return std::unexpected(fmt::format("min_phase_margin_deg must be in [0, 180) (got {} deg)",
                                       o.min_phase_margin_deg));
  }
  if (!std::isfinite(o.wn_floor_hz) || !(o.wn_floor_hz > 0.0) || o.wn_floor_hz > o.wn_hz) {
    return std::unexpected(
        fmt::format("wn_floor_hz must be finite, > 0 and at most wn_hz = {} Hz "
                    "(got {} Hz)",
                    o.wn_hz, o.wn_floor_hz));
  }
  if (!(o.wn_step_fraction >= kDesignMinStep && o.wn_step_fraction <= kDesignMaxStep)) {
    return std::unexpected(fmt::format("wn_step_fraction must be in [{}, {}] (got {})",
                                       kDesignMinStep, kDesignMaxStep, o.wn_step_fraction));
  }
  if (!(o.notch_pole_damping > 0.0 && o.notch_pole_damping <= kDesignMaxNotchPoleDamping)) {
    return std::unexpected(fmt::format("notch_pole_damping must be in (0, {}] (got {})",
                                       kDesignMaxNotchPoleDamping, o.notch_pole_damping));
  }
  if (!std::isfinite(o.notch_harm_allowance_db) || o.notch_harm_allowance_db < 0.0) {
    return std::unexpected(fmt::format(
        "notch_harm_allowance_db must be finite and >= 0 (got {} dB)", o.notch_harm_allowance_db));
  }
  if (o.max_notches_per_axis > ctl::kMaxNotchesPerAxis) {
    return std::unexpected(fmt::format("max_notches_per_axis must be at most {} (got {})",
                                       ctl::kMaxNotchesPerAxis, o.max_notches_per_axis));
  }
  if (!std::isfinite(o.grid_min_hz) || !(o.grid_min_hz > 0.0) ||
      o.grid_min_hz > 0.1 * o.wn_floor_hz) {
    return std::unexpected(fmt::format(
        "grid_min_hz must be finite, > 0 and at most wn_floor_hz / 10 = {} Hz (got {} Hz)",
        0.1 * o.wn_floor_hz, o.grid_min_hz));
  }
  if (!(o.max_fit_rms_log_error >= 0.0)) {
    return std::unexpected(
        fmt::format("max_fit_rms_log_error must be >= 0 (got {})", o.max_fit_rms_log_error));
  }
  if (o.grid_points_per_decade < kDesignMinPointsPerDecade ||
      o.grid_points_per_decade > kDesignMaxPointsPerDecade) {
    return std::unexpected(fmt::format("grid_points_per_decade must be in [{}, {}] (got {})",
                                       kDesignMinPointsPerDecade, kDesignMaxPointsPerDecade,
                                       o.grid_points_per_decade));
  }
  return {};
}

/// One axis, its plant set up once on its grid.
struct DesignAxisPlant {
  Axis axis;
  const PlantFit* fit;
  detail::SampledPlant sampled;
  std::vector<double> f;
  std::vector<std::complex<double>> g;
};

/// The loop of one axis at one candidate wn, with the notches rule 3 gives there.
struct DesignTrial {
  std::vector<ResonanceNotch> resonances;
  std::vector<ctl::NotchConfig> notches;
  LoopResponse loop;
  bool met = false;
};

/// The notch of rule 3 on (f_r, zeta_r) at fs.
ctl::NotchConfig design_notch_on(const Resonance& r, double fs, const DesignOptions& o) {
  const double zeta_p =
      std::min(kDesignMaxNotchPoleDamping, std::max(o.notch_pole_damping, 2.0 * r.damping));
  ctl::NotchConfig n;
  n.center_hz = r.frequency_hz;
  n.bandwidth_hz = fs / std::numbers::pi *
                   std::atan(zeta_p * std::sin(2.0 * std::numbers::pi * r.frequency_hz / fs));
  n.depth_db = r.damping > 0.0
                   ? std::min(kDesignMaxNotchDepth_db, 20.0 * std::log10(zeta_p / r.damping))
                   : kDesignMaxNotchDepth_db;
  return n;
}

/// |C J G| at f_r, in dB: the loop without notches.
double design_loop_gain_db(const DesignAxisPlant& a, double wn_hz, double xi, double fs,
                           double f_hz) {
  const double t = 1.0 / fs;
  const ctl::DiscretePiGains g = ctl::pole_matched_pi_gains(2.0 * std::numbers::pi * wn_hz, xi, t);
  const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * f_hz * t);
  const std::complex<double> c = g.kp_1_s + g.ki_1_s2 * t * z / (z - 1.0);
  return 20.0 * std::log10(std::abs(c * a.fit->inertia_kg_m2 * a.sampled.at(f_hz)));
}

std::expected<DesignTrial, std::string> design_trial(const DesignAxisPlant& a, double wn_hz,
                                                     const DesignOptions& o, double fs) {
  DesignTrial trial;
  const double harmless_db = -(o.min_gain_margin_db + o.notch_harm_allowance_db);
  std::vector<std::size_t> harmful;
  for (const Resonance& r : a.fit->resonances) {
    ResonanceNotch rn;
    rn.resonance = r;
    rn.loop_gain_db = design_loop_gain_db(a, wn_hz, o.xi, fs, r.frequency_hz);
    if (r.damping >= 1.0 / std::numbers::sqrt2) {
      rn.decision = NotchDecision::kNoPeak;
    } else if (r.frequency_hz >= kDesignNotchCenterFraction * fs) {
      rn.decision = NotchDecision::kTooHigh;
    } else if (!(rn.loop_gain_db > harmless_db)) {
      rn.decision = NotchDecision::kHarmless;
    } else {
      rn.decision = NotchDecision::kOverLimit;  // until chosen below
      harmful.push_back(trial.resonances.size());
    }
    trial.resonances.push_back(rn);
  }
  std::stable_sort(harmful.begin(), harmful.end(), [&](std::size_t x, std::size_t y) {
    return trial.resonances[x].loop_gain_db > trial.resonances[y].loop_gain_db;
  });
  for (std::size_t k = 0; k < harmful.size() && k < o.max_notches_per_axis; ++k) {
    ResonanceNotch& rn = trial.resonances[harmful[k]];
    rn.decision = NotchDecision::kNotched;
    rn.notch = design_notch_on(rn.resonance, fs, o);
    trial.notches.push_back(*rn.notch);
  }
  std::sort(trial.notches.begin(), trial.notches.end(),
            [](const ctl::NotchConfig& x, const ctl::NotchConfig& y) {
              return x.center_hz < y.center_hz;
            });
  LoopSettings s;
  s.sample_rate_hz = fs;
  s.inertia_kg_m2 = a.fit->inertia_kg_m2;
  s.wn_hz = wn_hz;
  s.xi = o.xi;
  s.notches = trial.notches;
  auto loop = evaluate_loop_on(a.f, a.g, s);
  if (!loop) {
    return std::unexpected(
        fmt::format("{} loop at {} Hz: {}", to_string(a.axis), wn_hz, loop.error()));
  }
  trial.loop = std::move(*loop);
  trial.met = margins_met(trial.loop, o);
  return trial;
}

/// What fails of the margins of `loop` ("" when both are met).
std::string design_failures(const LoopResponse& loop, const DesignOptions& o) {
  std::vector<std::string> parts;
  if (!(loop.worst_gain_margin_db >= o.min_gain_margin_db)) {
    parts.push_back(fmt::format("gain margin is {:.3g} dB (< {:.3g} dB)", loop.worst_gain_margin_db,
                                o.min_gain_margin_db));
  }
  if (std::isnan(loop.worst_phase_margin_deg)) {
    parts.emplace_back("gain crossover is missing on the grid");
  } else if (!(loop.worst_phase_margin_deg >= o.min_phase_margin_deg)) {
    parts.push_back(fmt::format("phase margin is {:.3g} deg (< {:.3g} deg)",
                                loop.worst_phase_margin_deg, o.min_phase_margin_deg));
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    out += (i == 0 ? "" : " and ") + parts[i];
  }
  return out;
}

std::string design_axes_failures(const std::vector<DesignAxisPlant>& axes,
                                 const std::vector<DesignTrial>& trials, const DesignOptions& o) {
  std::string out;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (!trials[i].met) {
      out += fmt::format("{}the {} loop's {}", out.empty() ? "" : "; ", to_string(axes[i].axis),
                         design_failures(trials[i].loop, o));
    }
  }
  return out;
}

std::vector<double> design_candidates(const DesignOptions& o) {
  std::vector<double> c{o.wn_hz};
  while (c.back() > o.wn_floor_hz) {
    const double next = c.back() * (1.0 - o.wn_step_fraction);
    c.push_back(next > o.wn_floor_hz ? next : o.wn_floor_hz);
  }
  return c;
}

AxisDesign design_axis_result(const DesignAxisPlant& a, double own_wn_hz, DesignTrial&& at_wn,
                              DesignTrial&& requested) {
  AxisDesign d;
  d.axis = a.axis;
  d.inertia_kg_m2 = a.fit->inertia_kg_m2;
  d.own_wn_hz = own_wn_hz;
  d.notches = std::move(at_wn.notches);
  d.resonances = std::move(at_wn.resonances);
  d.loop = std::move(at_wn.loop);
  d.requested_loop = std::move(requested.loop);
  return d;
}

/// A joint's viscous friction is passive: a fit's slightly negative b (noise: the loop hides
/// friction, which acts where |S| is tiny) is designed for as 0. Kept, its open-loop pole in
/// the right half-plane would need the Nyquist criterion's encirclement count, which the
/// margins below do not make, and failed every candidate on a 0.6x gimbal (b = -0.012).
std::optional<PlantFit> design_passive(const std::optional<PlantFit>& fit) {
  std::optional<PlantFit> f = fit;
  if (f && f->friction_N_m_s_rad < 0.0) {
    f->friction_N_m_s_rad = 0.0;
  }
  return f;
}

/// The refusals of the fits given (as designed for: design_passive()) and of their rates.
std::expected<void, std::string> design_check_fits(const std::optional<PlantFit>& azimuth,
                                                   const std::optional<PlantFit>& elevation,
                                                   const DesignOptions& o) {
  if (!azimuth && !elevation) {
    return std::unexpected(
        std::string("no axis to design: give the azimuth fit, the elevation "
                    "fit or both"));
  }
  for (const auto& [axis, fit] :
       {std::pair{Axis::kAzimuth, &azimuth}, std::pair{Axis::kElevation, &elevation}}) {
    if (*fit) {
      // First: a fit that does not describe its data can fail any other check by accident.
      if (!((*fit)->rms_log_error <= o.max_fit_rms_log_error)) {
        return std::unexpected(fmt::format(
            "{} fit: it misses its data by an rms log error of {:.3g} (more than {:.3g}): the "
            "model does not describe the axis (a collocated mode's antiresonance, for one, has "
            "no zero in it)",
            to_string(axis), (*fit)->rms_log_error, o.max_fit_rms_log_error));
      }
      if (auto ok = check_plant_fit(**fit, o); !ok) {
        return std::unexpected(fmt::format("{} fit: {}", to_string(axis), ok.error()));
      }
    }
  }
  if (azimuth && elevation && azimuth->sample_rate_hz != elevation->sample_rate_hz) {
    return std::unexpected(fmt::format(
        "the azimuth fit is sampled at {} Hz and the elevation fit at {} Hz: one loop rate",
        azimuth->sample_rate_hz, elevation->sample_rate_hz));
  }
  return {};
}

/// Rule 2 on the axes given (checked: design_check_fits()), on one sequence of candidates
/// (the first that every axis meets).
std::expected<LoopDesign, std::string> design_loop_common(const std::optional<PlantFit>& azimuth,
                                                          const std::optional<PlantFit>& elevation,
                                                          const DesignOptions& o) {
  const double fs = azimuth ? azimuth->sample_rate_hz : elevation->sample_rate_hz;
  if (auto ok = design_check_options(o, fs); !ok) {
    return std::unexpected(ok.error());
  }

  std::vector<DesignAxisPlant> axes;
  for (const auto& [axis, fit] :
       {std::pair{Axis::kAzimuth, &azimuth}, std::pair{Axis::kElevation, &elevation}}) {
    if (!*fit) {
      continue;
    }
    const PlantFit& p = **fit;
    DesignAxisPlant a{axis, &p, detail::SampledPlant(p), frequency_grid(fs, p.resonances, o), {}};
    a.g.reserve(a.f.size());
    for (const double f : a.f) {
      a.g.push_back(a.sampled.at(f));
    }
    axes.push_back(std::move(a));
  }

  const std::vector<double> candidates = design_candidates(o);
  std::vector<DesignTrial> requested;
  std::vector<double> own_wn(axes.size(), 0.0);
  std::vector<DesignTrial> last;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const double target = candidates[k];
    // The candidate is the closed loop's natural frequency: the PI's wn is moved until the
    // fastest axis's natural frequency is the target (the delay and the notches' lag move it
    // off wn: +11 % for a rigid axis with 0.3 ms of delay at 70 Hz).
    double wn = target;
    std::vector<DesignTrial> trials;
    for (int iteration = 0; iteration < kDesignNaturalFrequencyIterations; ++iteration) {
      trials.clear();
      double fastest_hz = 0.0;
      for (std::size_t i = 0; i < axes.size(); ++i) {
        auto t = design_trial(axes[i], wn, o, fs);
        if (!t) {
          return std::unexpected(t.error());
        }
        fastest_hz = std::max(fastest_hz, t->loop.natural_frequency_hz);
        trials.push_back(std::move(*t));
      }
      const double next = fastest_hz > 0.0 ? wn * target / fastest_hz : wn;
      // The last pass keeps the wn it evaluated: trials, gains and the overlay agree.
      if (!(std::abs(next - wn) > 1e-6 * wn) || !(2.0 * std::numbers::pi * next / fs < 1.0) ||
          iteration + 1 == kDesignNaturalFrequencyIterations) {
        break;
      }
      wn = next;
    }
    bool all_met = true;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      if (trials[i].met && own_wn[i] == 0.0) {
        own_wn[i] = target;
      }
      all_met = all_met && trials[i].met;
    }
    if (k == 0) {
      requested = trials;
    }
    if (!all_met) {
      last = std::move(trials);
      continue;
    }
    LoopDesign d;
    d.sample_rate_hz = fs;
    d.requested_wn_hz = o.wn_hz;
    d.xi = o.xi;
    d.wn_hz = wn;
    d.natural_frequency_hz = target;
    d.lowered = k > 0;
    if (d.lowered) {
      d.lowered_reason = fmt::format(
          "lowered the natural frequency from {:.6g} to {:.6g} Hz ({:.3g} % steps, the first "
          "that every axis meets): at {:.6g} Hz {}",
          o.wn_hz, target, 100.0 * o.wn_step_fraction, o.wn_hz,
          design_axes_failures(axes, requested, o));
    }
    d.kp_discrete_1_s = trials.front().loop.kp_discrete_1_s;
    d.ki_discrete_1_s2 = trials.front().loop.ki_discrete_1_s2;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      AxisDesign a =
          design_axis_result(axes[i], own_wn[i], std::move(trials[i]), std::move(requested[i]));
      a.wn_hz = wn;
      a.natural_frequency_hz = target;
      (axes[i].axis == Axis::kAzimuth ? d.azimuth : d.elevation) = std::move(a);
    }
    return d;
  }
  return std::unexpected(fmt::format(
      "no wn_hz from {:.6g} Hz down to the floor {:.6g} Hz meets a gain margin of {:.3g} dB and "
      "a phase margin of {:.3g} deg with xi = {:.6g}: at {:.6g} Hz {}",
      o.wn_hz, o.wn_floor_hz, o.min_gain_margin_db, o.min_phase_margin_deg, o.xi, candidates.back(),
      design_axes_failures(axes, last, o)));
}

}  // namespace

std::expected<LoopDesign, std::string> design_loop(const std::optional<PlantFit>& azimuth_fit,
                                                   const std::optional<PlantFit>& elevation_fit,
                                                   const DesignOptions& o) {
  const std::optional<PlantFit> azimuth = design_passive(azimuth_fit);
  const std::optional<PlantFit> elevation = design_passive(elevation_fit);
  if (auto ok = design_check_fits(azimuth, elevation, o); !ok) {
    return std::unexpected(ok.error());
  }
  if (!azimuth || !elevation) {
    return design_loop_common(azimuth, elevation, o);
  }
  // Two axes: each on its own (an axis with a mode does not slow the other), merged.
  auto az = design_loop_common(azimuth, std::nullopt, o);
  if (!az) {
    return az;
  }
  auto el = design_loop_common(std::nullopt, elevation, o);
  if (!el) {
    return el;
  }
  const bool az_slower = az->natural_frequency_hz < el->natural_frequency_hz;
  LoopDesign d = az_slower ? *az : *el;  // the slower axis's figures at the top level
  d.azimuth = std::move(az->azimuth);
  d.elevation = std::move(el->elevation);
  d.lowered = az->lowered || el->lowered;
  d.lowered_reason.clear();
  for (const LoopDesign* one : {&*az, &*el}) {
    if (one->lowered) {
      d.lowered_reason +=
          (d.lowered_reason.empty() ? "" : "; ") +
          fmt::format("{}: {}", one->azimuth ? "azimuth" : "elevation", one->lowered_reason);
    }
  }
  return d;
}

}  // namespace gimbal::tune
