// The plant model, continuous and sampled (plant_model.hpp), and the public evaluate()s.
#include "plant_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gimbal::tune {

namespace detail {

namespace {

using cplx = std::complex<double>;

constexpr double kMaxSampledDamping = 0.999;  // complex poles: the partial fractions are distinct

/// (exp(x) - 1) / x, with its series where the subtraction would lose digits.
cplx expm1_over_x(cplx x) {
  if (std::abs(x) < 1e-5) {
    return 1.0 + x / 2.0 + x * x / 6.0;
  }
  return (std::exp(x) - 1.0) / x;
}

/// int_0^t exp(p s) ds.
cplx integral_of_exp(cplx p, double t) { return t * expm1_over_x(p * t); }

std::vector<cplx> model_poles(const PlantFit& p, cplx& gain) {
  std::vector<cplx> poles;
  poles.emplace_back(-p.friction_N_m_s_rad / p.inertia_kg_m2, 0.0);
  gain = 1.0 / p.inertia_kg_m2;
  for (const Resonance& r : p.resonances) {
    const double w = 2.0 * std::numbers::pi * r.frequency_hz;
    const double z = std::clamp(r.damping, 0.0, kMaxSampledDamping);
    const double wd = w * std::sqrt(1.0 - z * z);
    poles.emplace_back(-z * w, wd);
    poles.emplace_back(-z * w, -wd);
    gain *= w * w;
  }
  // Two equal modes would make the partial fractions singular: part them by a relative 1e-9.
  for (std::size_t i = 1; i < poles.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (std::abs(poles[i] - poles[j]) <= 1e-12 * std::max(1.0, std::abs(poles[i]))) {
        poles[i] *= 1.0 + 1e-9;
      }
    }
  }
  return poles;
}

}  // namespace

cplx resonance_product(const std::vector<Resonance>& resonances, double frequency_hz) {
  const cplx s(0.0, 2.0 * std::numbers::pi * frequency_hz);
  cplx g = 1.0;
  for (const Resonance& r : resonances) {
    const double w = 2.0 * std::numbers::pi * r.frequency_hz;
    g *= w * w / (s * s + 2.0 * r.damping * w * s + w * w);
  }
  return g;
}

cplx continuous_response(const PlantFit& p, double frequency_hz) {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const cplx s(0.0, w);
  return std::exp(cplx(0.0, -w * p.delay_s)) / (p.inertia_kg_m2 * s + p.friction_N_m_s_rad) *
         resonance_product(p.resonances, frequency_hz);
}

SampledPlant::SampledPlant(const PlantFit& p) : period_s_(1.0 / p.sample_rate_hz) {
  const double t = period_s_;
  whole_samples_ = std::floor(p.delay_s / t);
  const double theta = std::clamp(p.delay_s - whole_samples_ * t, 0.0, t);
  cplx gain;
  const std::vector<cplx> poles = model_poles(p, gain);
  modes_.reserve(poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) {
    cplx den = 1.0;
    for (std::size_t j = 0; j < poles.size(); ++j) {
      if (j != i) {
        den *= poles[i] - poles[j];
      }
    }
    const cplx pi = poles[i];
    modes_.push_back({gain / den, std::exp(pi * t),
                      std::exp(pi * (t - theta)) * integral_of_exp(pi, theta),
                      integral_of_exp(pi, t - theta)});
  }
}

cplx SampledPlant::at(double frequency_hz) const {
  const double wt = 2.0 * std::numbers::pi * frequency_hz * period_s_;
  const cplx z = std::exp(cplx(0.0, wt));
  const cplx zinv = std::conj(z);
  cplx sum = 0.0;
  for (const Mode& m : modes_) {
    sum += m.residue * (m.g1 * zinv + m.g2) / (z - m.pole_z);
  }
  return sum * std::exp(cplx(0.0, -wt * whole_samples_));
}

}  // namespace detail

std::complex<double> evaluate(const PlantFit& f, double frequency_hz) {
  return detail::continuous_response(f, frequency_hz);
}

std::complex<double> evaluate_sampled(const PlantFit& f, double frequency_hz) {
  if (!(f.sample_rate_hz > 0.0) || !std::isfinite(f.sample_rate_hz) || !(f.inertia_kg_m2 != 0.0)) {
    return detail::continuous_response(f, frequency_hz);
  }
  return detail::SampledPlant(f).at(frequency_hz);
}

}  // namespace gimbal::tune
