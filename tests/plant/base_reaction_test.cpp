// Reaction of the unpowered gimbal to a yaw motion of the revolving base.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/plant/integrator.hpp"
#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

using test::Vec3;

constexpr double kBaseStep_s = 1.0 / 2000.0;
constexpr double kYawRate_rad_s = 1.0;

// Base yaw rate rising smoothly from 0 to kYawRate over kRamp_s (C1: the angular acceleration
// is a raised cosine), then constant. Level base, point t at rest.
constexpr double kRamp_s = 0.05;
BaseMotion yaw_ramp(double t_s) {
  BaseMotion b;
  double yaw_rad = 0.0;
  if (t_s < kRamp_s) {
    const double x = 2.0 * std::numbers::pi * t_s / kRamp_s;
    b.w_t_0_t_rad_s.z() = kYawRate_rad_s * (t_s / kRamp_s - std::sin(x) / (2.0 * std::numbers::pi));
    b.alpha_t_0_t_rad_s2.z() = kYawRate_rad_s / kRamp_s * (1.0 - std::cos(x));
    yaw_rad = kYawRate_rad_s *
              (0.5 * t_s * t_s / kRamp_s +
               kRamp_s * (std::cos(x) - 1.0) / (4.0 * std::numbers::pi * std::numbers::pi));
  } else {
    b.w_t_0_t_rad_s.z() = kYawRate_rad_s;
    yaw_rad = kYawRate_rad_s * (t_s - 0.5 * kRamp_s);
  }
  b.C_n_t = est::R3(yaw_rad);
  return b;
}

// In absolute coordinates (azimuth angle in n, elevation) the Lagrangian of a frictionless
// gimbal does not depend on a base yaw about the vertical axis through point a: nothing the
// base does reaches the gimbal through the azimuth joint (gravity is vertical and the
// products of inertia only couple the two gimbal axes). A gimbal at rest stays at rest in
// inertial space while the joint angle runs backwards under it. Point a sits off the yaw
// axis here, so it is carried around a circle too: with balanced bodies that translation
// does not turn them either.
TEST(GimbalBaseReaction, FrictionlessGimbalIsolatesTheSightFromABaseYawStep) {
  ctl::GimbalParams p = test::without_friction(test::balanced_params());  // J with products
  p.r_a_t_t_m = Vec3(0.04, -0.03, -0.10);
  const GimbalDynamics dyn(p);
  GimbalState s{0.2, 0.3, 0.0, 0.0};
  double max_w_m = 0.0;
  const int steps = 2000;  // 1 s
  for (int i = 0; i < steps; ++i) {
    const double t_s = i * kBaseStep_s;
    s = rk4_step(dyn, s, t_s, kBaseStep_s, JointTorques{}, yaw_ramp);
    const GimbalKinematics k = dyn.kinematics(s, yaw_ramp(t_s + kBaseStep_s));
    max_w_m = std::max(max_w_m, k.w_m_0_m_rad_s.norm());
  }
  EXPECT_LT(max_w_m, 1e-9);  // inertial yaw rate r_m included: the sight does not turn
  EXPECT_NEAR(s.psi_m_rate_rad_s, -kYawRate_rad_s, 1e-9);
  EXPECT_NEAR(s.theta_m_rate_rad_s, 0.0, 1e-9);
  // Over 1 s the base turned by 0.975 rad; the joint angle undid it exactly.
  EXPECT_NEAR(s.psi_m_rad, 0.2 - kYawRate_rad_s * (1.0 - 0.5 * kRamp_s), 1e-8);
}

// Just after an instantaneous base yaw step Omega the gimbal is still at rest in inertial
// space (psi_m_dot = -Omega). The azimuth friction b_a (psi_m_dot) then drags it along:
// J r_a' = -b_a (r_a - Omega), r_a = Omega (1 - exp(-t b_a / J)), with J the yaw inertia of
// both bodies about z_a (balanced, principal axes, theta_m = 0: J = J_Ga_zz + J_Gm_zz).
TEST(GimbalBaseReaction, AzimuthFrictionDragsTheGimbalAlongWithTimeConstantJOverB) {
  const ctl::GimbalParams p = test::balanced_symmetric_params();
  const GimbalDynamics dyn(p);
  BaseMotion base;
  base.w_t_0_t_rad_s = Vec3(0.0, 0.0, kYawRate_rad_s);
  auto base_at = [&base](double) -> const BaseMotion& { return base; };  // C_n_t does not matter
  const double J_kg_m2 = p.J_Ga_a_kg_m2(2, 2) + p.J_Gm_m_kg_m2(2, 2);
  const double tau_s = J_kg_m2 / p.b_a_N_m_s_rad;

  GimbalState s{0.0, 0.0, -kYawRate_rad_s, 0.0};
  double t_s = 0.0;
  double t_cross_s = -1.0;  // when r_a reaches Omega (1 - 1/e)
  double prev_r_a = 0.0;
  double max_curve_error = 0.0;
  const double target = kYawRate_rad_s * (1.0 - std::exp(-1.0));
  while (t_s < 4.0 * tau_s) {
    s = rk4_step(dyn, s, t_s, kBaseStep_s, JointTorques{}, base_at);
    t_s += kBaseStep_s;
    const double r_a = dyn.kinematics(s, base).w_a_0_a_rad_s.z();
    if (t_cross_s < 0.0 && r_a >= target) {
      t_cross_s = t_s - kBaseStep_s * (r_a - target) / (r_a - prev_r_a);
    }
    prev_r_a = r_a;
    const double expected = kYawRate_rad_s * (1.0 - std::exp(-t_s / tau_s));
    max_curve_error = std::max(max_curve_error, std::abs(r_a - expected));
    EXPECT_NEAR(s.theta_m_rate_rad_s, 0.0, 1e-12);
  }
  EXPECT_NEAR(t_cross_s, tau_s, 0.01 * tau_s);
  EXPECT_LT(max_curve_error, 0.01 * kYawRate_rad_s);
}

}  // namespace
}  // namespace gimbal::sim::plant
