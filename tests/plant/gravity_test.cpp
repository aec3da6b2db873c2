// Static equilibria and gravity torques of the gimbal plant.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

using test::Vec3;

constexpr double kAngles_rad[] = {-1.2, -0.6, -0.1, 0.0, 0.25, 0.7, 1.3};

TEST(GimbalGravity, BalancedGimbalOnLevelFixedBaseHasExactlyZeroAcceleration) {
  const GimbalDynamics dyn(test::balanced_params());
  const BaseMotion level{};  // C_n_t = I, at rest
  for (const double psi : kAngles_rad) {
    for (const double theta : kAngles_rad) {
      const JointAccelerations qdd = dyn.accelerations({psi, theta, 0.0, 0.0}, level, {});
      EXPECT_EQ(qdd.psi_m_rad_s2, 0.0) << psi << " " << theta;
      EXPECT_EQ(qdd.theta_m_rad_s2, 0.0) << psi << " " << theta;
    }
  }
}

// Elevation CG forward of the axis by r_x (along the boresight x_m). At theta_m = 0 on a level
// base x_m is horizontal and z_m points down (NED); positive theta_m (about +y_m) turns x_m
// towards -z, i.e. raises the nose (C_a_m e_x = (cos, 0, -sin)). A forward CG makes the nose
// fall, so the gravity torque about +y_m is negative, largest when x_m is horizontal and zero
// when it points straight up or down: tau_g = -m_m g r_x cos(theta_m). The motor holds the
// payload with +m_m g r_x cos(theta_m), and left alone the payload accelerates nose down.
TEST(GimbalGravity, ElevationGravityTorqueIsMinusMgRxCosTheta) {
  ctl::GimbalParams p = test::balanced_params();
  const double r_x_m = 0.004;
  p.r_Gm_m_m_m = Vec3(r_x_m, 0.0, 0.0);
  const GimbalDynamics dyn(p);
  const BaseMotion level{};
  for (const double psi : kAngles_rad) {
    for (const double theta : kAngles_rad) {
      const GimbalState s{psi, theta, 0.0, 0.0};
      const double tau_g_N_m = -p.m_m_kg * p.g_m_s2 * r_x_m * std::cos(theta);
      const JointTorques hold = dyn.inverse_dynamics(s, {}, level);
      EXPECT_NEAR(hold.tau_e_N_m, -tau_g_N_m, 1e-12);
      EXPECT_NEAR(hold.tau_a_N_m, 0.0, 1e-12);  // gravity is along the azimuth axis
      // Holding torque gives rest; no torque gives M qdd = [0, tau_g], nose down.
      const JointAccelerations held = dyn.accelerations(s, level, hold);
      EXPECT_NEAR(held.psi_m_rad_s2, 0.0, 1e-12);
      EXPECT_NEAR(held.theta_m_rad_s2, 0.0, 1e-12);
      const JointAccelerations free = dyn.accelerations(s, level, {});
      const Eigen::Vector2d m_qdd =
          dyn.mass_matrix_kg_m2(theta) * Eigen::Vector2d(free.psi_m_rad_s2, free.theta_m_rad_s2);
      EXPECT_NEAR(m_qdd(0), 0.0, 1e-12);
      EXPECT_NEAR(m_qdd(1), tau_g_N_m, 1e-12);
      EXPECT_LT(free.theta_m_rad_s2, 0.0);
    }
  }
}

// CG below the elevation axis (+z_m, NED down at theta_m = 0): a pendulum. Raising the nose
// (theta_m > 0) swings the CG backwards (C_a_m e_z = (sin, 0, cos)) and gravity pulls it back:
// tau_g = -m_m g r_z sin(theta_m), a restoring torque, so K_g = +m_m g r_z at theta_m = 0.
TEST(GimbalGravity, CgBelowElevationAxisIsARestoringPendulum) {
  ctl::GimbalParams p = test::balanced_params();
  const double r_z_m = 0.003;
  p.r_Gm_m_m_m = Vec3(0.0, 0.0, r_z_m);
  const GimbalDynamics dyn(p);
  for (const double theta : kAngles_rad) {
    const JointTorques hold = dyn.inverse_dynamics({0.4, theta, 0.0, 0.0}, {}, BaseMotion{});
    EXPECT_NEAR(hold.tau_e_N_m, p.m_m_kg * p.g_m_s2 * r_z_m * std::sin(theta), 1e-12);
    const JointAccelerations free = dyn.accelerations({0.4, theta, 0.0, 0.0}, BaseMotion{}, {});
    if (theta != 0.0) {
      EXPECT_LT(free.theta_m_rad_s2 * theta, 0.0) << theta;
    }
  }
}

