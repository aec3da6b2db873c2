// fit_plant (plant_fit.hpp): the bins, the rigid start, the resonances, the joint refinement.
#include "gimbal/tune/plant_fit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <optional>

#include "fit_stages.hpp"
#include "levenberg_marquardt.hpp"
#include "plant_model.hpp"

namespace gimbal::tune {

namespace {

using detail::FitBin;

constexpr std::size_t kMinBins = 8;
constexpr double kDefaultBandFraction = 0.45;  // of fs: f_max when 0
constexpr std::size_t kCoarseDelaySteps = 50;
// The fine search over tau steps by 0.05 / f_max (18 deg at the top of the band), so that the
// refinement starts within a few degrees of phase everywhere.
constexpr double kFineDelayStepCycles = 0.05;
constexpr std::size_t kMaxFineDelaySteps = 10000;
constexpr double kMinFitDamping = 1e-4;
constexpr double kMaxFitDamping = 0.95;

std::expected<void, std::string> check_fit_inputs(const FrequencyResponse& r, const FitOptions& o) {
  if (r.h.size() != r.frequency_hz.size() || r.coherence.size() != r.frequency_hz.size()) {
    return std::unexpected(
        fmt::format("malformed response: {} frequencies, {} values, {} coherences",
                    r.frequency_hz.size(), r.h.size(), r.coherence.size()));
  }
  if (!(o.min_coherence >= 0.0 && o.min_coherence <= 1.0)) {
    return std::unexpected(
        fmt::format("min_coherence must be in [0, 1] (got {})", o.min_coherence));
  }
  if (!std::isfinite(o.f_min_hz) || o.f_min_hz < 0.0 || !std::isfinite(o.f_max_hz) ||
      o.f_max_hz < 0.0 || (o.f_max_hz > 0.0 && o.f_max_hz <= o.f_min_hz)) {
    return std::unexpected(
        fmt::format("the band must have 0 <= f_min_hz < f_max_hz, or f_max_hz 0 (got {} .. {} Hz)",
                    o.f_min_hz, o.f_max_hz));
  }
  if (o.max_resonances > kMaxResonances) {
    return std::unexpected(fmt::format("max_resonances must be at most {} (got {})", kMaxResonances,
                                       o.max_resonances));
  }
  if (!std::isfinite(o.max_delay_s) || o.max_delay_s < 0.0) {
    return std::unexpected(
        fmt::format("max_delay_s must be finite and >= 0 (got {})", o.max_delay_s));
  }
  return {};
}

/// The sampled model only with a usable sample rate.
double sample_rate_of(const FrequencyResponse& r) {
  return std::isfinite(r.sample_rate_hz) && r.sample_rate_hz > 0.0 ? r.sample_rate_hz : 0.0;
}

struct BandBins {
  std::vector<FitBin> usable;
  std::size_t in_band = 0;
  double f_max_hz = 0.0;
};

BandBins select_bins(const FrequencyResponse& r, const FitOptions& o, double fs) {
  BandBins b;
  b.f_max_hz = o.f_max_hz > 0.0 ? o.f_max_hz : fs > 0.0 ? kDefaultBandFraction * fs : HUGE_VAL;
  for (std::size_t i = 0; i < r.frequency_hz.size(); ++i) {
    const double f = r.frequency_hz[i];
    if (!(f > 0.0 && f >= o.f_min_hz && f <= b.f_max_hz)) {
      continue;
    }
    ++b.in_band;
    const std::complex<double> h = r.h[i];
    const bool finite = std::isfinite(h.real()) && std::isfinite(h.imag()) && std::abs(h) > 0.0;
    if (finite && r.coherence[i] >= o.min_coherence) {
      b.usable.push_back({f, h, r.coherence[i]});
    }
  }
  std::sort(b.usable.begin(), b.usable.end(),
            [](const FitBin& x, const FitBin& y) { return x.frequency_hz < y.frequency_hz; });
  return b;
}

/// The lowest third of the usable bins in log frequency (at least kMinBins of them), below
/// f_below when that leaves kMinBins.
std::span<const FitBin> low_band(std::span<const FitBin> bins, double f_below) {
  const double lo = bins.front().frequency_hz;
  const double top = std::min(lo * std::cbrt(bins.back().frequency_hz / lo), f_below);
  std::size_t n = 0;
  while (n < bins.size() && bins[n].frequency_hz <= top) {
    ++n;
  }
  return bins.first(std::max(n, std::min(kMinBins, bins.size())));
}

// The refinement's parameters, scaled to order one: ln J, b / (J0 w_lo), tau / T, and per
// resonance ln f and ln zeta.
struct ParamScale {
  double friction;
  double delay;
  double sample_rate_hz;
};

Eigen::VectorXd to_params(const PlantFit& p, const ParamScale& s) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(3 + 2 * p.resonances.size()));
  x[0] = std::log(p.inertia_kg_m2);
  x[1] = p.friction_N_m_s_rad / s.friction;
  x[2] = p.delay_s / s.delay;
  for (std::size_t i = 0; i < p.resonances.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(3 + 2 * i);
    x[k] = std::log(p.resonances[i].frequency_hz);
    x[k + 1] = std::log(p.resonances[i].damping);
  }
  return x;
}

