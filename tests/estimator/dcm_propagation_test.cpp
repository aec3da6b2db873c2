// DCM propagation (12)-(13) against closed-form rotations.
#include <gtest/gtest.h>

#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est {
namespace {

EkfConfig quiet_config(bool earth_rate) {
  EkfConfig c;
  c.earth_rate_enabled = earth_rate;
  return c;
}

AttitudeMeasurement level_measurement() { return {}; }

TEST(DcmPropagation, ConstantRateMatchesClosedFormRotation) {
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(quiet_config(false)), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(level_measurement()), EkfStatus::kOk);
  const Vec3 w_rad_s(0.3, -0.5, 1.1);
  const double dt = 0.005;
  const int steps = 2000;  // 10 s, several full turns
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(ekf.propagate({w_rad_s * dt, dt, 0.0}), EkfStatus::kOk);
  }
  const Mat3 expected = exp_so3(w_rad_s * (dt * steps));
  EXPECT_LT(log_so3(ekf.C_n_m().transpose() * expected).norm(), 1e-11);
  EXPECT_TRUE((ekf.C_n_m().transpose() * ekf.C_n_m()).isApprox(Mat3::Identity(), 1e-14));
}

TEST(DcmPropagation, TimeVaryingRateAboutFixedAxisIntegratesExactly) {
  // Rotation about a fixed axis commutes: the angle is the integral of the rate.
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(quiet_config(false)), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(level_measurement()), EkfStatus::kOk);
  const Vec3 axis = Vec3(1.0, 2.0, -0.5).normalized();
  const double dt = 0.005;
  double angle = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t0 = k * dt;
    const double inc = (std::cos(3.0 * t0) - std::cos(3.0 * (t0 + dt))) / 3.0;  // int sin(3t)
    angle += inc;
    ASSERT_EQ(ekf.propagate({axis * inc, dt, 0.0}), EkfStatus::kOk);
  }
  EXPECT_LT(log_so3(ekf.C_n_m().transpose() * exp_so3(axis * angle)).norm(), 1e-12);
}

TEST(DcmPropagation, EarthRateIsRemovedSoAGroundFixedSightStaysPut) {
  // A sight fixed with respect to the ground senses only the earth rate, seen in m.
  EkfConfig c = quiet_config(true);
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  AttitudeMeasurement z;
  z.yaw_rad = 0.7;
  z.joints.theta_m_rad = 0.4;
  ASSERT_EQ(ekf.initialize(z), EkfStatus::kOk);
  const Mat3 c0 = ekf.C_n_m();
  const Vec3 w_ie_m = c0.transpose() * earth_rate_n(c.latitude_rad);
  for (int k = 0; k < 200 * 600; ++k) {  // 10 minutes
    ASSERT_EQ(ekf.propagate({w_ie_m * 0.005, 0.005, 0.4}), EkfStatus::kOk);
  }
  EXPECT_LT(log_so3(ekf.C_n_m() * c0.transpose()).norm(), 1e-9);
  // Without the removal the same input turns the estimate by the earth rate (~7e-5 rad/s).
  AttitudeBiasEkf no_removal;
  ASSERT_EQ(no_removal.configure(quiet_config(false)), EkfStatus::kOk);
  ASSERT_EQ(no_removal.initialize(z), EkfStatus::kOk);
  for (int k = 0; k < 200 * 600; ++k) {
    ASSERT_EQ(no_removal.propagate({w_ie_m * 0.005, 0.005, 0.4}), EkfStatus::kOk);
  }
  EXPECT_NEAR(log_so3(no_removal.C_n_m() * c0.transpose()).norm(), 7.292115e-5 * 600.0, 1e-6);
}

TEST(DcmPropagation, BadIncrementsAreRefusedAndLeaveTheStateAlone) {
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.propagate({Vec3::Zero(), 0.005, 0.0}), EkfStatus::kNotInitialized);
  ASSERT_EQ(ekf.configure(quiet_config(false)), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(level_measurement()), EkfStatus::kOk);
  const Mat3 before = ekf.C_n_m();
  EXPECT_EQ(ekf.propagate({Vec3(std::nan(""), 0.0, 0.0), 0.005, 0.0}), EkfStatus::kBadInput);
  EXPECT_EQ(ekf.propagate({Vec3::Zero(), 0.0, 0.0}), EkfStatus::kBadInput);
  EXPECT_EQ(ekf.propagate({Vec3::Zero(), -1.0, 0.0}), EkfStatus::kBadInput);
  EXPECT_EQ(ekf.C_n_m(), before);
}

}  // namespace
}  // namespace gimbal::est
