// The excitation a tuning run adds to one axis's torque command (docs/tuning.md), so that the
// plant's frequency response can be measured from the torque and the gyro's rate:
//
//   sweep      a logarithmic (exponential) sine sweep from f_start to f_end over the duration:
//              f(t) = f0 (f1 / f0)^(t / T), phase 2 pi f0 T / ln(f1 / f0) ((f1 / f0)^(t / T) - 1);
//              the same time per octave, so each decade gets the same energy;
//   multisine  up to kMaxTones tones, log-spaced on the grid of one period of period_samples
//              (so a Welch segment of that length sees each tone in one bin, with no leakage),
//              Schroeder phases (a low crest factor), scaled so the peak is the amplitude;
//   prbs       a maximal-length pseudo-random binary sequence of +-amplitude, each bit held for
//              clock_divider samples (its spectrum is flat to about fs / (2.5 divider) = f_end),
//              with the shortest register whose period reaches 1 / f_start.
//
// The sweep and the multisine fade in and out over taper_s (a half cosine), so that the torque
// never steps. Each of the multisine's K tones has amplitude / K, so its peak cannot exceed the
// amplitude: on a log-spaced grid Schroeder's phases do not keep the crest factor low (their
// peak reaches 0.78 K, measured over periods 64 .. 65536 and bands 0.1 .. 800 Hz), so the
// exact bound costs little, and no period's worth of work is needed to find the peak at run
// time. Deterministic: a sequence that restart() replays. Portable core: no heap, no clock, no
// exceptions; one next() is a few multiplications (sweep, PRBS) or K sines (multisine).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace gimbal::ctl {

enum class ExcitationKind : std::uint8_t { kSweep = 0, kMultisine = 1, kPrbs = 2 };

inline constexpr std::size_t kMaxTones = 32;

struct ExcitationConfig {
  ExcitationKind kind = ExcitationKind::kSweep;
  double amplitude_N_m = 0.0;  ///< peak torque; > 0
  double f_start_hz = 1.0;
  double f_end_hz = 200.0;  ///< below 0.45 x sample_rate_hz
  double duration_s = 30.0;
  double taper_s =
      0.5;  ///< sweep and multisine: fade in and out; at most duration / 4 (PRBS: none)
  double sample_rate_hz = 2000.0;
  std::uint32_t period_samples = 4096;  ///< multisine: its period (a power of two, 64 .. 65536)
};

enum class ExcitationStatus : std::uint8_t {
  kOk,
  kNotFinite,      ///< a number is NaN or infinite
  kBadAmplitude,   ///< <= 0
  kBadSampleRate,  ///< <= 0
  kBadBand,        ///< f_start <= 0, f_end <= f_start, or f_end >= 0.45 x the sample rate
  kBadDuration,    ///< <= 0, more than 1 h, or shorter than one period of f_start
  kBadTaper,       ///< sweep, multisine: < 0 or more than a quarter of the duration
  kBadPeriod,      ///< multisine: period not a power of two in 64 .. 65536, or no tone in band
};

[[nodiscard]] const char* to_string(ExcitationKind k);
[[nodiscard]] const char* to_string(ExcitationStatus s);

class Excitation {
 public:
  /// Refuses a bad config (and keeps the old one, or none). Restarts the sequence.
  [[nodiscard]] ExcitationStatus configure(const ExcitationConfig& c);
  /// The torque of the current sample, then advances (0 at and after the end, and when not
  /// configured).
  [[nodiscard]] double next();
  /// Back to sample 0.
  void restart();
  [[nodiscard]] bool done() const { return !configured_ || sample_ >= length_; }
  [[nodiscard]] std::uint64_t sample() const { return sample_; }
  /// Samples in the whole excitation.
  [[nodiscard]] std::uint64_t length_samples() const { return length_; }
  [[nodiscard]] bool configured() const { return configured_; }
  [[nodiscard]] const ExcitationConfig& config() const { return config_; }
  /// The multisine's tones (bins of its period's grid, fs / period_samples apart).
  [[nodiscard]] std::size_t tone_count() const { return tone_count_; }
  [[nodiscard]] std::uint32_t tone_bin(std::size_t i) const { return bins_[i]; }
  /// The PRBS's register length and bit hold (samples per bit).
  [[nodiscard]] unsigned prbs_order() const { return prbs_order_; }
  [[nodiscard]] std::uint32_t prbs_divider() const { return prbs_divider_; }

 private:
  [[nodiscard]] double taper(std::uint64_t n) const;

  ExcitationConfig config_{};
  bool configured_ = false;
  std::uint64_t length_ = 0;
  std::uint64_t taper_samples_ = 0;
  std::uint64_t sample_ = 0;
  // sweep
  double sweep_log_ratio_ = 0.0;  ///< ln(f1 / f0)
  // multisine
  std::array<std::uint32_t, kMaxTones> bins_{};
  std::array<double, kMaxTones> phases_{};
  std::size_t tone_count_ = 0;
  double tone_scale_ = 0.0;  ///< 1 / K
  // prbs
  unsigned prbs_order_ = 0;
  std::uint32_t prbs_taps_ = 0;
  std::uint32_t prbs_divider_ = 1;
  std::uint32_t prbs_state_ = 1;
  std::uint32_t prbs_hold_ = 0;  ///< samples left of the current bit
  bool prbs_bit_ = false;
};

}  // namespace gimbal::ctl
