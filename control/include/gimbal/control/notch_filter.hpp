// Notch (band-stop biquad) filters for the inner loop: they take a structural resonance, such
// as the torsional mode between motor and payload, out of the torque command, so that the PI
// stabilizer's gain there stays below what would make it ring.
//
// Each notch is the analog two-damping-ratio prototype
//
//     H(s) = (s^2 + 2 zeta_z w0 s + w0^2) / (s^2 + 2 zeta_p w0 s + w0^2),
//     zeta_z = zeta_p 10^(-depth_db / 20),
//
// mapped to discrete time by the bilinear transform prewarped at w0, with zeta_p chosen so
// that the discrete filter's band is bandwidth_hz wide exactly:
//
//     zeta_p = tan(pi B / fs) (1 + T0^2) / (2 T0),   T0 = tan(pi f0 / fs),
//
// (its edges f_lo, f_hi have tan(pi f_lo / fs) tan(pi f_hi / fs) = T0^2 and f_hi - f_lo = B;
// zeta_p -> B / (2 f0) for f0, B << fs). So:
//   - the gain at center_hz is exactly 10^(-depth_db / 20) (-depth_db dB);
//   - the gain is exactly 1 at DC and at the Nyquist frequency, whatever the notch;
//   - at the band's edges the gain is sqrt((1 + g0^2) / 2), g0 the center's: -3 dB for a deep
//     notch (-2.96 dB at 20 dB deep).
// Direct form II transposed, in double. Portable core: no heap, no clock, no exceptions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace gimbal::ctl {

struct NotchConfig {
  double center_hz = 0.0;
  double bandwidth_hz = 0.0;  ///< the band's width (-3 dB for a deep notch); zeta_p <= 1
  double depth_db = 0.0;      ///< attenuation at the center, (0, 80]
  bool operator==(const NotchConfig&) const = default;
};

/// Up to this many notches in cascade on one signal (an axis's torque command).
inline constexpr std::size_t kMaxNotchesPerAxis = 4;

enum class NotchStatus : std::uint8_t {
  kOk,
  kNotFinite,      ///< a parameter or the sample rate is NaN or infinite
  kBadSampleRate,  ///< sample rate <= 0
  kBadCenter,      ///< center <= 0 or >= 0.45 x the sample rate (too close to Nyquist)
  kBadBandwidth,   ///< bandwidth <= 0 or > 2 x center
  kBadDepth,       ///< depth <= 0 or > 80 dB
  kTooMany,        ///< more than kMaxNotchesPerAxis notches on one axis
};

[[nodiscard]] const char* to_string(NotchStatus s);

/// The normalized biquad: y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 (a0 = 1).
struct BiquadCoefficients {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
};

/// The coefficients of the notch c at sample_rate_hz, or the reason it is refused (then
/// `out` is left as it was).
[[nodiscard]] NotchStatus design_notch(const NotchConfig& c, double sample_rate_hz,
                                       BiquadCoefficients& out);

/// |H| and arg H (rad) of a biquad at frequency_hz.
struct FrequencyPoint {
  double gain = 1.0;
  double phase_rad = 0.0;
};
[[nodiscard]] FrequencyPoint biquad_response(const BiquadCoefficients& q, double frequency_hz,
                                             double sample_rate_hz);

class Biquad {
 public:
  Biquad() = default;
  explicit Biquad(const BiquadCoefficients& q) : q_(q) {}

  /// One sample through the filter. A non-finite input resets the state and comes out as it
  /// went in (the caller's guard sees it), so that one bad sample cannot poison the filter.
  [[nodiscard]] double step(double x);
  void reset() { s1_ = s2_ = 0.0; }
  [[nodiscard]] const BiquadCoefficients& coefficients() const { return q_; }

 private:
  BiquadCoefficients q_{};
  double s1_ = 0.0;
  double s2_ = 0.0;
};

class NotchCascade {
 public:
  /// Designs every notch in `notches` (count of them, at most kMaxNotchesPerAxis); on a refusal
  /// the cascade keeps what it had, and `failed` names the notch refused.
  [[nodiscard]] NotchStatus configure(const std::array<NotchConfig, kMaxNotchesPerAxis>& notches,
                                      std::size_t count, double sample_rate_hz,
                                      std::size_t* failed = nullptr);
  [[nodiscard]] double step(double x);
  void reset();
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] FrequencyPoint response(double frequency_hz) const;

 private:
  std::array<Biquad, kMaxNotchesPerAxis> stages_{};
  std::size_t count_ = 0;
  double sample_rate_hz_ = 1.0;
};

}  // namespace gimbal::ctl
