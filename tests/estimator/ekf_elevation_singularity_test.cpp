// Eq. (4) and the bias coupling T use tan(theta_m): singular at +-90 deg elevation. There the
// filter must refuse the propagation (kSingularGeometry, the state unchanged) instead of
// blowing the covariance up until a later update makes a variance negative or NaN (a replay at
// +-90 deg once gave NaN sigmas); just inside, at 89.99 deg, the model still holds and the filter
// stays healthy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/estimator/ekf.hpp"

namespace gimbal::est {
namespace {

constexpr double kDt = 0.005;

AttitudeMeasurement at_elevation(double theta_m_rad) {
  AttitudeMeasurement z;
  z.joints.theta_m_rad = theta_m_rad;
  return z;
}

AttitudeBiasEkf initialized(const AttitudeMeasurement& z) {
  AttitudeBiasEkf ekf;
  EXPECT_EQ(ekf.configure(EkfConfig{}), EkfStatus::kOk);
  EXPECT_EQ(ekf.initialize(z), EkfStatus::kOk);
  return ekf;
}

/// Every variance finite and positive.
bool variances_ok(const AttitudeBiasEkf& ekf) {
  const Vec6 d = ekf.covariance().diagonal();
  return d.allFinite() && (d.array() > 0.0).all();
}

/// 2 s of steps at one elevation, each propagated then fused: the replay's pattern.
void run(AttitudeBiasEkf& ekf, const AttitudeMeasurement& z, EkfStatus expected) {
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(ekf.propagate({Vec3(1e-6, 2e-6, 3e-6), kDt, z.joints.theta_m_rad}), expected)
        << "step " << k;
    static_cast<void>(ekf.update(z));
    ASSERT_TRUE(variances_ok(ekf))
        << "step " << k << ": P diagonal " << ekf.covariance().diagonal().transpose();
  }
}

TEST(EkfElevationSingularity, At90DegThePropagationIsRefusedAndNothingGoesNegative) {
  for (const double theta : {0.5 * std::numbers::pi, -0.5 * std::numbers::pi}) {
    const AttitudeMeasurement z = at_elevation(theta);
    AttitudeBiasEkf ekf = initialized(z);
    const Mat6 p0 = ekf.covariance();
    const Mat3 c0 = ekf.C_n_m();
    EXPECT_EQ(ekf.propagate({Vec3(1e-6, 2e-6, 3e-6), kDt, theta}), EkfStatus::kSingularGeometry);
    EXPECT_EQ(ekf.covariance(), p0);  // refused: the state is as it was
    EXPECT_EQ(ekf.C_n_m(), c0);
    run(ekf, z, EkfStatus::kSingularGeometry);
    // The measurement itself is not singular there (C_b_m is defined at 90 deg): it is fused.
    EXPECT_TRUE(ekf.update(z).accepted);
    EXPECT_TRUE(ekf.covariance_healthy());
  }
}

TEST(EkfElevationSingularity, At8999DegTheModelHoldsAndTheFilterStaysHealthy) {
  const AttitudeMeasurement z = at_elevation(89.99 * units::kDeg);
  AttitudeBiasEkf ekf = initialized(z);
  run(ekf, z, EkfStatus::kOk);
  EXPECT_TRUE(ekf.covariance_healthy());
  EXPECT_TRUE(ekf.bias_sigma_rad_s().allFinite());
  EXPECT_TRUE(ekf.attitude_sigma_rad().allFinite());
}

TEST(EkfElevationSingularity, OneDbcEncoderStepBelow90DegIsOutsideTheRefusedBand) {
  // GMB_EstEncoders' EncEl LSB is 0.0054931640625 deg: the band refused is narrower than one
  // LSB, so +-90 deg is the only value on the bus inside it.
  const double lsb_deg = 0.0054931640625;
  EXPECT_LT(std::abs(std::cos(0.5 * std::numbers::pi)), kMinCosElevation);
  EXPECT_GT(std::cos((90.0 - lsb_deg) * units::kDeg), kMinCosElevation);
  const AttitudeMeasurement z = at_elevation((90.0 - lsb_deg) * units::kDeg);
  AttitudeBiasEkf ekf = initialized(z);
  run(ekf, z, EkfStatus::kOk);
  EXPECT_TRUE(ekf.covariance_healthy());
}

}  // namespace
}  // namespace gimbal::est
