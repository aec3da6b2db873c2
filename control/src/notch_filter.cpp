#include "gimbal/control/notch_filter.hpp"

#include <cmath>
#include <complex>
#include <numbers>

static_assert(gimbal::ctl::kMaxNotchesPerAxis == 4, "to_string(kTooMany) names the count");

namespace gimbal::ctl {

namespace {

constexpr double kMaxCenterFraction = 0.45;
constexpr double kMaxDepth_db = 80.0;

}  // namespace

const char* to_string(NotchStatus s) {
  switch (s) {
    case NotchStatus::kOk:
      return "ok";
    case NotchStatus::kNotFinite:
      return "a parameter is not a finite number";
    case NotchStatus::kBadSampleRate:
      return "the sample rate must be > 0";
    case NotchStatus::kBadCenter:
      return "the center must be > 0 and below 0.45 x the sample rate";
    case NotchStatus::kBadBandwidth:
      return "the bandwidth must be > 0 and narrow enough for a damping ratio <= 1";
    case NotchStatus::kBadDepth:
      return "the depth must be in (0, 80] dB";
    case NotchStatus::kTooMany:
      return "at most 4 notches per axis";
  }
  return "unknown";
}

NotchStatus design_notch(const NotchConfig& c, double sample_rate_hz, BiquadCoefficients& out) {
  if (!std::isfinite(c.center_hz) || !std::isfinite(c.bandwidth_hz) || !std::isfinite(c.depth_db) ||
      !std::isfinite(sample_rate_hz)) {
    return NotchStatus::kNotFinite;
  }
  if (sample_rate_hz <= 0.0) {
    return NotchStatus::kBadSampleRate;
  }
  if (c.center_hz <= 0.0 || c.center_hz >= kMaxCenterFraction * sample_rate_hz) {
    return NotchStatus::kBadCenter;
  }
  if (c.depth_db <= 0.0 || c.depth_db > kMaxDepth_db) {
    return NotchStatus::kBadDepth;
  }
  const double t0 = std::tan(std::numbers::pi * c.center_hz / sample_rate_hz);
  const double zeta_p = c.bandwidth_hz < 0.5 * sample_rate_hz
                            ? std::tan(std::numbers::pi * c.bandwidth_hz / sample_rate_hz) *
                                  (1.0 + t0 * t0) / (2.0 * t0)
                            : 2.0;
  if (c.bandwidth_hz <= 0.0 || !(zeta_p <= 1.0)) {
    return NotchStatus::kBadBandwidth;
  }
  const double zeta_z = zeta_p * std::pow(10.0, -c.depth_db / 20.0);
  // s = k (1 - 1/z) / (1 + 1/z) with k = 1 / tan(pi f0 / fs) puts the analog w0 = 1 at f0.
  const double k = 1.0 / t0;
  const double k2 = k * k;
  const double a0 = k2 + 2.0 * zeta_p * k + 1.0;
  out.b0 = (k2 + 2.0 * zeta_z * k + 1.0) / a0;
  out.b1 = 2.0 * (1.0 - k2) / a0;
  out.b2 = (k2 - 2.0 * zeta_z * k + 1.0) / a0;
  out.a1 = out.b1;
  out.a2 = (k2 - 2.0 * zeta_p * k + 1.0) / a0;
  return NotchStatus::kOk;
}

FrequencyPoint biquad_response(const BiquadCoefficients& q, double frequency_hz,
                               double sample_rate_hz) {
  const double w = 2.0 * std::numbers::pi * frequency_hz / sample_rate_hz;
  const std::complex<double> z1 = std::polar(1.0, -w);  // 1 / z
  const std::complex<double> h = (q.b0 + z1 * (q.b1 + z1 * q.b2)) / (1.0 + z1 * (q.a1 + z1 * q.a2));
  return {.gain = std::abs(h), .phase_rad = std::arg(h)};
}

double Biquad::step(double x) {
  if (!std::isfinite(x)) {
    reset();
    return x;
  }
  const double y = q_.b0 * x + s1_;
  s1_ = q_.b1 * x - q_.a1 * y + s2_;
  s2_ = q_.b2 * x - q_.a2 * y;
  return y;
}

NotchStatus NotchCascade::configure(const std::array<NotchConfig, kMaxNotchesPerAxis>& notches,
                                    std::size_t count, double sample_rate_hz, std::size_t* failed) {
  if (count > kMaxNotchesPerAxis) {
    return NotchStatus::kTooMany;
  }
  std::array<Biquad, kMaxNotchesPerAxis> designed{};
  for (std::size_t i = 0; i < count; ++i) {
    BiquadCoefficients q;
    if (const NotchStatus st = design_notch(notches[i], sample_rate_hz, q);
        st != NotchStatus::kOk) {
      if (failed != nullptr) {
        *failed = i;
      }
      return st;
    }
    designed[i] = Biquad(q);
  }
  stages_ = designed;
  count_ = count;
  sample_rate_hz_ = sample_rate_hz;
  return NotchStatus::kOk;
}

double NotchCascade::step(double x) {
  for (std::size_t i = 0; i < count_; ++i) {
    x = stages_[i].step(x);
  }
  return x;
}

void NotchCascade::reset() {
  for (Biquad& b : stages_) {
    b.reset();
  }
}

FrequencyPoint NotchCascade::response(double frequency_hz) const {
  FrequencyPoint p;
  for (std::size_t i = 0; i < count_; ++i) {
    const FrequencyPoint s =
        biquad_response(stages_[i].coefficients(), frequency_hz, sample_rate_hz_);
    p.gain *= s.gain;
    p.phase_rad += s.phase_rad;
  }
  return p;
}

}  // namespace gimbal::ctl
