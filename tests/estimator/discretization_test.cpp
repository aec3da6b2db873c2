// The closed-form discretization against the numerical Van Loan matrix exponential.
#include "gimbal/estimator/discretization.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est {
namespace {

using Mat12 = Eigen::Matrix<double, 12, 12>;

// Van Loan: exp([[-F, G Q G^T], [0, F^T]] dt) = [[., Phi^-1 Qd], [0, Phi^T]].
void van_loan(const Mat6& f, const Mat6& gqg, double dt, Mat6& phi, Mat6& qd) {
  Mat12 m = Mat12::Zero();
  m.topLeftCorner<6, 6>() = -f;
  m.topRightCorner<6, 6>() = gqg;
  m.bottomRightCorner<6, 6>() = f.transpose();
  const Mat12 e = (m * dt).exp();
  phi = e.bottomRightCorner<6, 6>().transpose();
  qd = phi * e.topRightCorner<6, 6>();
}

TEST(Discretization, ScalarFactorsMatchTheirIntegralsOnBothSidesOfTheSeriesSwitch) {
  for (double tau : {1e9, 100.0, 5.0, 0.5, 0.02}) {
    const double dt = 0.005;
    const GaussMarkovStep s = gauss_markov_step(dt, tau);
    // Midpoint quadrature with many panels.
    const int n = 20000;
    double g2 = 0.0, ge = 0.0, e2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) * dt / n;
      const double g = tau * (1.0 - std::exp(-u / tau));
      g2 += g * g;
      ge += g * std::exp(-u / tau);
      e2 += std::exp(-2.0 * u / tau);
    }
    const double h = dt / n;
    EXPECT_NEAR(s.i_g2 / (g2 * h), 1.0, 1e-7) << tau;
    EXPECT_NEAR(s.i_ge / (ge * h), 1.0, 1e-7) << tau;
    EXPECT_NEAR(s.i_e2 / (e2 * h), 1.0, 1e-7) << tau;
    EXPECT_NEAR(s.g, tau * -std::expm1(-dt / tau), 1e-15);
  }
}

TEST(Discretization, RandomWalkLimitIsExact) {
  const GaussMarkovStep s = gauss_markov_step(0.01, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.phi, 1.0);
  EXPECT_DOUBLE_EQ(s.g, 0.01);
  EXPECT_DOUBLE_EQ(s.i_g2, 1e-6 / 3.0);
  EXPECT_DOUBLE_EQ(s.i_ge, 0.5e-4);
  EXPECT_DOUBLE_EQ(s.i_e2, 0.01);
}

TEST(Discretization, FilterCovarianceStepEqualsVanLoan) {
  // One propagation from P = 0 gives Qd; from P = I it gives Phi Phi^T + Qd.
  EkfConfig c;
  c.earth_rate_enabled = false;
  c.bias_state_tau_s = Vec3(50.0, 100.0, 7.0);  // finite, so the decay terms are exercised
  c.bias_instability_rad_s = Vec3(1e-4, 2e-4, 3e-4);
  c.arw_rad_sqrt_s = Vec3(1e-3, 2e-3, 3e-3);
  const double theta_m = 0.5;
  const double dt = 0.005;
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  AttitudeMeasurement z;
  z.roll_rad = 0.2;
  z.yaw_rad = 1.0;
  z.joints.theta_m_rad = theta_m;
  ASSERT_EQ(ekf.initialize(z), EkfStatus::kOk);
  const Mat3 c_hat = ekf.C_n_m();
  const Mat6 p0 = ekf.covariance();
  ASSERT_EQ(ekf.propagate({Vec3::Zero(), dt, theta_m}), EkfStatus::kOk);  // zero rate: C fixed

  const Mat3 ct = c_hat * ekf.coupling(theta_m);
  Mat6 f = Mat6::Zero();
  f.topRightCorner<3, 3>() = ct;
  f.bottomRightCorner<3, 3>() = (-c.bias_state_tau_s.cwiseInverse()).asDiagonal();
  Mat6 g = Mat6::Zero();
  g.topLeftCorner<3, 3>() = ct;
  g.bottomRightCorner<3, 3>() = Mat3::Identity();
  Vec6 q;
  q.head<3>() = c.arw_rad_sqrt_s.cwiseAbs2();
  q.tail<3>() = 2.0 * c.bias_instability_rad_s.cwiseAbs2().cwiseQuotient(c.bias_instability_tau_s);
  Mat6 phi, qd;
  van_loan(f, g * q.asDiagonal() * g.transpose(), dt, phi, qd);
  const Mat6 expected = phi * p0 * phi.transpose() + qd;
  EXPECT_LT((ekf.covariance() - expected).cwiseAbs().maxCoeff(),
            1e-12 * expected.cwiseAbs().maxCoeff());
  const Mat6& p = ekf.covariance();
  EXPECT_TRUE((p.block<3, 3>(3, 3).isApprox(expected.block<3, 3>(3, 3), 1e-9)));
  EXPECT_TRUE((p.block<3, 3>(0, 3).isApprox(expected.block<3, 3>(0, 3), 1e-9)));
}

}  // namespace
}  // namespace gimbal::est
