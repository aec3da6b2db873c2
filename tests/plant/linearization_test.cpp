// The controller's closed-form linear model (control/linear_model.hpp) against a numerical
// linearization of the nonlinear plant at the paper's point: joint angles and rates zero,
// base at rest and level (C_n_t = I), torques at the trim that holds the imbalance (so that
// the joint accelerations are zero there, as the paper's point requires).
#include <gtest/gtest.h>

#include <algorithm>

#include "gimbal/control/linear_model.hpp"
#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

using Vec4 = Eigen::Vector4d;
using Vec2 = Eigen::Vector2d;

struct NumericLinearization {
  Eigen::Matrix4d A_l;
  Eigen::Matrix<double, 4, 2> B_l;
  Eigen::Matrix2d M0;
  Eigen::Matrix2d K_g;
  Eigen::Matrix2d B_f;
  Vec2 tau_trim;
};

Vec4 state_rate(const GimbalDynamics& dyn, const Vec4& x, const Vec2& u) {
  const JointAccelerations qdd =
      dyn.accelerations({x(0), x(1), x(2), x(3)}, BaseMotion{}, {u(0), u(1)});
  return {x(2), x(3), qdd.psi_m_rad_s2, qdd.theta_m_rad_s2};
}

// Central differences; accelerations are affine in u, so d/du is exact up to rounding.
NumericLinearization linearize(const GimbalDynamics& dyn) {
  constexpr double dx = 1e-6;
  constexpr double du = 1e-3;
  NumericLinearization lin;
  for (int j = 0; j < 2; ++j) {
    const Vec2 e = Vec2::Unit(j);
    lin.B_l.col(j) =
        (state_rate(dyn, Vec4::Zero(), du * e) - state_rate(dyn, Vec4::Zero(), -du * e)) /
        (2.0 * du);
  }
  lin.M0 = lin.B_l.bottomRows<2>().inverse();  // d qdd / d tau = M0^-1
  // M0 qdd(0, 0) = -tau_trim with zero torque.
  lin.tau_trim = -lin.M0 * state_rate(dyn, Vec4::Zero(), Vec2::Zero()).tail<2>();
  for (int j = 0; j < 4; ++j) {
    const Vec4 e = Vec4::Unit(j);
    lin.A_l.col(j) =
        (state_rate(dyn, dx * e, lin.tau_trim) - state_rate(dyn, -dx * e, lin.tau_trim)) /
        (2.0 * dx);
  }
  lin.K_g = -lin.M0 * lin.A_l.bottomLeftCorner<2, 2>();
  lin.B_f = -lin.M0 * lin.A_l.bottomRightCorner<2, 2>();
  return lin;
}

template <typename A, typename B>
void expect_matrix_near(const A& actual, const B& expected, double rel, const char* what) {
  const double scale = std::max(expected.norm(), 1e-300);
  EXPECT_LE((actual - expected).norm(), rel * scale) << what << "\nnumeric:\n"
                                                     << actual << "\nclosed form:\n"
                                                     << expected;
}

void compare_with_closed_form(const ctl::GimbalParams& p) {
  const GimbalDynamics dyn(p);
  const NumericLinearization num = linearize(dyn);
  const ctl::LinearModel lm = ctl::linearize_at_paper_point(p);
  expect_matrix_near(num.M0, lm.M0_kg_m2, 1e-6, "M0");
  expect_matrix_near(num.K_g, lm.K_g_N_m_rad, 1e-6, "K_g");
  expect_matrix_near(num.tau_trim, lm.tau_trim_N_m, 1e-6, "tau_trim");
  expect_matrix_near(num.A_l, lm.A_l, 1e-6, "A_l");
  expect_matrix_near(num.B_l, lm.B_l, 1e-6, "B_l");
  // The pieces the closed form does not return directly.
  const Eigen::Matrix2d B_f = Vec2(p.b_a_N_m_s_rad, p.b_e_N_m_s_rad).asDiagonal();
  expect_matrix_near(num.B_f, B_f, 1e-6, "B_f");
  Eigen::Matrix<double, 2, 4> C_l = Eigen::Matrix<double, 2, 4>::Zero();
  C_l.rightCols<2>() = Eigen::Matrix2d::Identity();
  EXPECT_EQ(lm.C_l, C_l);
  expect_matrix_near(num.M0, dyn.mass_matrix_kg_m2(0.0), 1e-9, "M0 vs plant mass matrix");
}

TEST(PlantLinearization, ClosedFormModelMatchesNumericLinearizationForDefaults) {
  compare_with_closed_form(test::default_params());
}

TEST(PlantLinearization, ClosedFormModelMatchesNumericLinearizationWithLargeImbalance) {
  compare_with_closed_form(test::exaggerated_params());
}

// The paper's point has zero joint accelerations: the trim torque holds the imbalance.
TEST(PlantLinearization, TrimTorqueHoldsTheGimbalAtThePaperPoint) {
  const ctl::GimbalParams p = test::exaggerated_params();
  const GimbalDynamics dyn(p);
  const ctl::LinearModel lm = ctl::linearize_at_paper_point(p);
  const JointAccelerations qdd =
      dyn.accelerations({}, BaseMotion{}, {lm.tau_trim_N_m(0), lm.tau_trim_N_m(1)});
  EXPECT_NEAR(qdd.psi_m_rad_s2, 0.0, 1e-12);
  EXPECT_NEAR(qdd.theta_m_rad_s2, 0.0, 1e-12);
  // Elevation CG forward (+x_m): the trim raises the nose against gravity.
  EXPECT_GT(lm.tau_trim_N_m(1), 0.0);
}

}  // namespace
}  // namespace gimbal::sim::plant
