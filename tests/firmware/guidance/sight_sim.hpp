// Ideal-rate-loop simulation of the sight for the guidance tests.
//
// The stabilizer is taken as perfect: the sight's true inertial rate about y_m, z_m is the
// guidance set-point plus the gyro bias the estimator has not removed; its roll rate p_m comes
// from the base. The true attitude C_n_m is integrated exactly with exp_so3, n turning at the
// earth rate w.r.t. 0:
//   C_n_m(t + dt) = exp_so3(-w_n_0_n dt) C_n_m(t) exp_so3(w_m_0_m dt).
// The estimator is modelled by its attitude error (docs/conventions.md: C_true =
// exp(-[dpsi x]) C_hat, so C_hat = exp_so3(dpsi) C_true): a seeded constant, a first-order
// Gauss-Markov part and a white part, refreshed at the estimator rate and held in between.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "gimbal/estimator/rotation.hpp"

namespace gimbal::fw::test {

using est::Mat3;
using est::Vec3;

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
inline constexpr double kDegPerHour = kDeg / 3600.0;

struct SightTruth {
  Mat3 C_n_m = Mat3::Identity();
  Vec3 w_n_0_n = Vec3::Zero();

  void step(const Vec3& w_m_0_m_rad_s, double dt_s) {
    C_n_m = est::exp_so3(-w_n_0_n * dt_s) * C_n_m * est::exp_so3(w_m_0_m_rad_s * dt_s);
  }
  [[nodiscard]] Vec3 los_n() const { return C_n_m.col(0); }
};

struct AttitudeErrorModel {
  double constant_sigma_rad = 0.0;
  double gauss_markov_sigma_rad = 0.0;
  double gauss_markov_tau_s = 30.0;
  double white_sigma_rad = 0.0;
};

/// dpsi(t), in n, seeded and deterministic.
class AttitudeError {
 public:
  AttitudeError(const AttitudeErrorModel& m, std::uint64_t seed) : model_(m), rng_(seed) {
    constant_ = model_.constant_sigma_rad * gaussian3();
    gm_ = model_.gauss_markov_sigma_rad * gaussian3();
  }
  /// Advances by dt_s and returns the new error.
  [[nodiscard]] Vec3 next(double dt_s) {
    const double phi = std::exp(-dt_s / model_.gauss_markov_tau_s);
    gm_ = phi * gm_ + model_.gauss_markov_sigma_rad * std::sqrt(1.0 - phi * phi) * gaussian3();
    return constant_ + gm_ + model_.white_sigma_rad * gaussian3();
  }

 private:
  [[nodiscard]] Vec3 gaussian3() { return Vec3(normal_(rng_), normal_(rng_), normal_(rng_)); }
  AttitudeErrorModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 constant_ = Vec3::Zero();
  Vec3 gm_ = Vec3::Zero();
};

/// Angle between two directions (rad), exact for any size.
[[nodiscard]] inline double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The part of an attitude error dpsi (in n) that moves a sight line l_n: |dpsi x l|.
[[nodiscard]] inline double los_part(const Vec3& dpsi_n, const Vec3& l_n) {
  return dpsi_n.cross(l_n.normalized()).norm();
}

}  // namespace gimbal::fw::test
