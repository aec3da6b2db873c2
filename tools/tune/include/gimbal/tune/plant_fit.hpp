// A parametric fit of one axis's torque -> inertial rate response:
//
//   G(jw) = exp(-jw tau) / (J jw + b) * prod_i w_i^2 / (s^2 + 2 zeta_i w_i s + w_i^2),  s = jw,
//
// with up to 4 resonances (a non-collocated two-mass mode looks like one of them). The data of
// a tuning run are sampled: the torque is held over each sample (zero-order hold) and the rate
// is read at the sample instants. A continuous model sees that hold as about half a sample of
// extra delay (and, for the 1/s of the rigid body, a magnitude that rises towards Nyquist by
// 1/sinc(w T / 2)). When the response knows its sample rate, fit_plant compares the data with
// the model's exact hold-and-sample equivalent instead (the zero-order-hold discretization of
// G with its fractional delay), so that J is not biased by the hold and delay_s is the delay
// beyond it (0 when the rate sample at n is the first to see the torque held from n - 1).
//
// Method: the bins with coherence >= min_coherence in [f_min, f_max]; the rigid part first, by
// coherence-weighted linear least squares of (J jw + b) on exp(-jw tau) / H (relative error)
// over the lowest third (in log frequency) of those bins, with a 1-D search over tau; then the
// resonances, one by one, from the peaks of |H (J jw + b)| more than 6 dB above 1 (frequency
// from the peak, damping from the half-power width); the rigid part again over all the bins
// with the resonances divided out; then everything together by Levenberg-Marquardt on the
// complex log error (log magnitude and phase), coherence-weighted.
//
// Refusals (values, never exceptions): a malformed response (sizes differ) or options; fewer
// than 8 usable bins ("too little coherence: N of M bins above 0.8 in [f_min, f_max] Hz");
// a fitted J <= 0 (the torque and the rate of opposite signs); a refinement that leaves
// non-finite residuals. Non-finite values of H are bins it does not use. Host-only.
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <string>
#include <vector>

#include "gimbal/tune/frequency_response.hpp"

namespace gimbal::tune {

inline constexpr std::size_t kMaxResonances = 4;

struct Resonance {
  double frequency_hz;
  double damping;  ///< zeta
};

struct PlantFit {
  double inertia_kg_m2 = 0.0;       ///< J
  double friction_N_m_s_rad = 0.0;  ///< b (viscous)
  double delay_s = 0.0;             ///< tau, beyond the hold when sample_rate_hz > 0
  std::vector<Resonance> resonances;
  double rms_log_error = 0.0;  ///< RMS over the bins used of |ln(G_model / H)| (nepers, rad)
  std::size_t bins_used = 0;
  double sample_rate_hz = 0.0;  ///< the hold and sampler modelled (0: a continuous fit)
};

struct FitOptions {
  double min_coherence = 0.8;
  double f_min_hz = 1.0;
  double f_max_hz = 0.0;  ///< 0: 0.45 fs (all the bins when the sample rate is not known)
  std::size_t max_resonances = kMaxResonances;
  double max_delay_s = 0.005;  ///< the upper end of the search over tau
};

[[nodiscard]] std::expected<PlantFit, std::string> fit_plant(const FrequencyResponse& r,
                                                             const FitOptions& o = {});

/// The continuous model G(j 2 pi f) above.
[[nodiscard]] std::complex<double> evaluate(const PlantFit& f, double frequency_hz);

/// What the fit compared with the data: G through a zero-order hold and a sampler at
/// f.sample_rate_hz (the same as evaluate() when that is 0). Damping is taken in [0, 0.999].
[[nodiscard]] std::complex<double> evaluate_sampled(const PlantFit& f, double frequency_hz);

}  // namespace gimbal::tune
