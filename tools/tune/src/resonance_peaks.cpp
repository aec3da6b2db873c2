// Resonances from the peaks of the rigid fit's residual magnitude (fit_stages.hpp): the
// frequency at the peak, the damping from the half-power width (2 zeta f between the points
// where the magnitude is 1/sqrt(2) of the peak), or from the peak's height, 1 / (2 zeta), when
// the band or the usable bins end before the magnitude falls that far.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "fit_stages.hpp"
#include "plant_model.hpp"

namespace gimbal::tune::detail {

namespace {

constexpr double kPeakRatio = 2.0;  // 6 dB
constexpr double kMinDamping = 1e-3;
constexpr double kMaxDamping = 0.7;

/// Where, walking from `peak` by `dir`, the magnitude first falls below `level` (interpolated),
/// or nothing when the bins end or have a gap of more than a few bins' width first.
std::optional<double> half_power_frequency(std::span<const FitBin> bins,
                                           const std::vector<double>& mag, std::size_t peak,
                                           int dir, double level) {
  const double spacing = bins.size() > 1 ? (bins.back().frequency_hz - bins[0].frequency_hz) /
                                               static_cast<double>(bins.size() - 1)
                                         : 0.0;
  std::size_t i = peak;
  while (true) {
    if ((dir < 0 && i == 0) || (dir > 0 && i + 1 >= bins.size())) {
      return std::nullopt;
    }
    const std::size_t j = dir < 0 ? i - 1 : i + 1;
    if (std::abs(bins[j].frequency_hz - bins[i].frequency_hz) > 4.0 * spacing) {
      return std::nullopt;
    }
    if (mag[j] < level) {
      const double t = (mag[i] - level) / (mag[i] - mag[j]);
      return bins[i].frequency_hz + t * (bins[j].frequency_hz - bins[i].frequency_hz);
    }
    i = j;
  }
}

/// Within a found resonance's peak (three half-power widths or two bins): what is left there
/// after dividing it out is the estimate's error, not another mode.
bool near_found(const std::vector<Resonance>& found, double f, double spacing) {
  return std::any_of(found.begin(), found.end(), [&](const Resonance& r) {
    return std::abs(f - r.frequency_hz) < 3.0 * r.damping * r.frequency_hz + 2.0 * spacing;
  });
}

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<Resonance> find_resonances(std::span<const FitBin> bins, const RigidEstimate& rigid,
                                       std::size_t max_count) {
  std::vector<Resonance> found;
  if (bins.size() < 3) {
    return found;
  }
  std::vector<double> mag(bins.size());
  const double spacing =
      (bins.back().frequency_hz - bins[0].frequency_hz) / static_cast<double>(bins.size() - 1);
  while (found.size() < max_count) {
    for (std::size_t i = 0; i < bins.size(); ++i) {
      const double f = bins[i].frequency_hz;
      const std::complex<double> rigid_inverse(rigid.friction,
                                               2.0 * std::numbers::pi * f * rigid.inertia);
      mag[i] = std::abs(bins[i].h * rigid_inverse / resonance_product(found, f));
    }
    const double threshold = kPeakRatio * std::max(1.0, median_of(mag));
    std::optional<std::size_t> peak;
    for (std::size_t i = 1; i + 1 < bins.size(); ++i) {
      const bool local = mag[i] >= mag[i - 1] && mag[i] >= mag[i + 1];
      if (local && mag[i] > threshold && (!peak || mag[i] > mag[*peak]) &&
          !near_found(found, bins[i].frequency_hz, spacing)) {
        peak = i;
      }
    }
    if (!peak) {
      break;
    }
    const double f0 = bins[*peak].frequency_hz;
    const double level = mag[*peak] / std::numbers::sqrt2;
    const auto lo = half_power_frequency(bins, mag, *peak, -1, level);
    const auto hi = half_power_frequency(bins, mag, *peak, +1, level);
    const double zeta = lo && hi ? (*hi - *lo) / (2.0 * f0) : 1.0 / (2.0 * mag[*peak]);
    found.push_back({f0, std::clamp(zeta, kMinDamping, kMaxDamping)});
  }
  return found;
}

}  // namespace gimbal::tune::detail
