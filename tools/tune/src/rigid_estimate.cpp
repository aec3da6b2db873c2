// The rigid part's linear least squares (fit_stages.hpp): for a fixed tau, with
// X = exp(-jw tau) P / H = b + j w J + error and weights c / |X|^2 (relative error, c the
// coherence), b and J decouple: b = sum v Re X / sum v, J = sum v w Im X / sum v w^2.
#include <cmath>
#include <limits>
#include <numbers>

#include "fit_stages.hpp"
#include "plant_model.hpp"

namespace gimbal::tune::detail {

namespace {

struct RigidTrial {
  double inertia;
  double friction;
  double cost;
};

RigidTrial rigid_at_delay(std::span<const FitBin> bins, std::span<const std::complex<double>> p,
                          double tau) {
  double sv = 0.0;
  double svx = 0.0;
  double svw2 = 0.0;
  double svwy = 0.0;
  std::vector<std::complex<double>> x(bins.size());
  std::vector<double> v(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double w = 2.0 * std::numbers::pi * bins[i].frequency_hz;
    x[i] = std::exp(std::complex<double>(0.0, -w * tau)) * p[i] / bins[i].h;
    v[i] = bins[i].weight / std::norm(x[i]);
    sv += v[i];
    svx += v[i] * x[i].real();
    svw2 += v[i] * w * w;
    svwy += v[i] * w * x[i].imag();
  }
  RigidTrial t{svwy / svw2, svx / sv, 0.0};
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double w = 2.0 * std::numbers::pi * bins[i].frequency_hz;
    t.cost += v[i] * std::norm(x[i] - std::complex<double>(t.friction, w * t.inertia));
  }
  return t;
}

}  // namespace

RigidEstimate fit_rigid(std::span<const FitBin> bins, const std::vector<Resonance>& resonances,
                        double tau_max, std::size_t steps) {
  std::vector<std::complex<double>> p(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) {
    p[i] = resonance_product(resonances, bins[i].frequency_hz);
  }
  RigidEstimate best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k <= steps; ++k) {
    const double tau = tau_max * static_cast<double>(k) / static_cast<double>(steps);
    const RigidTrial t = rigid_at_delay(bins, p, tau);
    if (t.cost < best_cost) {
      best_cost = t.cost;
      best = {t.inertia, t.friction, tau};
    }
  }
  return best;
}

}  // namespace gimbal::tune::detail
