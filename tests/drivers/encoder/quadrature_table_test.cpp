// The x4 state table and the pure count/angle functions, against worked numbers and at the
// wrap-around edges.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <numbers>

#include "gimbal/drivers/encoder/quadrature.hpp"

namespace gimbal::drivers::encoder {
namespace {

constexpr double kPi = std::numbers::pi;
// Forward (A leads B) cycle as (A << 1) | B.
constexpr std::array<std::uint8_t, 4> kForward = {0b00, 0b10, 0b11, 0b01};

TEST(QuadratureTable, EveryForwardTransitionCountsPlusOne) {
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(transition(kForward[i], kForward[(i + 1) % 4]), +1) << i;
  }
}

TEST(QuadratureTable, EveryBackwardTransitionCountsMinusOne) {
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(transition(kForward[(i + 1) % 4], kForward[i]), -1) << i;
  }
}

TEST(QuadratureTable, BothLinesChangedIsIllegalAndNoChangeIsZero) {
  for (std::uint8_t s = 0; s < 4; ++s) {
    EXPECT_EQ(transition(s, static_cast<std::uint8_t>(s ^ 3U)), kIllegal) << int{s};
    EXPECT_EQ(transition(s, s), 0) << int{s};
  }
}

TEST(QuadratureTable, OneLineEdgeFromEveryStateIsLegal) {
  // 16 entries: 4 diagonal, 4 illegal, 8 legal (+-1): every single-line change is +-1.
  int legal = 0;
  for (std::uint8_t s = 0; s < 4; ++s) {
    for (const std::uint8_t bit : {kBitA, kBitB}) {
      for (const bool level : {false, true}) {
        const std::uint8_t n = with_line(s, bit, level);
        if (n != s) {
          const std::int8_t t = transition(s, n);
          EXPECT_TRUE(t == 1 || t == -1);
          ++legal;
        }
      }
    }
  }
  EXPECT_EQ(legal, 8);
}

TEST(CountsToAngle, WorkedNumbersAreCellCentres) {
  constexpr std::uint32_t kCpr = 40000;
  const double step = 2.0 * kPi / kCpr;
  EXPECT_NEAR(counts_to_angle_rad(0, kCpr, 1, 0.0), 0.5 * step, 1e-15);
  EXPECT_NEAR(counts_to_angle_rad(10000, kCpr, 1, 0.0), kPi / 2 + 0.5 * step, 1e-12);
  EXPECT_NEAR(counts_to_angle_rad(10000, kCpr, -1, 0.0), -kPi / 2 - 0.5 * step, 1e-12);
  EXPECT_NEAR(counts_to_angle_rad(0, kCpr, 1, 0.25), 0.25 + 0.5 * step, 1e-15);
}

TEST(CountsToAngle, WrapsAtHalfAndFullRevolution) {
  constexpr std::uint32_t kCpr = 40000;
  const double step = 2.0 * kPi / kCpr;
  // Cell 19999 is just below +pi, cell 20000 just above -pi.
  EXPECT_NEAR(counts_to_angle_rad(19999, kCpr, 1, 0.0), kPi - 0.5 * step, 1e-12);
  EXPECT_NEAR(counts_to_angle_rad(20000, kCpr, 1, 0.0), -kPi + 0.5 * step, 1e-12);
  // A full revolution, either way, and negative counts, give the same angle.
  EXPECT_NEAR(counts_to_angle_rad(kCpr + 7, kCpr, 1, 0.0), counts_to_angle_rad(7, kCpr, 1, 0.0),
              1e-15);
  EXPECT_NEAR(counts_to_angle_rad(-1, kCpr, 1, 0.0), -0.5 * step, 1e-12);
  EXPECT_NEAR(counts_to_angle_rad(-3 * std::int64_t{kCpr} - 1, kCpr, 1, 0.0), -0.5 * step, 1e-12);
  // An offset that pushes past pi wraps.
  EXPECT_LT(counts_to_angle_rad(19999, kCpr, 1, 0.1), -kPi + 0.1);
}

TEST(CountWrap, CountAndErrorAndCounterDelta) {
  EXPECT_EQ(wrap_count(-1, 40000), 39999);
  EXPECT_EQ(wrap_count(40000, 40000), 0);
  EXPECT_EQ(wrap_count_error(39998, 40000), -2);
  EXPECT_EQ(wrap_count_error(2, 40000), 2);
  EXPECT_EQ(wrap_count_error(20000, 40000), -20000);
  // A hardware counter wrapping from its ceiling to 0.
  EXPECT_EQ(counter_delta(3, 39997, 40000), 6);
  EXPECT_EQ(counter_delta(39997, 3, 40000), -6);
  EXPECT_EQ(counter_delta(5, 1, 1ULL << 32), 4);
  EXPECT_EQ(counter_delta(1, (1ULL << 32) - 2, 1ULL << 32), 3);
}

TEST(WrapPi, RangeIsHalfOpen) {
  EXPECT_DOUBLE_EQ(wrap_pi(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_pi(-kPi), -kPi);
  EXPECT_NEAR(wrap_pi(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(counts_to_rate_rad_s(40000.0, 40000, -1), -2.0 * kPi, 1e-12);
}

}  // namespace
}  // namespace gimbal::drivers::encoder
