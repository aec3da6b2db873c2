// Welch averaging: the refusals of a record, then the mean-removed, Hann-windowed segments'
// spectra (Eigen's FFT, kissfft backend, real input, half spectrum).
#include "welch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <unsupported/Eigen/FFT>

namespace gimbal::tune::detail {

namespace {

constexpr std::size_t kMinSegment = 16;
constexpr std::size_t kMaxSegment = std::size_t{1} << 22U;
constexpr double kMaxOverlap = 0.9;
// The mean-removed energy of a channel below this fraction of its raw energy is rounding only.
constexpr double kNoPowerFraction = 1e-24;

std::expected<void, std::string> check_welch_options(double fs_hz, const WelchOptions& o) {
  if (!std::isfinite(fs_hz) || fs_hz <= 0.0) {
    return std::unexpected(fmt::format("sample rate must be finite and > 0 (got {} Hz)", fs_hz));
  }
  const bool pow2 = o.segment != 0 && (o.segment & (o.segment - 1)) == 0;
  if (!pow2 || o.segment < kMinSegment || o.segment > kMaxSegment) {
    return std::unexpected(fmt::format("segment must be a power of two in [{}, {}] (got {})",
                                       kMinSegment, kMaxSegment, o.segment));
  }
  if (!(o.overlap >= 0.0 && o.overlap <= kMaxOverlap)) {
    return std::unexpected(
        fmt::format("overlap must be in [0, {}] (got {})", kMaxOverlap, o.overlap));
  }
  return {};
}

std::expected<void, std::string> check_welch_record(std::span<const WelchChannel> channels,
                                                    std::size_t segment) {
  if (channels.empty()) {
    return std::unexpected(std::string("no signals"));
  }
  const std::size_t n = channels[0].samples.size();
  for (const WelchChannel& c : channels) {
    if (c.samples.size() != n) {
      return std::unexpected(fmt::format("{} has {} samples but {} has {}", channels[0].name, n,
                                         c.name, c.samples.size()));
    }
  }
  if (n < segment) {
    return std::unexpected(
        fmt::format("too few samples: {}, fewer than one segment of {}", n, segment));
  }
  for (const WelchChannel& c : channels) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(c.samples[i])) {
        return std::unexpected(fmt::format("{}[{}] is not finite ({})", c.name, i, c.samples[i]));
      }
    }
  }
  return {};
}

std::vector<double> hann_window(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = 0.5 -
           0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
  }
  return w;
}

}  // namespace

std::expected<WelchSpectra, std::string> welch_spectra(std::span<const WelchChannel> channels,
                                                       double fs_hz, const WelchOptions& o) {
  if (auto ok = check_welch_options(fs_hz, o); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = check_welch_record(channels, o.segment); !ok) {
    return std::unexpected(ok.error());
  }
  const std::size_t len = o.segment;
  const std::size_t bins = len / 2;
  const std::size_t n = channels[0].samples.size();
  const auto shared = static_cast<std::size_t>(std::floor(o.overlap * static_cast<double>(len)));
  const std::size_t step = len - shared;  // >= 1: overlap <= 0.9
  const std::size_t count = 1 + (n - len) / step;
  const std::size_t nch = channels.size();

  const std::vector<double> w = hann_window(len);
  double w2 = 0.0;
  for (double v : w) {
    w2 += v * v;
  }

  WelchSpectra s;
  s.segments = count;
  s.power.assign(nch, std::vector<double>(bins, 0.0));
  s.cross.assign(nch, std::vector<std::complex<double>>(bins, 0.0));
  std::vector<double> ac_energy(nch, 0.0);
  std::vector<double> raw_energy(nch, 0.0);

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> buf(len);
  std::vector<std::vector<std::complex<double>>> spec(nch);
  for (std::size_t seg = 0; seg < count; ++seg) {
    const std::size_t start = seg * step;
    for (std::size_t c = 0; c < nch; ++c) {
      const std::span<const double> x = channels[c].samples.subspan(start, len);
      double mean = 0.0;
      for (double v : x) {
        mean += v;
      }
      mean /= static_cast<double>(len);
      for (std::size_t i = 0; i < len; ++i) {
        buf[i] = w[i] * (x[i] - mean);
        ac_energy[c] += buf[i] * buf[i];
        raw_energy[c] += (w[i] * x[i]) * (w[i] * x[i]);
      }
      fft.fwd(spec[c], buf);
    }
    for (std::size_t c = 0; c < nch; ++c) {
      for (std::size_t k = 0; k < bins; ++k) {
        const std::complex<double> xk = spec[c][k + 1];
        s.power[c][k] += std::norm(xk);
        s.cross[c][k] += xk * std::conj(spec[0][k + 1]);
      }
    }
  }
  for (std::size_t c = 0; c < nch; ++c) {
    if (ac_energy[c] > kNoPowerFraction * raw_energy[c]) {
      continue;
    }
    if (channels[c].needs_power) {
      return std::unexpected(fmt::format("{} has no power (it is constant)", channels[c].name));
    }
    // A constant output: its spectra are rounding only, so a response of 0 and no coherence.
    std::fill(s.power[c].begin(), s.power[c].end(), 0.0);
    std::fill(s.cross[c].begin(), s.cross[c].end(), std::complex<double>(0.0, 0.0));
  }

  s.frequency_hz.resize(bins);
  s.psd_scale.resize(bins);
  const double scale = 1.0 / (fs_hz * w2 * static_cast<double>(count));
  for (std::size_t k = 0; k < bins; ++k) {
    s.frequency_hz[k] = static_cast<double>(k + 1) * fs_hz / static_cast<double>(len);
    s.psd_scale[k] = k + 1 == bins ? scale : 2.0 * scale;  // Nyquist: no mirror image
  }
  return s;
}

std::complex<double> ratio_or_zero(std::complex<double> num, std::complex<double> den) {
  if (den == std::complex<double>(0.0, 0.0)) {
    return {0.0, 0.0};
  }
  const std::complex<double> q = num / den;
  return std::isfinite(q.real()) && std::isfinite(q.imag()) ? q : std::complex<double>(0.0, 0.0);
}

double coherence_of(double pxx, double pyy, std::complex<double> pxy) {
  const double den = pxx * pyy;
  if (!(den > 0.0)) {
    return 0.0;
  }
  const double c = std::norm(pxy) / den;
  return std::isfinite(c) ? std::clamp(c, 0.0, 1.0) : 0.0;
}

std::vector<double> one_sided_psd(const WelchSpectra& s, std::size_t channel) {
  std::vector<double> p(s.frequency_hz.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    p[k] = s.power[channel][k] * s.psd_scale[k];
  }
  return p;
}

}  // namespace gimbal::tune::detail
