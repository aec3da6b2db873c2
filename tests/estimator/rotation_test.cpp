// Pins the rotation convention written in docs/conventions.md.
#include "gimbal/estimator/rotation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "gimbal/estimator/frames.hpp"

namespace gimbal::est {
namespace {

TEST(Rotation, R3IsActiveRotationAboutZ) {
  // An active rotation by +90 deg about z takes x onto y.
  const Vec3 v = R3(std::numbers::pi / 2.0) * Vec3::UnitX();
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.y(), 1.0, 1e-15);
}

TEST(Rotation, R2TakesZOntoXForPositiveAngle) {
  const Vec3 v = R2(std::numbers::pi / 2.0) * Vec3::UnitZ();
  EXPECT_NEAR(v.x(), 1.0, 1e-15);
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
}

TEST(Rotation, R1TakesYOntoZForPositiveAngle) {
  const Vec3 v = R1(std::numbers::pi / 2.0) * Vec3::UnitY();
  EXPECT_NEAR(v.z(), 1.0, 1e-15);
}

TEST(Rotation, SkewIsCrossProductAndVeeInvertsIt) {
  const Vec3 a(0.3, -1.2, 2.0);
  const Vec3 b(-0.7, 0.4, 1.1);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b), 1e-15));
  EXPECT_TRUE(vee(skew(a)).isApprox(a, 1e-15));
}

TEST(Rotation, ExpLogRoundTripIncludingSmallAndLargeAngles) {
  for (const Vec3& phi :
       {Vec3(1e-9, -2e-9, 3e-9), Vec3(0.1, 0.2, -0.3), Vec3(1.0, -2.0, 0.5), Vec3(0.0, 0.0, 3.1)}) {
    const Mat3 c = exp_so3(phi);
    EXPECT_TRUE((c.transpose() * c).isApprox(Mat3::Identity(), 1e-14));
    EXPECT_NEAR(c.determinant(), 1.0, 1e-14);
    EXPECT_TRUE(log_so3(c).isApprox(phi, 1e-9)) << phi.transpose();
  }
}

TEST(Rotation, ExpOfAxisAngleEqualsElementaryRotation) {
  EXPECT_TRUE(exp_so3(Vec3(0.0, 0.0, 0.7)).isApprox(R3(0.7), 1e-15));
  EXPECT_TRUE(exp_so3(Vec3(0.0, 0.7, 0.0)).isApprox(R2(0.7), 1e-15));
  EXPECT_TRUE(exp_so3(Vec3(0.7, 0.0, 0.0)).isApprox(R1(0.7), 1e-15));
}

TEST(Rotation, EulerRoundTripAndDcmMapsBodyVectorsIntoNavigation) {
  const Mat3 c = C_n_b_from_euler(0.1, -0.2, 2.5);
  EXPECT_TRUE(euler_from_C_n_b(c).isApprox(Vec3(0.1, -0.2, 2.5), 1e-13));
  // Pure yaw of +90 deg: the body x axis points east (n = NED).
  const Vec3 x_n = C_n_b_from_euler(0.0, 0.0, std::numbers::pi / 2.0) * Vec3::UnitX();
  EXPECT_NEAR(x_n.y(), 1.0, 1e-15);
}

TEST(Rotation, EulerRateMatrixMatchesDifferentiatedDcm) {
  // C' = C [w x] with w = E(phi, theta) * euler_rates, checked by central differences.
  const Vec3 e(0.3, -0.4, 1.0);
  const Vec3 ed(0.5, -0.2, 0.9);
  const double h = 1e-6;
  const Mat3 cp = C_n_b_from_euler(e.x() + h * ed.x(), e.y() + h * ed.y(), e.z() + h * ed.z());
  const Mat3 cm = C_n_b_from_euler(e.x() - h * ed.x(), e.y() - h * ed.y(), e.z() - h * ed.z());
  const Mat3 c = C_n_b_from_euler(e.x(), e.y(), e.z());
  const Vec3 w_numeric = vee(c.transpose() * (cp - cm) / (2.0 * h));
  EXPECT_TRUE((euler_rate_matrix(e.x(), e.y()) * ed).isApprox(w_numeric, 1e-8));
}

}  // namespace
}  // namespace gimbal::est
