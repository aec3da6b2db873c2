#include "gimbal/control/excitation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <initializer_list>
#include <numbers>

namespace gimbal::ctl {

namespace {

constexpr double kMaxDuration_s = 3600.0;
constexpr double kMaxBandFraction = 0.45;
constexpr unsigned kMinPrbsOrder = 3;
constexpr unsigned kMaxPrbsOrder = 20;

/// Feedback taps of maximal-length Fibonacci registers of order n (the first tap is n), as the
/// mask of the state bits they read: the register shifts right and takes the feedback into
/// bit n - 1, so tap t is bit n - t (tap n is the output bit 0).
constexpr std::uint32_t taps(std::initializer_list<unsigned> t) {
  const unsigned n = *t.begin();
  std::uint32_t m = 0;
  for (const unsigned b : t) {
    m |= 1U << (n - b);
  }
  return m;
}
constexpr std::array<std::uint32_t, kMaxPrbsOrder + 1> kTaps = {
    0,
    0,
    0,
    taps({3, 2}),
    taps({4, 3}),
    taps({5, 3}),
    taps({6, 5}),
    taps({7, 6}),
    taps({8, 6, 5, 4}),
    taps({9, 5}),
    taps({10, 7}),
    taps({11, 9}),
    taps({12, 6, 4, 1}),
    taps({13, 4, 3, 1}),
    taps({14, 5, 3, 1}),
    taps({15, 14}),
    taps({16, 15, 13, 4}),
    taps({17, 14}),
    taps({18, 11}),
    taps({19, 6, 2, 1}),
    taps({20, 17}),
};

}  // namespace

const char* to_string(ExcitationKind k) {
  switch (k) {
    case ExcitationKind::kSweep:
      return "sweep";
    case ExcitationKind::kMultisine:
      return "multisine";
    case ExcitationKind::kPrbs:
      return "prbs";
  }
  return "unknown";
}

const char* to_string(ExcitationStatus s) {
  switch (s) {
    case ExcitationStatus::kOk:
      return "ok";
    case ExcitationStatus::kNotFinite:
      return "a number is not finite";
    case ExcitationStatus::kBadAmplitude:
      return "the amplitude must be > 0";
    case ExcitationStatus::kBadSampleRate:
      return "the sample rate must be > 0";
    case ExcitationStatus::kBadBand:
      return "the band must have 0 < f_start < f_end < 0.45 x the sample rate";
    case ExcitationStatus::kBadDuration:
      return "the duration must be at least one period of f_start and at most 1 h";
    case ExcitationStatus::kBadTaper:
      return "the taper must be in [0, duration / 4]";
    case ExcitationStatus::kBadPeriod:
      return "the multisine's period must be a power of two in 64 .. 65536 with a tone in band";
  }
  return "unknown";
}

ExcitationStatus Excitation::configure(const ExcitationConfig& c) {
  if (!std::isfinite(c.amplitude_N_m) || !std::isfinite(c.f_start_hz) ||
      !std::isfinite(c.f_end_hz) || !std::isfinite(c.duration_s) || !std::isfinite(c.taper_s) ||
      !std::isfinite(c.sample_rate_hz)) {
    return ExcitationStatus::kNotFinite;
  }
  if (c.amplitude_N_m <= 0.0) {
    return ExcitationStatus::kBadAmplitude;
  }
  if (c.sample_rate_hz <= 0.0) {
    return ExcitationStatus::kBadSampleRate;
  }
  if (c.f_start_hz <= 0.0 || c.f_end_hz <= c.f_start_hz ||
      c.f_end_hz >= kMaxBandFraction * c.sample_rate_hz) {
    return ExcitationStatus::kBadBand;
  }
  if (c.duration_s > kMaxDuration_s || c.duration_s * c.f_start_hz < 1.0) {
    return ExcitationStatus::kBadDuration;
  }
  if (c.kind != ExcitationKind::kPrbs && (c.taper_s < 0.0 || c.taper_s > 0.25 * c.duration_s)) {
    return ExcitationStatus::kBadTaper;
  }
  std::array<std::uint32_t, kMaxTones> bins{};
  std::size_t tones = 0;
  if (c.kind == ExcitationKind::kMultisine) {
    const std::uint32_t p = c.period_samples;
    if (p < 64 || p > 65536 || !std::has_single_bit(p)) {
      return ExcitationStatus::kBadPeriod;
    }
    const double df = c.sample_rate_hz / p;
    const double k0 = std::max(1.0, std::ceil(c.f_start_hz / df));
    const double k1 = std::floor(c.f_end_hz / df);
    if (k1 < k0) {
      return ExcitationStatus::kBadPeriod;
    }
    // Log-spaced bins from k0 to k1, each once.
    for (std::size_t i = 0; i < kMaxTones; ++i) {
      const double f = kMaxTones == 1 ? 0.0 : static_cast<double>(i) / (kMaxTones - 1);
      const auto k = static_cast<std::uint32_t>(std::lround(k0 * std::pow(k1 / k0, f)));
      if (tones == 0 || k != bins[tones - 1]) {
        bins[tones++] = k;
      }
    }
  }

  config_ = c;
  configured_ = true;
  length_ = static_cast<std::uint64_t>(std::llround(c.duration_s * c.sample_rate_hz));
  taper_samples_ = c.kind == ExcitationKind::kPrbs
                       ? 0
                       : static_cast<std::uint64_t>(std::llround(c.taper_s * c.sample_rate_hz));
  sweep_log_ratio_ = std::log(c.f_end_hz / c.f_start_hz);
  bins_ = bins;
  tone_count_ = tones;
  for (std::size_t i = 0; i < tones; ++i) {
    // Schroeder's phases: -pi i (i + 1) / K for tone i = 0 .. K - 1.
    const auto fi = static_cast<double>(i);
    phases_[i] = -std::numbers::pi * fi * (fi + 1.0) / static_cast<double>(tones);
  }
  tone_scale_ = tones > 0 ? 1.0 / static_cast<double>(tones) : 0.0;
  if (c.kind == ExcitationKind::kPrbs) {
    prbs_divider_ = std::max<std::uint32_t>(
        1, static_cast<std::uint32_t>(std::floor(c.sample_rate_hz / (2.5 * c.f_end_hz))));
    // The shortest register whose period, (2^n - 1) bits of prbs_divider_ samples, lasts 1 /
    // f_start.
    const double bits = c.sample_rate_hz / (prbs_divider_ * c.f_start_hz);
    unsigned n = kMinPrbsOrder;
    while (n < kMaxPrbsOrder && static_cast<double>((1U << n) - 1U) < bits) {
      ++n;
    }
    prbs_order_ = n;
    prbs_taps_ = kTaps[n];
  } else {
    prbs_order_ = 0;
    prbs_taps_ = 0;
    prbs_divider_ = 1;
  }
  restart();
  return ExcitationStatus::kOk;
}

void Excitation::restart() {
  sample_ = 0;
  prbs_state_ = 1;
  prbs_hold_ = 0;
  prbs_bit_ = false;
}

double Excitation::taper(std::uint64_t n) const {
  if (taper_samples_ == 0) {
    return 1.0;
  }
  const std::uint64_t from_end = length_ - 1 - n;
  const std::uint64_t edge = std::min(n, from_end);
  if (edge >= taper_samples_) {
    return 1.0;
  }
  const double x = static_cast<double>(edge) / static_cast<double>(taper_samples_);
  return 0.5 * (1.0 - std::cos(std::numbers::pi * x));
}

double Excitation::next() {
  if (done()) {
    return 0.0;
  }
  const std::uint64_t n = sample_++;
  const double a = config_.amplitude_N_m;
  const double fs = config_.sample_rate_hz;
  switch (config_.kind) {
    case ExcitationKind::kSweep: {
      const double t = static_cast<double>(n) / fs;
      const double big_t = static_cast<double>(length_) / fs;
      const double phase = 2.0 * std::numbers::pi * config_.f_start_hz * big_t / sweep_log_ratio_ *
                           (std::exp(sweep_log_ratio_ * t / big_t) - 1.0);
      return a * taper(n) * std::sin(phase);
    }
    case ExcitationKind::kMultisine: {
      const double p = config_.period_samples;
      const auto in_period = static_cast<double>(n % config_.period_samples);
      double sum = 0.0;
      for (std::size_t i = 0; i < tone_count_; ++i) {
        sum += std::sin(2.0 * std::numbers::pi * bins_[i] * in_period / p + phases_[i]);
      }
      return a * taper(n) * tone_scale_ * sum;
    }
    case ExcitationKind::kPrbs: {
      if (prbs_hold_ == 0) {
        prbs_bit_ = (prbs_state_ & 1U) != 0;
        const std::uint32_t feedback =
            static_cast<std::uint32_t>(std::popcount(prbs_state_ & prbs_taps_)) & 1U;
        prbs_state_ = (prbs_state_ >> 1U) | (feedback << (prbs_order_ - 1U));
        prbs_hold_ = prbs_divider_;
      }
      --prbs_hold_;
      return prbs_bit_ ? a : -a;
    }
  }
  return 0.0;
}

}  // namespace gimbal::ctl
