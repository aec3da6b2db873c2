// The plant model of plant_fit.hpp evaluated two ways: continuous, G(jw), and as the data see
// it, through a zero-order hold and a sampler at fs. The sampled form is the exact
// discretization of G with its delay tau = d T + theta (d whole samples, 0 <= theta < T): in
// partial fractions G(s) = exp(-s tau) sum_i r_i / (s - p_i) (distinct poles: the rigid
// -b / J and the resonances' complex pairs), each mode x' = p x + r u(t - tau) sees over one
// sample the input held from n - d - 1 for theta and from n - d for T - theta, so
//
//   H(z) = z^-d sum_i r_i (g1_i z^-1 + g2_i) / (z - exp(p_i T)),
//   g2_i = int_0^(T - theta) exp(p_i s) ds,  g1_i = exp(p_i (T - theta)) int_0^theta exp(p_i s) ds.
//
// The integrals use (exp(x) - 1) / x with its series near 0, so b = 0 (a pure inertia) is fine.
#pragma once

#include <complex>
#include <vector>

#include "gimbal/tune/plant_fit.hpp"

namespace gimbal::tune::detail {

/// The continuous model at s = j 2 pi f.
[[nodiscard]] std::complex<double> continuous_response(const PlantFit& p, double frequency_hz);

/// The product of the resonances' responses at s = j 2 pi f (1 with none).
[[nodiscard]] std::complex<double> resonance_product(const std::vector<Resonance>& resonances,
                                                     double frequency_hz);

/// The hold-and-sample equivalent at p.sample_rate_hz (set up once, evaluated per bin).
class SampledPlant {
 public:
  explicit SampledPlant(const PlantFit& p);
  [[nodiscard]] std::complex<double> at(double frequency_hz) const;

 private:
  struct Mode {
    std::complex<double> residue;
    std::complex<double> pole_z;  ///< exp(p T)
    std::complex<double> g1;
    std::complex<double> g2;
  };
  std::vector<Mode> modes_;
  double period_s_ = 0.0;
  double whole_samples_ = 0.0;  ///< d
};

}  // namespace gimbal::tune::detail
