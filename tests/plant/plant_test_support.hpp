// Shared fixtures of the plant tests: parameter variants, random states and base motions.
#pragma once

#include <random>

#include "gimbal/estimator/rotation.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim::plant::test {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A fixed base, tilted so that gravity loads both axes (on a level base the azimuth axis is
/// vertical and gravity would not touch it).
inline BaseMotion tilted_fixed_base() {
  BaseMotion b;
  b.C_n_t = est::R1(0.2) * est::R2(-0.1);
  return b;
}

/// The project defaults: mass imbalance, products of inertia, friction.
inline ctl::GimbalParams default_params() { return ctl::GimbalParams{}; }

/// The same parameters without joint friction.
inline ctl::GimbalParams without_friction(ctl::GimbalParams p) {
  p.b_a_N_m_s_rad = 0.0;
  p.b_e_N_m_s_rad = 0.0;
  return p;
}

/// Both CGs on the joint axes (G_a at a, G_m at m; m is on the azimuth axis below a).
inline ctl::GimbalParams balanced_params() {
  ctl::GimbalParams p;
  p.r_Ga_a_a_m = Vec3::Zero();
  p.r_Gm_m_m_m = Vec3::Zero();
  return p;
}

/// Balanced, and inertia tensors diagonal (principal axes along the gimbal axes).
inline ctl::GimbalParams balanced_symmetric_params() {
  ctl::GimbalParams p = balanced_params();
  p.J_Ga_a_kg_m2 = Mat3(p.J_Ga_a_kg_m2.diagonal().asDiagonal());
  p.J_Gm_m_kg_m2 = Mat3(p.J_Gm_m_kg_m2.diagonal().asDiagonal());
  return p;
}

/// Larger imbalance in every direction and a point a off the base axis, so that each
/// geometric term is exercised with a visible weight.
inline ctl::GimbalParams exaggerated_params() {
  ctl::GimbalParams p;
  p.r_a_t_t_m = Vec3(0.03, -0.02, -0.10);
  p.r_Ga_a_a_m = Vec3(0.02, -0.015, -0.08);
  p.r_m_a_a_m = Vec3(0.01, 0.02, -0.20);
  p.r_Gm_m_m_m = Vec3(0.03, 0.012, 0.025);
  return p;
}

class RandomPlantInputs {
 public:
  explicit RandomPlantInputs(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vec3 vec(double half_range) {
    return {uniform(-half_range, half_range), uniform(-half_range, half_range),
            uniform(-half_range, half_range)};
  }
  GimbalState state() {
    return {uniform(-3.0, 3.0), uniform(-1.2, 1.2), uniform(-2.0, 2.0), uniform(-2.0, 2.0)};
  }
  JointTorques torques() { return {uniform(-5.0, 5.0), uniform(-5.0, 5.0)}; }
  BaseMotion base() {
    BaseMotion b;
    b.C_n_t =
        est::R3(uniform(-3.0, 3.0)) * est::R2(uniform(-0.4, 0.4)) * est::R1(uniform(-0.4, 0.4));
    b.w_t_0_t_rad_s = vec(1.0);
    b.alpha_t_0_t_rad_s2 = vec(5.0);
    b.a_t_0_t_m_s2 = vec(4.0);
    return b;
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace gimbal::sim::plant::test
