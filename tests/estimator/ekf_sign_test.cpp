// Pins the sign convention of eqs. (14), (16), (25): the error model the covariance carries
// must be the one the nominal propagation really has. With dpsi' = -C db (eq. 16 as printed)
// and C = (I - Psi) C_hat (eq. 14) these tests fail.
#include <gtest/gtest.h>

#include "ekf_truth_sim.hpp"

namespace gimbal::est {
namespace {

TEST(EkfSign, PropagatedAttitudeErrorFollowsPlusChatTimesBiasError) {
  EkfConfig c;
  c.earth_rate_enabled = false;
  c.arw_rad_sqrt_s.setZero();
  c.bias_instability_rad_s.setZero();
  c.attitude_prior_rad = Vec3::Constant(1e-12);
  c.bias_prior_rad_s = Vec3::Constant(1.0);  // P_bb = I: P_psi_b then is the map db -> dpsi
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  AttitudeMeasurement z;
  z.roll_rad = 0.3;
  z.pitch_rad = -0.2;
  z.yaw_rad = 1.2;
  z.joints = {0.4, -0.6, 0.5};
  ASSERT_EQ(ekf.initialize(z), EkfStatus::kOk);
  const Mat3 c_true0 = ekf.C_n_m();

  // The true gyro carries a bias db the filter does not know; everything else is exact.
  const Vec3 db(2e-4, -3e-4, 1e-4);
  const Vec3 w_true(0.02, -0.01, 0.03);
  const double dt = 0.005;
  Mat3 c_true = c_true0;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(ekf.propagate({(w_true + ekf.coupling(0.5) * db) * dt, dt, 0.5}), EkfStatus::kOk);
    c_true = c_true * exp_so3(w_true * dt);
  }
  const Vec3 dpsi_actual = log_so3(ekf.C_n_m() * c_true.transpose());
  const Vec3 dpsi_predicted = ekf.covariance().topRightCorner<3, 3>() * db;
  EXPECT_LT((dpsi_actual - dpsi_predicted).norm(), 1e-3 * dpsi_actual.norm());
  // And it is +C_hat T db t to first order, not -C_hat T db t (eq. 16 as printed).
  const Vec3 plus = ekf.C_n_m() * ekf.coupling(0.5) * db * (20 * dt);
  EXPECT_LT((dpsi_actual - plus).norm(), 0.05 * plus.norm());
  EXPECT_GT((dpsi_actual + plus).norm(), 1.9 * plus.norm());
}

TEST(EkfSign, UpdateMovesTheEstimateTowardsTheMeasurement) {
  EkfConfig c;
  c.earth_rate_enabled = false;
  c.attitude_prior_rad = Vec3::Constant(0.01);
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(AttitudeMeasurement{}), EkfStatus::kOk);
  AttitudeMeasurement z;
  z.yaw_rad = 0.005;  // the measurement says: turned +5 mrad about down
  const UpdateResult r = ekf.update(z);
  ASSERT_TRUE(r.accepted);
  // Innovation z = dpsi - dpsi_mea = -(measured turn): negative about z_n.
  EXPECT_LT(r.innovation_rad.z(), 0.0);
  const double yaw_after = euler_from_C_n_b(ekf.C_n_m()).z();
  EXPECT_GT(yaw_after, 0.0025);
  EXPECT_LT(yaw_after, 0.005);
}

TEST(EkfSign, NoiseFreeTruthBiasIsRecoveredIncludingTheRollCoupling) {
  EkfConfig c;
  c.earth_rate_enabled = true;
  c.ins_euler_sigma_rad = Vec3::Constant(1e-5);
  c.encoder_sigma_rad = Vec3::Constant(1e-5);
  c.arw_rad_sqrt_s = Vec3::Constant(1e-9);
  EkfConfig truth_c = c;
  truth_c.arw_rad_sqrt_s.setZero();
  truth_c.bias_instability_rad_s.setZero();
  const Vec3 b_true = Vec3(1.0, 100.0, -80.0) * units::kDegPerHour;
  testing::EkfTruthSim sim(truth_c, 7, {0.1, 0.2, 0.5236}, Vec3(0.01, -0.02, 0.015), b_true);
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(sim.measure()), EkfStatus::kOk);
  for (int k = 0; k < 200 * 30; ++k) {
    ASSERT_EQ(ekf.propagate(sim.step(0.005)), EkfStatus::kOk);
    if (k % 2 == 1) {
      ASSERT_TRUE(ekf.update(sim.measure()).accepted);
    }
  }
  EXPECT_LT((ekf.bias_rad_s() - b_true).cwiseAbs().maxCoeff(), 0.5 * units::kDegPerHour)
      << (ekf.bias_rad_s() / units::kDegPerHour).transpose();
}

}  // namespace
}  // namespace gimbal::est
