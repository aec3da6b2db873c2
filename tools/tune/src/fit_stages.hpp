// The stages of fit_plant before the joint refinement: the bins it uses, the rigid part by
// linear least squares with a search over the delay, and the resonances from the peaks.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "gimbal/tune/plant_fit.hpp"

namespace gimbal::tune::detail {

struct FitBin {
  double frequency_hz;
  std::complex<double> h;
  double weight;  ///< the coherence
};

struct RigidEstimate {
  double inertia = 0.0;
  double friction = 0.0;
  double delay_s = 0.0;  ///< continuous: includes the hold's half sample
};

/// (J jw + b) fitted to exp(-jw tau) P(jw) / H (P the resonances' product), minimising the
/// weighted relative error, for the tau among `steps` + 1 values in [0, tau_max] that fits best.
[[nodiscard]] RigidEstimate fit_rigid(std::span<const FitBin> bins,
                                      const std::vector<Resonance>& resonances, double tau_max,
                                      std::size_t steps);

/// Up to max_count resonances, one at a time, from the highest peak of |H (J jw + b)| divided
/// by the resonances found so far, while it is a local maximum more than 6 dB above 1 (and
/// above the median, so a mis-scaled J does not make a peak of a plateau).
[[nodiscard]] std::vector<Resonance> find_resonances(std::span<const FitBin> bins,
                                                     const RigidEstimate& rigid,
                                                     std::size_t max_count);

}  // namespace gimbal::tune::detail
