// The one angle wrap and the time conversions of estimator/units.hpp (docs/conventions.md,
// "Units and names").
#include "gimbal/estimator/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gimbal::est {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Units, WrapPiIsHalfOpenFromMinusPiToPi) {
  EXPECT_EQ(wrap_pi(kPi), -kPi);  // +pi goes to -pi
  EXPECT_EQ(wrap_pi(-kPi), -kPi);
  EXPECT_EQ(wrap_pi(3.0 * kPi), -kPi);
  EXPECT_LT(wrap_pi(std::nextafter(kPi, 0.0)), kPi);
}

TEST(Units, WrapPiLeavesAnAngleInTheIntervalBitForBit) {
  for (const double a : {0.0, -0.0, 1e-300, 0.1, -3.0, 3.14159, -kPi, std::nextafter(kPi, 0.0)}) {
    EXPECT_EQ(wrap_pi(a), a) << a;
  }
}

TEST(Units, WrapPiTakesOffWholeTurnsExactly) {
  // remainder is exact: a + 2 pi k (in doubles) comes back to a within the rounding of the sum
  // itself, never with a rounded multiple of 2 pi taken off.
  for (int k = -5; k <= 5; ++k) {
    const double a = 0.3 + 2.0 * kPi * k;
    EXPECT_NEAR(wrap_pi(a), 0.3, 1e-14) << k;
  }
  EXPECT_NEAR(wrap_pi(1e6), std::remainder(1e6, 2.0 * kPi), 0.0);
}

TEST(Units, WrapPiOfNonFiniteIsNaN) {
  EXPECT_TRUE(std::isnan(wrap_pi(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(wrap_pi(std::numeric_limits<double>::quiet_NaN())));
}

TEST(Units, TimeConversions) {
  EXPECT_EQ(units::kNsPerUs * 1000U, units::kNsPerMs);
  EXPECT_EQ(units::kNsPerMs * 1000U, units::kNsPerS);
  EXPECT_EQ(units::seconds(5'000'000U), 0.005);  // exactly the double nearest 5 ms
  EXPECT_EQ(units::seconds(units::kNsPerS), 1.0);
  EXPECT_DOUBLE_EQ(90.0 * units::kDeg, kPi / 2.0);
}

}  // namespace
}  // namespace gimbal::est
