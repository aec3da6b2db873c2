// The jitter per band and the base-motion rejection of a record (accuracy.hpp), from the Welch
// spectra of welch.hpp.
#include "gimbal/tune/accuracy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <utility>

#include "welch.hpp"

namespace gimbal::tune {

namespace {

constexpr double kAccuracyUrad = 1e6;
constexpr double kAccuracyNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kAccuracyMinBandBins = 2;
// -300 dB: the floor of a magnitude (a sight that does not move at all).
constexpr double kAccuracyMinMagnitude = 1e-15;

std::expected<void, std::string> accuracy_check_fs(double fs_hz) {
  if (!std::isfinite(fs_hz) || fs_hz <= 0.0) {
    return std::unexpected(fmt::format("sample rate must be finite and > 0 (got {} Hz)", fs_hz));
  }
  return {};
}

std::expected<void, std::string> accuracy_check_band(const JitterBand& b, double fs_hz,
                                                     std::string_view label) {
  if (!std::isfinite(b.f_lo_hz) || b.f_lo_hz <= 0.0) {
    return std::unexpected(
        fmt::format("{}: f_lo_hz must be finite and > 0 (got {})", label, b.f_lo_hz));
  }
  if (!std::isfinite(b.f_hi_hz) || b.f_hi_hz <= 0.0) {
    return std::unexpected(
        fmt::format("{}: f_hi_hz must be finite and > 0 (got {})", label, b.f_hi_hz));
  }
  if (b.f_hi_hz <= b.f_lo_hz) {
    return std::unexpected(
        fmt::format("{}: f_hi_hz ({}) must be above f_lo_hz ({})", label, b.f_hi_hz, b.f_lo_hz));
  }
  if (b.f_hi_hz > 0.5 * fs_hz) {
    return std::unexpected(
        fmt::format("{}: band [{}, {}) Hz is above the Nyquist frequency ({} Hz)", label, b.f_lo_hz,
                    b.f_hi_hz, 0.5 * fs_hz));
  }
  return {};
}

std::expected<void, std::string> accuracy_check_min_coherence(double c) {
  if (!(c >= 0.0 && c <= 1.0)) {
    return std::unexpected(fmt::format("min_coherence must be in [0, 1] (got {})", c));
  }
  return {};
}

// The band's variance (rad^2) and the bin centres in it; the rule of accuracy.hpp.
struct AccuracyBandSum {
  double variance_rad2 = 0.0;
  std::size_t bins = 0;
};

AccuracyBandSum accuracy_band_sum(const JitterReport& r, const JitterBand& band) {
  AccuracyBandSum s;
  const double half = 0.5 * r.resolution_hz;
  const std::size_t n = r.frequency_hz.size();
  const double to_angle = 1.0 / (4.0 * std::numbers::pi * std::numbers::pi);
  for (std::size_t k = 0; k < n; ++k) {
    const double fk = r.frequency_hz[k];
    const bool nyquist = k + 1 == n;  // its power sits in [fs/2 - df/2, fs/2]
    const double lo = std::max(fk - half, band.f_lo_hz);
    const double hi = std::min(nyquist ? fk : fk + half, band.f_hi_hz);
    if (fk >= band.f_lo_hz && fk < band.f_hi_hz) {
      ++s.bins;
    }
    if (hi > lo && lo > 0.0) {
      const double c = nyquist ? 2.0 : 1.0;
      s.variance_rad2 += r.rate_psd[k] * c * to_angle * (hi - lo) / (lo * hi);
    }
  }
  return s;
}

BandJitter accuracy_band_jitter(const JitterReport& r, const JitterBand& band) {
  const AccuracyBandSum s = accuracy_band_sum(r, band);
  BandJitter j;
  j.band = band;
  j.bins = s.bins;
  j.measurable = s.bins >= kAccuracyMinBandBins;
  j.rms_urad = j.measurable ? std::sqrt(s.variance_rad2) * kAccuracyUrad : kAccuracyNaN;
  return j;
}

double accuracy_db20(double magnitude) {
  return 20.0 * std::log10(std::max(magnitude, kAccuracyMinMagnitude));
}

}  // namespace

std::vector<JitterBand> default_jitter_bands() {
  return {{.f_lo_hz = 1.0, .f_hi_hz = 10.0},
          {.f_lo_hz = 10.0, .f_hi_hz = 100.0},
          {.f_lo_hz = 100.0, .f_hi_hz = 500.0}};
}

std::expected<void, std::string> validate_bands(std::span<const JitterBand> bands, double fs_hz,
                                                std::string_view what) {
  if (auto ok = accuracy_check_fs(fs_hz); !ok) {
    return ok;
  }
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string label = fmt::format("{}[{}]", what, i);
    if (auto ok = accuracy_check_band(bands[i], fs_hz, label); !ok) {
      return ok;
    }
    if (i == 0) {
      continue;
    }
    const JitterBand& prev = bands[i - 1];
    const JitterBand& cur = bands[i];
    if (cur.f_lo_hz < prev.f_lo_hz) {
      return std::unexpected(
          fmt::format("{}: band [{}, {}) Hz comes before {}[{}] [{}, {}) Hz (bands must be in "
                      "increasing order)",
                      label, cur.f_lo_hz, cur.f_hi_hz, what, i - 1, prev.f_lo_hz, prev.f_hi_hz));
    }
    if (cur.f_lo_hz < prev.f_hi_hz) {
      return std::unexpected(fmt::format("{}: band [{}, {}) Hz overlaps {}[{}] [{}, {}) Hz", label,
                                         cur.f_lo_hz, cur.f_hi_hz, what, i - 1, prev.f_lo_hz,
                                         prev.f_hi_hz));
    }
  }
  return {};
}

