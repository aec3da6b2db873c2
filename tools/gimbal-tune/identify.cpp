#include "identify.hpp"

#include <cmath>
#include <fmt/format.h>

namespace gimbal::tunecli {

namespace {

double measured_natural_frequency(const std::vector<double>& f,
                                  const std::vector<std::complex<double>>& l) {
  const auto past = [&](std::size_t i) { return 1.0 + l[i].real() >= 0.0 && l[i].imag() < 0.0; };
  for (std::size_t i = 0; i + 1 + kNaturalFrequencyHold <= f.size(); ++i) {
    bool held = !past(i);
    for (std::size_t k = i + 1; held && k <= i + kNaturalFrequencyHold; ++k) {
      held = past(k);
    }
    if (held && l[i].imag() < 0.0) {
      const double a = 1.0 + l[i].real();
      const double b = 1.0 + l[i + 1].real();
      const double t = a / (a - b);
      return std::exp(std::log(f[i]) + t * (std::log(f[i + 1]) - std::log(f[i])));
    }
  }
  return 0.0;
}

}  // namespace

std::expected<AxisIdentification, std::string> identify_run(const TuneSeries& run,
                                                            const IdentifyOptions& o) {
  const char* axis = to_string(run.axis);
  AxisIdentification out;
  out.axis = run.axis;
  out.samples = run.size();
  out.duration_s = static_cast<double>(run.size()) / o.sample_rate_hz;
  out.lost = run.lost;
  const double lost_fraction = static_cast<double>(run.lost) / static_cast<double>(run.size());
  if (lost_fraction > o.max_lost_fraction) {
    return std::unexpected(fmt::format(
        "{} run at {:.3f} s: {} of {} samples missing ({:.2f} % > {:.2f} %: frames lost on the "
        "bus, or ticks the firmware's loop skipped, which gimbal-fw's report counts): record "
        "again on a less loaded bus, logger or board (candump -l on the gimbal's interface)",
        axis, run.start_s, run.lost, run.size(), 100.0 * lost_fraction,
        100.0 * o.max_lost_fraction));
  }
  for (double u : run.torque_N_m) {
    out.saturated += std::abs(u) >= o.torque_limit_N_m * (1.0 - 1e-6) ? 1U : 0U;
  }
  const double saturated_fraction =
      static_cast<double>(out.saturated) / static_cast<double>(run.size());
  if (saturated_fraction > o.max_saturated_fraction) {
    return std::unexpected(fmt::format(
        "{} run at {:.3f} s: the excitation saturates the torque: {} of {} samples at the "
        "{} N m limit; lower the amplitude (GMB_CmdTune TuneAmplitude)",
        axis, run.start_s, out.saturated, run.size(), o.torque_limit_N_m));
  }
  auto r = tune::estimate_from_excitation(run.excitation_N_m, run.torque_N_m, run.gyro_rate_rad_s,
                                          o.sample_rate_hz, {.segment = o.segment, .overlap = 0.5});
  if (!r) {
    return std::unexpected(fmt::format("{} run at {:.3f} s: {}", axis, run.start_s, r.error()));
  }
  out.response = std::move(*r);
  const std::vector<std::complex<double>>& s = out.response.input_sensitivity;
  out.complementary_sensitivity.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    out.complementary_sensitivity.push_back(1.0 - s[k]);
    const bool coherent = out.response.input_coherence[k] >= o.min_input_coherence &&
                          out.response.plant.coherence[k] >= o.min_coherence &&
                          std::abs(s[k]) > 0.0;
    if (coherent) {
      out.loop_frequency_hz.push_back(out.response.plant.frequency_hz[k]);
      out.loop.push_back(1.0 / s[k] - 1.0);
    }
  }
  if (out.loop.size() < 2) {
    return std::unexpected(fmt::format(
        "{} run at {:.3f} s: too little coherence: {} bins with the plant's >= {} and the "
        "input's >= {}; a longer or stronger excitation is needed",
        axis, run.start_s, out.loop.size(), o.min_coherence, o.min_input_coherence));
  }
  out.margins = tune::loop_margins(out.loop_frequency_hz, out.loop);
  out.natural_frequency_hz = measured_natural_frequency(out.loop_frequency_hz, out.loop);
  tune::FrequencyResponse observable = out.response.plant;
  const double min_s = std::pow(10.0, o.min_sensitivity_db / 20.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (std::abs(s[k]) < min_s) {
      observable.coherence[k] = 0.0;  // fit_plant leaves the bin out
    }
  }
  auto fit = tune::fit_plant(
      observable,
      {.min_coherence = o.min_coherence, .f_min_hz = o.f_min_hz, .f_max_hz = o.f_max_hz});
  if (!fit) {
    return std::unexpected(fmt::format("{} run at {:.3f} s: {}", axis, run.start_s, fit.error()));
  }
  out.fit = std::move(*fit);
  return out;
}

}  // namespace gimbal::tunecli