PlantFit from_params(const Eigen::VectorXd& x, const ParamScale& s) {
  PlantFit p;
  p.inertia_kg_m2 = std::exp(x[0]);
  p.friction_N_m_s_rad = x[1] * s.friction;
  p.delay_s = x[2] * s.delay;
  p.sample_rate_hz = s.sample_rate_hz;
  for (Eigen::Index k = 3; k + 1 < x.size(); k += 2) {
    p.resonances.push_back(
        {std::exp(x[k]), std::clamp(std::exp(x[k + 1]), kMinFitDamping, kMaxFitDamping)});
  }
  return p;
}

/// ln(model / H) per bin, scaled by sqrt(coherence): log magnitude then phase.
void log_residuals(const PlantFit& p, std::span<const FitBin> bins, Eigen::VectorXd& r) {
  std::optional<detail::SampledPlant> sampled;
  if (p.sample_rate_hz > 0.0) {
    sampled.emplace(p);
  }
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double f = bins[i].frequency_hz;
    const std::complex<double> g = sampled ? sampled->at(f) : detail::continuous_response(p, f);
    const std::complex<double> e = std::log(g / bins[i].h);
    const double w = std::sqrt(bins[i].weight);
    r[static_cast<Eigen::Index>(2 * i)] = w * e.real();
    r[static_cast<Eigen::Index>(2 * i + 1)] = w * e.imag();
  }
}

double rms_log_error_of(const PlantFit& p, std::span<const FitBin> bins) {
  double sum = 0.0;
  for (const FitBin& b : bins) {
    sum += std::norm(std::log(evaluate_sampled(p, b.frequency_hz) / b.h));
  }
  return std::sqrt(sum / static_cast<double>(bins.size()));
}

std::string not_positive(double j) {
  return fmt::format(
      "fitted inertia is not positive (J = {:.4g} kg m^2): are the torque and the rate of the "
      "same sign?",
      j);
}

}  // namespace

std::expected<PlantFit, std::string> fit_plant(const FrequencyResponse& r, const FitOptions& o) {
  if (auto ok = check_fit_inputs(r, o); !ok) {
    return std::unexpected(ok.error());
  }
  const double fs = sample_rate_of(r);
  const BandBins band = select_bins(r, o, fs);
  const std::vector<FitBin>& bins = band.usable;
  if (bins.size() < kMinBins) {
    return std::unexpected(fmt::format(
        "too little coherence: {} of {} bins above {} in [{}, {}] Hz (need {})", bins.size(),
        band.in_band, o.min_coherence, o.f_min_hz, band.f_max_hz, kMinBins));
  }
  // The continuous search sees the hold as half a sample more delay (plant_fit.hpp).
  const double period = fs > 0.0 ? 1.0 / fs : 0.0;
  const double tau_max = o.max_delay_s + period;

  detail::RigidEstimate rigid =
      detail::fit_rigid(low_band(bins, HUGE_VAL), {}, tau_max, kCoarseDelaySteps);
  if (!(rigid.inertia > 0.0)) {
    return std::unexpected(not_positive(rigid.inertia));
  }
  std::vector<Resonance> res = detail::find_resonances(bins, rigid, o.max_resonances);
  if (!res.empty()) {
    // A mode inside the low band spoils the rigid start: again from the bins below half the
    // lowest mode, when there are enough of them.
    double f_res = HUGE_VAL;
    for (const Resonance& m : res) {
      f_res = std::min(f_res, m.frequency_hz);
    }
    const std::span<const FitBin> low = low_band(bins, 0.5 * f_res);
    if (low_band(bins, HUGE_VAL).back().frequency_hz > 0.5 * f_res &&
        low.back().frequency_hz <= 0.5 * f_res) {
      rigid = detail::fit_rigid(low, {}, tau_max, kCoarseDelaySteps);
      if (!(rigid.inertia > 0.0)) {
        return std::unexpected(not_positive(rigid.inertia));
      }
      res = detail::find_resonances(bins, rigid, o.max_resonances);
    }
  }
  const double fine_steps = std::ceil(tau_max * bins.back().frequency_hz / kFineDelayStepCycles);
  rigid = detail::fit_rigid(
      bins, res, tau_max,
      std::clamp(static_cast<std::size_t>(fine_steps), kCoarseDelaySteps, kMaxFineDelaySteps));
  if (!(rigid.inertia > 0.0)) {
    return std::unexpected(not_positive(rigid.inertia));
  }

  PlantFit start{rigid.inertia, rigid.friction, rigid.delay_s - 0.5 * period, res, 0.0, 0, fs};
  const ParamScale scale{rigid.inertia * 2.0 * std::numbers::pi * bins.front().frequency_hz,
                         fs > 0.0 ? period : 1e-4, fs};
  const std::span<const FitBin> all(bins);
  const auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    log_residuals(from_params(x, scale), all, out);
  };
  const detail::LmResult lm =
      detail::levenberg_marquardt(residuals, to_params(start, scale), 2 * bins.size());
  if (!lm.finite || !lm.x.allFinite()) {
    return std::unexpected(std::string("the fit did not converge (non-finite residuals)"));
  }
  PlantFit fit = from_params(lm.x, scale);
  if (!(fit.inertia_kg_m2 > 0.0)) {
    return std::unexpected(not_positive(fit.inertia_kg_m2));
  }
  std::sort(fit.resonances.begin(), fit.resonances.end(),
            [](const Resonance& a, const Resonance& b) { return a.frequency_hz < b.frequency_hz; });
  fit.bins_used = bins.size();
  fit.rms_log_error = rms_log_error_of(fit, all);
  return fit;
}

}  // namespace gimbal::tune