std::expected<JitterReport, std::string> measure_jitter(std::span<const double> sight_rate,
                                                        double fs_hz,
                                                        std::span<const JitterBand> bands,
                                                        const WelchOptions& o) {
  if (auto ok = validate_bands(bands, fs_hz); !ok) {
    return std::unexpected(ok.error());
  }
  const std::array<detail::WelchChannel, 1> channels{{{sight_rate, "sight", false}}};
  auto s = detail::welch_spectra(channels, fs_hz, o);
  if (!s) {
    return std::unexpected(s.error());
  }
  JitterReport r;
  r.sample_rate_hz = fs_hz;
  r.resolution_hz = fs_hz / static_cast<double>(o.segment);
  r.segments = s->segments;
  r.duration_s = static_cast<double>(sight_rate.size()) / fs_hz;
  double sum = 0.0;
  for (double v : sight_rate) {
    sum += v;
  }
  r.mean_rate_urad_s = sum / static_cast<double>(sight_rate.size()) * kAccuracyUrad;
  r.rate_psd = detail::one_sided_psd(*s, 0);
  r.frequency_hz = std::move(s->frequency_hz);
  r.angle_psd_urad2_hz.reserve(r.rate_psd.size());
  for (std::size_t k = 0; k < r.rate_psd.size(); ++k) {
    const double w = 2.0 * std::numbers::pi * r.frequency_hz[k];
    r.angle_psd_urad2_hz.push_back(r.rate_psd[k] / (w * w) * kAccuracyUrad * kAccuracyUrad);
  }
  double total = 0.0;
  r.total_measurable = true;
  r.bands.reserve(bands.size());
  for (const JitterBand& b : bands) {
    BandJitter j = accuracy_band_jitter(r, b);
    r.total_measurable = r.total_measurable && j.measurable;
    total += j.measurable ? j.rms_urad * j.rms_urad : 0.0;
    r.bands.push_back(j);
  }
  r.total_rms_urad = r.total_measurable ? std::sqrt(total) : kAccuracyNaN;
  return r;
}

std::expected<BandJitter, std::string> band_jitter(const JitterReport& r, const JitterBand& band) {
  if (r.frequency_hz.size() != r.rate_psd.size() || !(r.resolution_hz > 0.0)) {
    return std::unexpected(std::string("malformed jitter report (sizes differ or no resolution)"));
  }
  if (auto ok = accuracy_check_fs(r.sample_rate_hz); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = accuracy_check_band(band, r.sample_rate_hz, "band"); !ok) {
    return std::unexpected(ok.error());
  }
  return accuracy_band_jitter(r, band);
}

