// Exact (Van Loan) discretization of the error model of Section 3 for one propagation step of
// length dt, with C_hat and theta_m held over the step:
//
//   d/dt [dpsi; db] = [0  C T; 0  -1/tau_b] [dpsi; db] + [C T  0; 0  I] [n; w]
//
// n: white rate noise (PSD q_n per axis), w: bias driving noise (PSD q_b = 2 sigma^2/tau_gm
// per axis), T: the roll-coupling matrix of eq. (4) (identity when the coupling is not
// modelled). Per axis i, with phi_i = exp(-dt/tau_i) and g_i(s) = tau_i (1 - exp(-s/tau_i)):
//   Phi_psi_b = C T diag(g_i(dt))
//   Q_psi_psi = C T [dt Q_n + diag(q_b,i * int_0^dt g_i^2)] T^T C^T
//   Q_psi_b   = C T diag(q_b,i * int_0^dt g_i(s) e^(-s/tau_i) ds)
//   Q_b_b     = diag(q_b,i * int_0^dt e^(-2s/tau_i) ds)
// These scalar integrals are evaluated below without cancellation, also for tau = infinity
// (random-walk limit). tests/estimator/discretization_test.cpp checks them against the
// numerical Van Loan matrix exponential.
#pragma once

#include <cmath>

namespace gimbal::est {

/// The four scalar factors of one axis for a step dt and a correlation time tau (> 0, may be
/// +infinity).
struct GaussMarkovStep {
  double phi = 1.0;   ///< e^(-dt/tau)
  double g = 0.0;     ///< int_0^dt e^(-s/tau) ds            = tau (1 - phi)
  double i_g2 = 0.0;  ///< int_0^dt g(s)^2 ds
  double i_ge = 0.0;  ///< int_0^dt g(s) e^(-s/tau) ds       = tau^2 (1 - phi)^2 / 2
  double i_e2 = 0.0;  ///< int_0^dt e^(-2 s/tau) ds          = tau (1 - phi^2) / 2
};

[[nodiscard]] inline GaussMarkovStep gauss_markov_step(double dt_s, double tau_s) {
  GaussMarkovStep r;
  const double x = std::isinf(tau_s) ? 0.0 : dt_s / tau_s;
  const double dt2 = dt_s * dt_s;
  if (x < 1e-3) {
    // Taylor series in x = dt/tau; exact in the random-walk limit x = 0.
    r.phi = std::exp(-x);
    r.g = dt_s * (1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0);
    r.i_g2 = dt2 * dt_s * (1.0 / 3.0 - x / 4.0 + 7.0 * x * x / 60.0 - x * x * x / 24.0);
    r.i_ge = dt2 * (0.5 - x / 2.0 + 7.0 * x * x / 24.0 - x * x * x / 8.0);
    r.i_e2 = dt_s * (1.0 - x + 2.0 * x * x / 3.0 - x * x * x / 3.0);
    return r;
  }
  const double one_minus_phi = -std::expm1(-x);
  r.phi = 1.0 - one_minus_phi;
  r.g = tau_s * one_minus_phi;
  const double one_minus_phi2 = -std::expm1(-2.0 * x);
  r.i_g2 = tau_s * tau_s * (dt_s - 2.0 * tau_s * one_minus_phi + 0.5 * tau_s * one_minus_phi2);
  r.i_ge = 0.5 * tau_s * tau_s * one_minus_phi * one_minus_phi;
  r.i_e2 = 0.5 * tau_s * one_minus_phi2;
  return r;
}

}  // namespace gimbal::est
