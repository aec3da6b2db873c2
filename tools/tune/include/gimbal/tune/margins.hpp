// Stability margins and closed-loop figures of an open loop L(jw) given on a frequency grid
// (increasing frequencies, e.g. a fitted plant times a controller). Between grid points the
// magnitude is interpolated linearly in log |L| against log f, and the (unwrapped) phase
// linearly against log f.
//
//   gain crossover   |L| = 1; the phase margin 180 deg + arg L there (wrapped to (-180, 180]);
//                    of several crossovers, the one with the smallest |phase margin|;
//   phase crossover  arg L = -180 deg (mod 360); the gain margin -20 log10 |L| there; of several,
//                    the one with the smallest |gain margin| (negative: the loop is unstable
//                    for less gain, e.g. a conditionally stable one);
//   bandwidth        the first frequency where |T| = |L / (1 + L)| falls below -3 dB (0 when it
//                    is below at the first grid point or never falls on the grid).
//
// A margin that the grid does not show is +infinity with its *_found false. A malformed input
// (sizes differ, fewer than 2 points, frequencies not positive and increasing, non-finite
// values) gives NaNs and nothing found. Host-only.
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace gimbal::tune {

struct LoopMargins {
  double gain_margin_db;
  double phase_crossover_hz;
  double phase_margin_deg;
  double gain_crossover_hz;
  double closed_loop_bandwidth_hz;  ///< -3 dB of T = L / (1 + L)
  bool gain_margin_found;
  bool phase_margin_found;
};

[[nodiscard]] LoopMargins loop_margins(std::span<const double> f_hz,
                                       std::span<const std::complex<double>> L);

/// S = 1 / (1 + L), point by point.
[[nodiscard]] std::vector<std::complex<double>> sensitivity(
    std::span<const std::complex<double>> L);

/// T = L / (1 + L), point by point.
[[nodiscard]] std::vector<std::complex<double>> complementary_sensitivity(
    std::span<const std::complex<double>> L);

}  // namespace gimbal::tune
