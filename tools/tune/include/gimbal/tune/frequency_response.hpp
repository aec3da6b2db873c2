// Welch-averaged frequency responses of one axis from a tuning run: the input u[n] (torque),
// the output y[n] (gyro rate), sampled at fs. Each segment of `segment` samples has its mean
// removed and a (periodic) Hann window applied; the auto and cross spectra are averaged over
// the segments, which step by segment (1 - overlap). The bins are 1 .. segment/2 (no DC), at
// k fs / segment.
//
//   estimate_h1               open loop: H1 = S_yu / S_uu, coherence |S_yu|^2 / (S_uu S_yy);
//                             unbiased by noise on y (not by noise on u).
//   estimate_from_excitation  closed loop, with an excitation r added at the plant input
//                             (u = r + controller output): G = S_yr / S_ur, the plant, unbiased
//                             by the feedback of the measurement noise (which a plain H1 on u and
//                             y is not: the noise reaches u through the controller), and the
//                             input sensitivity S = S_ur / S_rr = 1 / (1 + C G).
//
// Refusals are values (never exceptions): different lengths, fewer samples than one segment, a
// segment that is not a power of two in [16, 2^22], an overlap outside [0, 0.9], a sample rate
// that is not finite and positive, a non-finite sample (named with its index), an input (or
// excitation) with no power. Host-only.
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <span>
#include <string>
#include <vector>

namespace gimbal::tune {

struct WelchOptions {
  std::size_t segment = 4096;  ///< samples per segment (a power of two; the bin width fs/segment)
  double overlap = 0.5;        ///< fraction of a segment shared with the next, in [0, 0.9]
};

struct FrequencyResponse {
  std::vector<double> frequency_hz;     ///< bins 1 .. segment/2
  std::vector<std::complex<double>> h;  ///< the response (0 where the input has no power)
  std::vector<double> coherence;        ///< in [0, 1]
  std::vector<double> input_psd;        ///< one-sided PSD of the input, unit^2 / Hz
  std::size_t segments = 0;             ///< segments averaged
  double sample_rate_hz = 0.0;          ///< fs of the record (fit_plant models its hold)
};

/// Closed-loop estimate: `plant` holds G = S_yr / S_ur with the coherence of y against r (its
/// input_psd is that of u); G is only as good as the poorer of that coherence and
/// input_coherence (where the fed-back noise dominates u, the u-against-r one is the lower).
struct ExcitationResponse {
  FrequencyResponse plant;
  std::vector<std::complex<double>> input_sensitivity;  ///< S = S_ur / S_rr
  std::vector<double> input_coherence;                  ///< of u against r
  std::vector<double> excitation_psd;                   ///< one-sided PSD of r
};

[[nodiscard]] std::expected<FrequencyResponse, std::string> estimate_h1(std::span<const double> u,
                                                                        std::span<const double> y,
                                                                        double fs_hz,
                                                                        const WelchOptions& o = {});

[[nodiscard]] std::expected<ExcitationResponse, std::string> estimate_from_excitation(
    std::span<const double> r, std::span<const double> u, std::span<const double> y, double fs_hz,
    const WelchOptions& o = {});

}  // namespace gimbal::tune
