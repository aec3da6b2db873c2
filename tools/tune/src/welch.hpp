// The Welch averaging shared by estimate_h1 and estimate_from_excitation: the checks of the
// record and the options, and the auto and cross spectra of up to three channels summed over
// the segments (the callers only take ratios of them, so they stay unscaled).
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <span>
#include <string>
#include <vector>

#include "gimbal/tune/frequency_response.hpp"

namespace gimbal::tune::detail {

struct WelchChannel {
  std::span<const double> samples;
  const char* name;  ///< in messages: "u", "y", "r"
  bool needs_power;  ///< refused when constant (a ratio divides by its spectrum)
};

struct WelchSpectra {
  std::vector<double> frequency_hz;                      ///< bins 1 .. segment/2
  std::vector<std::vector<double>> power;                ///< [channel][bin]: sum |X_c|^2
  std::vector<std::vector<std::complex<double>>> cross;  ///< [channel][bin]: sum X_c conj(X_0)
  std::size_t segments = 0;
  std::vector<double> psd_scale;  ///< [bin]: power times this is the one-sided PSD
};

[[nodiscard]] std::expected<WelchSpectra, std::string> welch_spectra(
    std::span<const WelchChannel> channels, double fs_hz, const WelchOptions& o);

/// num / den, or 0 where den is 0 (a bin with no power) or the ratio is not finite.
[[nodiscard]] std::complex<double> ratio_or_zero(std::complex<double> num,
                                                 std::complex<double> den);

/// |pxy|^2 / (pxx pyy) in [0, 1], 0 where either has no power.
[[nodiscard]] double coherence_of(double pxx, double pyy, std::complex<double> pxy);

[[nodiscard]] std::vector<double> one_sided_psd(const WelchSpectra& s, std::size_t channel);

}  // namespace gimbal::tune::detail