std::expected<RejectionReport, std::string> measure_rejection(std::span<const double> sight_rate,
                                                              std::span<const double> base_rate,
                                                              double fs_hz, const WelchOptions& o,
                                                              double min_coherence) {
  if (auto ok = accuracy_check_min_coherence(min_coherence); !ok) {
    return std::unexpected(ok.error());
  }
  const std::array<detail::WelchChannel, 2> channels{
      {{base_rate, "base", true}, {sight_rate, "sight", false}}};
  auto s = detail::welch_spectra(channels, fs_hz, o);
  if (!s) {
    return std::unexpected(s.error());
  }
  const std::size_t bins = s->frequency_hz.size();
  RejectionReport r;
  r.min_coherence = min_coherence;
  r.segments = s->segments;
  r.h1.reserve(bins);
  r.h1_db.reserve(bins);
  r.psd_ratio_db.reserve(bins);
  r.coherence.reserve(bins);
  r.reported_db.reserve(bins);
  r.from_h1.reserve(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double sbb = s->power[0][k];
    const double sss = s->power[1][k];
    const std::complex<double> ssb = s->cross[1][k];  // sum X_s conj(X_b)
    const std::complex<double> h = detail::ratio_or_zero(ssb, sbb);
    const double coh = detail::coherence_of(sbb, sss, ssb);
    // A bin where the base has no power at all has no response to give.
    const bool defined = sbb > 0.0;
    const double h_db = defined ? accuracy_db20(std::abs(h)) : kAccuracyNaN;
    const double ratio_db = defined ? accuracy_db20(std::sqrt(sss / sbb)) : kAccuracyNaN;
    const bool use_h1 = coh >= min_coherence;
    r.h1.push_back(h);
    r.h1_db.push_back(h_db);
    r.psd_ratio_db.push_back(ratio_db);
    r.coherence.push_back(coh);
    r.reported_db.push_back(use_h1 ? h_db : ratio_db);
    r.from_h1.push_back(use_h1);
  }
  r.base_psd = detail::one_sided_psd(*s, 0);
  r.sight_psd = detail::one_sided_psd(*s, 1);
  r.frequency_hz = std::move(s->frequency_hz);
  return r;
}

RejectionAt rejection_at(const RejectionReport& r, double frequency_hz) {
  RejectionAt a;
  a.frequency_hz = frequency_hz;
  a.response_db = kAccuracyNaN;
  const std::size_t n = r.frequency_hz.size();
  if (n == 0 || r.reported_db.size() != n || r.from_h1.size() != n ||
      !std::isfinite(frequency_hz) || frequency_hz <= 0.0 || frequency_hz < r.frequency_hz[0] ||
      frequency_hz > r.frequency_hz[n - 1]) {
    return a;
  }
  // The first bin above the frequency (or the last bin when it is the frequency).
  const auto it = std::upper_bound(r.frequency_hz.begin(), r.frequency_hz.end(), frequency_hz);
  const auto hi = static_cast<std::size_t>(it - r.frequency_hz.begin());
  const std::size_t lo = hi == 0 ? 0 : hi - 1;
  double db = r.reported_db[lo];
  bool bound = !r.from_h1[lo];
  if (frequency_hz > r.frequency_hz[lo] && hi < n) {
    const double t = (std::log(frequency_hz) - std::log(r.frequency_hz[lo])) /
                     (std::log(r.frequency_hz[hi]) - std::log(r.frequency_hz[lo]));
    db = (1.0 - t) * r.reported_db[lo] + t * r.reported_db[hi];
    bound = bound || !r.from_h1[hi];
  }
  if (!std::isfinite(db)) {
    return a;
  }
  a.response_db = db;
  a.upper_bound = bound;
  a.measurable = true;
  return a;
}

std::expected<AccuracyReport, std::string> measure_accuracy(std::span<const double> sight_rate,
                                                            std::span<const double> base_rate,
                                                            double fs_hz,
                                                            const AccuracyOptions& o) {
  if (auto ok = accuracy_check_min_coherence(o.min_coherence); !ok) {
    return std::unexpected(ok.error());
  }
  auto jitter = measure_jitter(sight_rate, fs_hz, o.bands, o.welch);
  if (!jitter) {
    return std::unexpected(jitter.error());
  }
  AccuracyReport r;
  r.jitter = std::move(*jitter);
  if (!base_rate.empty()) {
    auto rejection = measure_rejection(sight_rate, base_rate, fs_hz, o.welch, o.min_coherence);
    if (!rejection) {
      return std::unexpected(rejection.error());
    }
    r.rejection = std::move(*rejection);
  }
  return r;
}

}  // namespace gimbal::tune