// Tilting the base by beta about its x axis (roll, C_n_t = R1(beta)) tips the azimuth axis;
// an azimuth CG offset then feels a gravity torque about z_a. With r_Ga along +x_a and
// psi_m = 0, gravity in t is g (0, sin(beta), cos(beta)); the torque is
// (r x m g)_z = m_a g r_x sin(beta) (the CG swings toward +y_t, the downhill side).
TEST(GimbalGravity, TiltedBaseGivesAzimuthGravityTorque) {
  ctl::GimbalParams p = test::balanced_params();
  const double r_x_m = 0.01;
  p.r_Ga_a_a_m = Vec3(r_x_m, 0.0, 0.0);
  const GimbalDynamics dyn(p);
  for (const double beta : kAngles_rad) {
    BaseMotion tilted;
    tilted.C_n_t = est::R1(beta);
    const JointTorques hold = dyn.inverse_dynamics({0.0, 0.3, 0.0, 0.0}, {}, tilted);
    EXPECT_NEAR(hold.tau_a_N_m, -p.m_a_kg * p.g_m_s2 * r_x_m * std::sin(beta), 1e-12) << beta;
    EXPECT_NEAR(hold.tau_e_N_m, 0.0, 1e-12) << beta;
  }
}

TEST(GimbalGravity, FreeFallingBaseCancelsTheImbalanceTorques) {
  const ctl::GimbalParams p = test::exaggerated_params();
  const GimbalDynamics dyn(p);
  test::RandomPlantInputs rnd(7);
  for (int trial = 0; trial < 50; ++trial) {
    BaseMotion falling;
    falling.C_n_t = rnd.base().C_n_t;
    falling.a_t_0_t_m_s2 = falling.C_n_t.transpose() * Vec3(0.0, 0.0, p.g_m_s2);
    const GimbalState s{rnd.uniform(-3.0, 3.0), rnd.uniform(-1.2, 1.2), 0.0, 0.0};
    const JointAccelerations qdd = dyn.accelerations(s, falling, {});
    EXPECT_NEAR(qdd.psi_m_rad_s2, 0.0, 1e-12);
    EXPECT_NEAR(qdd.theta_m_rad_s2, 0.0, 1e-12);
  }
}

// Equivalence principle: a level base accelerating by A along x_t is the same as a base at
// rest tilted so that gravity g' = sqrt(g^2 + A^2) points along (-A, 0, g) in t, i.e.
// C_n_t = R2(beta) with sin(beta) = A / g' (R2(beta)^T e_z = (-sin, 0, cos)).
TEST(GimbalGravity, BaseLinearAccelerationActsAsTiltedGravity) {
  const double a_x_m_s2 = 3.0;
  ctl::GimbalParams p = test::exaggerated_params();
  const GimbalDynamics accelerated(p);
  const double g_eff = std::hypot(p.g_m_s2, a_x_m_s2);
  p.g_m_s2 = g_eff;
  const GimbalDynamics tilted(p);
  test::RandomPlantInputs rnd(11);
  for (int trial = 0; trial < 50; ++trial) {
    const GimbalState s = rnd.state();
    const JointTorques u = rnd.torques();
    BaseMotion b_acc;
    b_acc.w_t_0_t_rad_s = rnd.vec(1.0);
    b_acc.alpha_t_0_t_rad_s2 = rnd.vec(3.0);
    b_acc.a_t_0_t_m_s2 = Vec3(a_x_m_s2, 0.0, 0.0);
    BaseMotion b_tilt = b_acc;
    b_tilt.a_t_0_t_m_s2 = Vec3::Zero();
    b_tilt.C_n_t = est::R2(std::asin(a_x_m_s2 / g_eff));
    const JointAccelerations q1 = accelerated.accelerations(s, b_acc, u);
    const JointAccelerations q2 = tilted.accelerations(s, b_tilt, u);
    EXPECT_NEAR(q1.psi_m_rad_s2, q2.psi_m_rad_s2, 1e-10 * (1.0 + std::abs(q2.psi_m_rad_s2)));
    EXPECT_NEAR(q1.theta_m_rad_s2, q2.theta_m_rad_s2, 1e-10 * (1.0 + std::abs(q2.theta_m_rad_s2)));
  }
}

}  // namespace
}  // namespace gimbal::sim::plant
