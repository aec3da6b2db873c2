// First-order Gauss-Markov process sampled exactly (eq. 20 of the paper):
//   b_{k+1} = e^{-dt/tau} b_k + sigma sqrt(1 - e^{-2 dt/tau}) w_k,  w_k ~ N(0, 1),
// started from its stationary distribution b_0 ~ N(0, sigma^2). Its variance is sigma^2 at
// every sample and its autocorrelation at lag L is e^{-L/tau}.
//
// One draw per start() and per step(), whatever sigma is (also sigma = 0), so that changing one
// process's parameters never shifts the numbers another process sharing the stream receives.
#pragma once

#include <cmath>

#include "gimbal/scenario/random.hpp"

namespace gimbal::sim {

class GaussMarkov {
 public:
  GaussMarkov() = default;
  /// sigma >= 0 (stationary standard deviation), tau_s > 0, dt_s > 0 (sample period);
  /// the config validation guarantees them.
  GaussMarkov(double sigma, double tau_s, double dt_s)
      : sigma_(sigma),
        phi_(std::exp(-dt_s / tau_s)),
        drive_(sigma * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s))) {}

  /// Draws b_0 from the stationary distribution.
  void start(Rng& rng) { value_ = sigma_ * rng.gaussian(); }
  /// Advances one sample period; returns the new value.
  double step(Rng& rng) {
    value_ = phi_ * value_ + drive_ * rng.gaussian();
    return value_;
  }

  [[nodiscard]] double value() const { return value_; }
  [[nodiscard]] double phi() const { return phi_; }
  [[nodiscard]] double drive_sigma() const { return drive_; }

 private:
  double sigma_ = 0.0;
  double phi_ = 0.0;
  double drive_ = 0.0;
  double value_ = 0.0;
};

}  // namespace gimbal::sim
