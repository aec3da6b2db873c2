// linearize_at_paper_point(): the closed form against hand cases and against a first-principles
// evaluation (kinetic and potential energy of the two bodies by finite differences of their
// poses, built with the project's R2/R3 convention).
#include "gimbal/control/linear_model.hpp"

#include <gtest/gtest.h>

#include "gimbal/estimator/rotation.hpp"

namespace gimbal::ctl {
namespace {

using est::R2;
using est::R3;
using est::vee;

// Pose of each body in t (base level and fixed: t = n) for joint angles q.
struct Poses {
  Eigen::Matrix3d C_t_a, C_t_m;
  Eigen::Vector3d p_Ga_t, p_Gm_t;
};

Poses poses(const GimbalParams& p, const Eigen::Vector2d& q) {
  Poses s;
  s.C_t_a = R3(q(0));
  s.C_t_m = s.C_t_a * R2(q(1));
  s.p_Ga_t = p.r_a_t_t_m + s.C_t_a * p.r_Ga_a_a_m;
  s.p_Gm_t = p.r_a_t_t_m + s.C_t_a * (p.r_m_a_a_m + R2(q(1)) * p.r_Gm_m_m_m);
  return s;
}

// Kinetic energy at q = 0 for joint rates qd, velocities by central differences.
double kinetic_energy_J(const GimbalParams& p, const Eigen::Vector2d& qd) {
  const double h = 1e-6;
  const Poses a = poses(p, h * qd);
  const Poses b = poses(p, -h * qd);
  const Poses c = poses(p, Eigen::Vector2d::Zero());
  const Eigen::Vector3d v_Ga = (a.p_Ga_t - b.p_Ga_t) / (2.0 * h);
  const Eigen::Vector3d v_Gm = (a.p_Gm_t - b.p_Gm_t) / (2.0 * h);
  const Eigen::Vector3d w_a_a = vee(c.C_t_a.transpose() * (a.C_t_a - b.C_t_a) / (2.0 * h));
  const Eigen::Vector3d w_m_m = vee(c.C_t_m.transpose() * (a.C_t_m - b.C_t_m) / (2.0 * h));
  return 0.5 * (p.m_a_kg * v_Ga.squaredNorm() + p.m_m_kg * v_Gm.squaredNorm() +
                w_a_a.dot(p.J_Ga_a_kg_m2 * w_a_a) + w_m_m.dot(p.J_Gm_m_kg_m2 * w_m_m));
}

// Gravity potential with g along +z of n (= t here): V = -g sum m z_G.
double potential_J(const GimbalParams& p, const Eigen::Vector2d& q) {
  const Poses s = poses(p, q);
  return -p.g_m_s2 * (p.m_a_kg * s.p_Ga_t.z() + p.m_m_kg * s.p_Gm_t.z());
}

TEST(LinearModel, ZeroOffsetsAndDiagonalInertiasGiveDiagonalM0AndNoGravityTerms) {
  GimbalParams p;
  p.J_Ga_a_kg_m2 = Eigen::Vector3d(0.25, 0.20, 0.30).asDiagonal();
  p.J_Gm_m_kg_m2 = Eigen::Vector3d(0.12, 0.18, 0.16).asDiagonal();
  p.r_Ga_a_a_m.setZero();
  p.r_Gm_m_m_m.setZero();
  p.r_m_a_a_m.setZero();
  const LinearModel lm = linearize_at_paper_point(p);
  EXPECT_DOUBLE_EQ(lm.M0_kg_m2(0, 0), 0.30 + 0.16);
  EXPECT_DOUBLE_EQ(lm.M0_kg_m2(1, 1), 0.18);
  EXPECT_DOUBLE_EQ(lm.M0_kg_m2(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(lm.M0_kg_m2(1, 0), 0.0);
  EXPECT_TRUE(lm.K_g_N_m_rad.isZero(0.0));
  EXPECT_TRUE(lm.tau_trim_N_m.isZero(0.0));
}

TEST(LinearModel, ParallelAxisTermsAndCouplingProductMatchHandFormula) {
  GimbalParams p;  // defaults: offsets of a few mm, J_Gm_yz = 0.002
  const LinearModel lm = linearize_at_paper_point(p);
  const Eigen::Vector3d rho = p.r_m_a_a_m + p.r_Gm_m_m_m;  // (0.004, 0.001, -0.197)
  const double m00 = 0.30 + 8.0 * (0.003 * 0.003 + 0.002 * 0.002) + 0.16 +
                     14.0 * (rho.x() * rho.x() + rho.y() * rho.y());
  const double m11 = 0.18 + 14.0 * (0.004 * 0.004 + 0.003 * 0.003);
  const double m01 = 0.002 - 14.0 * 0.001 * 0.003;
  EXPECT_NEAR(lm.M0_kg_m2(0, 0), m00, 1e-15);
  EXPECT_NEAR(lm.M0_kg_m2(1, 1), m11, 1e-15);
  EXPECT_NEAR(lm.M0_kg_m2(0, 1), m01, 1e-15);
  EXPECT_EQ(lm.M0_kg_m2(1, 0), lm.M0_kg_m2(0, 1));
}

TEST(LinearModel, M0MatchesKineticEnergyOfBothBodies) {
  GimbalParams p;
  p.r_Ga_a_a_m = Eigen::Vector3d(0.03, -0.02, -0.08);  // exaggerated offsets
  p.r_Gm_m_m_m = Eigen::Vector3d(0.04, 0.01, 0.03);
  p.r_m_a_a_m = Eigen::Vector3d(0.01, 0.02, -0.20);
  p.J_Gm_m_kg_m2(0, 2) = p.J_Gm_m_kg_m2(2, 0) = 0.003;
  const LinearModel lm = linearize_at_paper_point(p);
  const Eigen::Vector2d e0(1.0, 0.0);
  const Eigen::Vector2d e1(0.0, 1.0);
  const double t0 = kinetic_energy_J(p, e0);
  const double t1 = kinetic_energy_J(p, e1);
  // T = qd^T M0 qd / 2: polarization gives each entry.
  EXPECT_NEAR(lm.M0_kg_m2(0, 0), 2.0 * t0, 1e-8);
  EXPECT_NEAR(lm.M0_kg_m2(1, 1), 2.0 * t1, 1e-8);
  EXPECT_NEAR(lm.M0_kg_m2(0, 1), kinetic_energy_J(p, e0 + e1) - t0 - t1, 1e-8);
}

TEST(LinearModel, TrimAndStiffnessAreGradientAndHessianOfGravityPotential) {
  GimbalParams p;
  p.r_Gm_m_m_m = Eigen::Vector3d(0.04, 0.01, 0.03);
  p.r_Ga_a_a_m = Eigen::Vector3d(0.03, -0.02, -0.08);
  const LinearModel lm = linearize_at_paper_point(p);
  const double h = 1e-4;
  for (Eigen::Index i = 0; i < 2; ++i) {
    const Eigen::Vector2d ei = h * Eigen::Vector2d::Unit(i);
    EXPECT_NEAR(lm.tau_trim_N_m(i), (potential_J(p, ei) - potential_J(p, -ei)) / (2.0 * h), 1e-7);
    for (Eigen::Index j = 0; j < 2; ++j) {
      const Eigen::Vector2d ej = h * Eigen::Vector2d::Unit(j);
      const double hess = (potential_J(p, ei + ej) - potential_J(p, ei - ej) -
                           potential_J(p, ej - ei) + potential_J(p, -ei - ej)) /
                          (4.0 * h * h);
      EXPECT_NEAR(lm.K_g_N_m_rad(i, j), hess, 1e-6) << i << "," << j;
    }
  }
}

TEST(LinearModel, ForwardCgOffsetNeedsPositiveElevationHoldingTorque) {
  // CG +x on m under gravity +z: gravity moment about +y is r_z F_x - r_x F_z = -m g x, so the
  // trim torque is +m g x; a CG below the axis (+z, NED) gives a restoring stiffness +m g z.
  GimbalParams p;
  p.r_Gm_m_m_m = Eigen::Vector3d(0.01, 0.0, 0.02);
  const LinearModel lm = linearize_at_paper_point(p);
  EXPECT_NEAR(lm.tau_trim_N_m(1), p.m_m_kg * p.g_m_s2 * 0.01, 1e-12);
  EXPECT_NEAR(lm.K_g_N_m_rad(1, 1), p.m_m_kg * p.g_m_s2 * 0.02, 1e-12);
  EXPECT_EQ(lm.tau_trim_N_m(0), 0.0);
}

TEST(LinearModel, StateSpaceIsMassMatrixFormWithRateOutput) {
  const GimbalParams p;
  const LinearModel lm = linearize_at_paper_point(p);
  const Eigen::Matrix2d M0_inv = lm.M0_kg_m2.inverse();
  const Eigen::Matrix2d B_f = Eigen::Vector2d(p.b_a_N_m_s_rad, p.b_e_N_m_s_rad).asDiagonal();
  EXPECT_TRUE((lm.A_l.topLeftCorner<2, 2>().isZero(0.0)));
  EXPECT_TRUE((lm.A_l.topRightCorner<2, 2>().isIdentity(0.0)));
  EXPECT_TRUE((lm.A_l.bottomLeftCorner<2, 2>().isApprox(-M0_inv * lm.K_g_N_m_rad, 1e-14)));
  EXPECT_TRUE((lm.A_l.bottomRightCorner<2, 2>().isApprox(-M0_inv * B_f, 1e-14)));
  EXPECT_TRUE(lm.B_l.topRows<2>().isZero(0.0));
  EXPECT_TRUE((lm.B_l.bottomRows<2>() * lm.M0_kg_m2).isIdentity(1e-14));
  EXPECT_TRUE(lm.C_l.leftCols<2>().isZero(0.0));
  EXPECT_TRUE(lm.C_l.rightCols<2>().isIdentity(0.0));
}

}  // namespace
}  // namespace gimbal::ctl
