// estimate_h1 and estimate_from_excitation: ratios of the Welch spectra (welch.hpp).
#include "gimbal/tune/frequency_response.hpp"

#include <array>
#include <utility>

#include "welch.hpp"

namespace gimbal::tune {

std::expected<FrequencyResponse, std::string> estimate_h1(std::span<const double> u,
                                                          std::span<const double> y, double fs_hz,
                                                          const WelchOptions& o) {
  const std::array<detail::WelchChannel, 2> channels{{{u, "u", true}, {y, "y", false}}};
  auto s = detail::welch_spectra(channels, fs_hz, o);
  if (!s) {
    return std::unexpected(s.error());
  }
  const std::size_t bins = s->frequency_hz.size();
  FrequencyResponse r;
  r.h.reserve(bins);
  r.coherence.reserve(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const std::complex<double> syu = s->cross[1][k];
    r.h.push_back(detail::ratio_or_zero(syu, s->power[0][k]));
    r.coherence.push_back(detail::coherence_of(s->power[0][k], s->power[1][k], syu));
  }
  r.input_psd = detail::one_sided_psd(*s, 0);
  r.frequency_hz = std::move(s->frequency_hz);
  r.segments = s->segments;
  r.sample_rate_hz = fs_hz;
  return r;
}

std::expected<ExcitationResponse, std::string> estimate_from_excitation(std::span<const double> r,
                                                                        std::span<const double> u,
                                                                        std::span<const double> y,
                                                                        double fs_hz,
                                                                        const WelchOptions& o) {
  const std::array<detail::WelchChannel, 3> channels{
      {{r, "r", true}, {u, "u", true}, {y, "y", false}}};
  auto s = detail::welch_spectra(channels, fs_hz, o);
  if (!s) {
    return std::unexpected(s.error());
  }
  const std::size_t bins = s->frequency_hz.size();
  ExcitationResponse e;
  FrequencyResponse& g = e.plant;
  g.h.reserve(bins);
  g.coherence.reserve(bins);
  e.input_sensitivity.reserve(bins);
  e.input_coherence.reserve(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double srr = s->power[0][k];
    const std::complex<double> sur = s->cross[1][k];
    const std::complex<double> syr = s->cross[2][k];
    g.h.push_back(detail::ratio_or_zero(syr, sur));
    g.coherence.push_back(detail::coherence_of(srr, s->power[2][k], syr));
    e.input_sensitivity.push_back(detail::ratio_or_zero(sur, srr));
    e.input_coherence.push_back(detail::coherence_of(srr, s->power[1][k], sur));
  }
  g.input_psd = detail::one_sided_psd(*s, 1);
  e.excitation_psd = detail::one_sided_psd(*s, 0);
  g.frequency_hz = std::move(s->frequency_hz);
  g.segments = s->segments;
  g.sample_rate_hz = fs_hz;
  return e;
}

}  // namespace gimbal::tune
