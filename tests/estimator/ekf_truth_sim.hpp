// A truth model that matches the filter's own assumptions exactly, for the sign and
// consistency tests: the body turns at a constant rate relative to n, the joints are fixed,
// the bias follows the filter's model (random walk or Gauss-Markov with the filter's tau), the
// rate noise and the measurement noise are white with the filter's densities. With the
// filter's ins_error_model kGaussMarkov, the INS's Euler errors are the filter's Gauss-Markov
// processes (from their stationary distribution) plus its white part.
#pragma once

#include <random>

#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est::testing {

class EkfTruthSim {
 public:
  EkfTruthSim(const EkfConfig& c, std::uint64_t seed, const JointAngles& joints,
              const Vec3& w_b_n_b_rad_s, const Vec3& b0_rad_s)
      : config_(c), rng_(seed), joints_(joints), w_b_n_b_(w_b_n_b_rad_s), b_(b0_rad_s) {
    c_n_b_ = C_n_b_from_euler(0.05, -0.03, 0.8);
    w_ie_n_ = c.earth_rate_enabled ? earth_rate_n(c.latitude_rad) : Vec3::Zero();
    if (gauss_markov()) {
      for (int k = 0; k < 3; ++k) {
        e_(k) = c.ins_euler_sigma_rad(k) * normal_(rng_);
      }
    }
  }

  /// Advance the truth by dt (in `substeps` pieces) and return the raw increment of the gyros.
  RateIncrement step(double dt, int substeps = 5) {
    const double h = dt / substeps;
    Vec3 dtheta = Vec3::Zero();
    const Mat3 t = coupling();
    for (int i = 0; i < substeps; ++i) {
      const Vec3 w_m_0_m = C_b_m(joints_).transpose() * (w_b_n_b_ + c_n_b_.transpose() * w_ie_n_);
      Vec3 noise;
      for (int k = 0; k < 3; ++k) {
        noise(k) = config_.arw_rad_sqrt_s(k) / std::sqrt(h) * normal_(rng_);
      }
      dtheta += (w_m_0_m + t * (b_ + noise)) * h;
      c_n_b_ = c_n_b_ * exp_so3(w_b_n_b_ * h);
      // Bias: exact GM/random-walk step with the filter's parameters.
      for (int k = 0; k < 3; ++k) {
        const double q = 2.0 * config_.bias_instability_rad_s(k) *
                         config_.bias_instability_rad_s(k) / config_.bias_instability_tau_s(k);
        const double tau = config_.bias_state_tau_s(k);
        const double phi = std::isinf(tau) ? 1.0 : std::exp(-h / tau);
        const double var = std::isinf(tau) ? q * h : q * tau / 2.0 * (1.0 - phi * phi);
        b_(k) = phi * b_(k) + std::sqrt(var) * normal_(rng_);
      }
      if (gauss_markov()) {
        for (int k = 0; k < 3; ++k) {
          const double phi = std::exp(-h / config_.ins_error_tau_s(k));
          e_(k) = phi * e_(k) +
                  config_.ins_euler_sigma_rad(k) * std::sqrt(1.0 - phi * phi) * normal_(rng_);
        }
      }
    }
    return {dtheta, dt, joints_.theta_m_rad};
  }

  AttitudeMeasurement measure() {
    const Vec3 e = euler_from_C_n_b(c_n_b_);
    AttitudeMeasurement z;
    const Vec3 white =
        gauss_markov() ? config_.ins_euler_white_sigma_rad : config_.ins_euler_sigma_rad;
    z.roll_rad = e.x() + e_.x() + white.x() * normal_(rng_);
    z.pitch_rad = e.y() + e_.y() + white.y() * normal_(rng_);
    z.yaw_rad = e.z() + e_.z() + white.z() * normal_(rng_);
    z.joints.psi_t_rad = joints_.psi_t_rad + config_.encoder_sigma_rad.x() * normal_(rng_);
    z.joints.psi_m_rad = joints_.psi_m_rad + config_.encoder_sigma_rad.y() * normal_(rng_);
    z.joints.theta_m_rad = joints_.theta_m_rad + config_.encoder_sigma_rad.z() * normal_(rng_);
    return z;
  }

  [[nodiscard]] Mat3 C_n_m() const { return c_n_b_ * C_b_m(joints_); }
  [[nodiscard]] const Vec3& bias() const { return b_; }

  /// True error state of a filter: C_true = (I - [dpsi x]) C_hat, db = b_true - b_hat.
  [[nodiscard]] Vec6 error_of(const AttitudeBiasEkf& ekf) const {
    Vec6 dx;
    dx.head<3>() = log_so3(ekf.C_n_m() * C_n_m().transpose());
    dx.tail<3>() = b_ - ekf.bias_rad_s();
    return dx;
  }
  /// The same with the INS Euler-error states: [dpsi, db, e_true - e_hat].
  [[nodiscard]] Eigen::Matrix<double, 9, 1> error9_of(const AttitudeBiasEkf& ekf) const {
    Eigen::Matrix<double, 9, 1> dx;
    dx.head<6>() = error_of(ekf);
    dx.tail<3>() = e_ - ekf.ins_error_rad();
    return dx;
  }
  [[nodiscard]] const Vec3& ins_error() const { return e_; }

 private:
  [[nodiscard]] bool gauss_markov() const {
    return config_.ins_error_model == InsErrorModel::kGaussMarkov;
  }
  Mat3 coupling() const {
    Mat3 t = Mat3::Identity();
    if (config_.model_roll_coupling) {
      t(0, 2) = -std::tan(joints_.theta_m_rad);
    }
    return t;
  }

  EkfConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  JointAngles joints_;
  Vec3 w_b_n_b_;
  Vec3 b_;
  Vec3 e_ = Vec3::Zero();  ///< the INS's Gauss-Markov Euler errors
  Mat3 c_n_b_;
  Vec3 w_ie_n_;
};

}  // namespace gimbal::est::testing
