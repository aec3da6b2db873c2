// Synthetic tuning runs for the tools/tune tests, deterministic (seeded std::mt19937_64): white
// or random-binary torque, the rigid axis exactly discretized (torque held over each sample,
// J w' = tau - b w, w[n+1] = a w[n] + (1 - a) / b tau[n - k], a = exp(-b T / J)), its exact
// transfer function, and a two-mass axis integrated with RK4. The rate sample y[n] is taken at
// the instant torque n starts, so it sees the torques up to n - 1 (minus the delay k).
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace gimbal::tune::test {

inline constexpr double kFs = 2000.0;
inline constexpr double kPeriod = 1.0 / kFs;
inline constexpr double kInertia = 0.18;         // kg m^2
inline constexpr double kFriction = 0.3;         // N m s / rad
inline constexpr std::size_t kRecord = 120'000;  // 60 s at 2 kHz

inline std::vector<double> white_noise(std::size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) {
    v = d(rng);
  }
  return x;
}

/// +-amplitude, a fair coin per sample (a pseudo-random binary sequence with a flat spectrum).
inline std::vector<double> random_binary(std::size_t n, double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> x(n);
  for (double& v : x) {
    v = (rng() & 1U) != 0 ? amplitude : -amplitude;
  }
  return x;
}

inline std::vector<double> plus(std::span<const double> a, std::span<const double> b) {
  std::vector<double> s(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    s[i] = a[i] + b[i];
  }
  return s;
}

inline std::vector<double> simulate_rigid(std::span<const double> torque, double inertia,
                                          double friction, std::size_t delay_samples) {
  const double a = std::exp(-friction * kPeriod / inertia);
  const double g = (1.0 - a) / friction;
  std::vector<double> rate(torque.size());
  double w = 0.0;
  for (std::size_t n = 0; n < torque.size(); ++n) {
    rate[n] = w;
    const double tau = n >= delay_samples ? torque[n - delay_samples] : 0.0;
    w = a * w + g * tau;
  }
  return rate;
}

/// The rigid axis with a delay of a fraction of a sample: stepped exactly over `substeps`
/// parts of each sample, the torque reaching the axis delay_substeps parts after it is held.
inline std::vector<double> simulate_rigid_substeps(std::span<const double> torque, double inertia,
                                                   double friction, std::size_t delay_substeps,
                                                   std::size_t substeps) {
  const double h = kPeriod / static_cast<double>(substeps);
  const double a = std::exp(-friction * h / inertia);
  const double g = (1.0 - a) / friction;
  std::vector<double> rate(torque.size());
  double w = 0.0;
  for (std::size_t n = 0; n < torque.size(); ++n) {
    rate[n] = w;
    for (std::size_t i = 0; i < substeps; ++i) {
      const std::size_t m = n * substeps + i;
      const double tau = m >= delay_substeps ? torque[(m - delay_substeps) / substeps] : 0.0;
      w = a * w + g * tau;
    }
  }
  return rate;
}

/// z^-k (1 - a) / (b (z - a)), z = exp(j 2 pi f T): what simulate_rigid does.
inline std::complex<double> rigid_zoh_response(double f_hz, double inertia, double friction,
                                               std::size_t delay_samples) {
  const double a = std::exp(-friction * kPeriod / inertia);
  const std::complex<double> z =
      std::exp(std::complex<double>(0.0, 2.0 * std::numbers::pi * f_hz * kPeriod));
  return std::pow(z, -static_cast<double>(delay_samples)) * (1.0 - a) / (friction * (z - a));
}

/// A rotor driving a payload through a shaft; the output is the payload's rate.
struct TwoMass {
  double rotor_inertia = 0.02;
  double payload_inertia = 0.18;
  double mode_hz = 150.0;
  double mode_damping = 0.02;
  double payload_friction = 0.3;

  [[nodiscard]] double coupled_inertia() const {
    return 1.0 / (1.0 / rotor_inertia + 1.0 / payload_inertia);
  }
  /// From w^2 = k (1 / J_r + 1 / J_p) = k / J_e.
  [[nodiscard]] double stiffness() const {
    const double w = 2.0 * std::numbers::pi * mode_hz;
    return w * w * coupled_inertia();
  }
  /// From zeta = c / (2 w J_e).
  [[nodiscard]] double shaft_damping() const {
    return 2.0 * mode_damping * 2.0 * std::numbers::pi * mode_hz * coupled_inertia();
  }
};

/// RK4 at substeps * fs with each torque held over its sample; state (twist, rotor rate,
/// payload rate).
inline std::vector<double> simulate_two_mass(std::span<const double> torque, const TwoMass& m,
                                             std::size_t substeps = 20) {
  const double k = m.stiffness();
  const double c = m.shaft_damping();
  struct State {
    double twist, rotor, payload;
  };
  const auto deriv = [&](const State& s, double tau) {
    const double shaft = k * s.twist + c * (s.rotor - s.payload);
    return State{s.rotor - s.payload, (tau - shaft) / m.rotor_inertia,
                 (shaft - m.payload_friction * s.payload) / m.payload_inertia};
  };
  const auto step = [](const State& s, const State& d, double h) {
    return State{s.twist + h * d.twist, s.rotor + h * d.rotor, s.payload + h * d.payload};
  };
  const double h = kPeriod / static_cast<double>(substeps);
  std::vector<double> rate(torque.size());
  State s{0.0, 0.0, 0.0};
  for (std::size_t n = 0; n < torque.size(); ++n) {
    rate[n] = s.payload;
    for (std::size_t i = 0; i < substeps; ++i) {
      const State k1 = deriv(s, torque[n]);
      const State k2 = deriv(step(s, k1, h / 2.0), torque[n]);
      const State k3 = deriv(step(s, k2, h / 2.0), torque[n]);
      const State k4 = deriv(step(s, k3, h), torque[n]);
      s = State{
          s.twist + h / 6.0 * (k1.twist + 2.0 * k2.twist + 2.0 * k3.twist + k4.twist),
          s.rotor + h / 6.0 * (k1.rotor + 2.0 * k2.rotor + 2.0 * k3.rotor + k4.rotor),
          s.payload + h / 6.0 * (k1.payload + 2.0 * k2.payload + 2.0 * k3.payload + k4.payload)};
    }
  }
  return rate;
}

inline double phase_error_deg(std::complex<double> estimate, std::complex<double> truth) {
  return std::abs(std::arg(estimate / truth)) * 180.0 / std::numbers::pi;
}

inline double magnitude_error(std::complex<double> estimate, std::complex<double> truth) {
  return std::abs(std::abs(estimate) / std::abs(truth) - 1.0);
}

}  // namespace gimbal::tune::test
