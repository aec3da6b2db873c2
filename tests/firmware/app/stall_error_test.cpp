// StallErrorModel: the attitude variance a skipped deadline leaves, from the motion the
// firmware has seen (firmware/app/stall_error.hpp).
#include "gimbal/firmware/app/stall_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gimbal::fw {
namespace {

constexpr double kTick_s = 0.0005;  // 2 kHz

double worst(const StallErrorConfig& c, double tau_s) {
  const double e = std::min(c.accel_max_rad_s2 * tau_s * tau_s, c.max_error_rad);
  return e * e;
}

TEST(StallError, BeforeItHasSeenTheGimbalAStallGetsTheWorstCase) {
  const StallErrorConfig c;
  const StallErrorModel m(c);
  EXPECT_DOUBLE_EQ(m.variance_rad2(0.004, 0.0045, 0.1, 0.2), worst(c, 0.004));
  EXPECT_DOUBLE_EQ(m.variance_rad2(1.0, 1.0005, 0.0, 0.0), c.max_error_rad * c.max_error_rad);
  EXPECT_EQ(m.variance_rad2(0.0, 0.0005, 0.0, 0.0), 0.0);
}

TEST(StallError, AStillSightLineLearnsASmallAccelerationAndItsStallsCostLittle) {
  const StallErrorConfig c;
  StallErrorModel m(c);
  for (int i = 0; i < 20'000; ++i) {  // 10 s still, 20 time constants
    m.observe(est::Vec3(0.01, -0.02, 0.03), kTick_s);
  }
  EXPECT_LT(m.accel_rms_rad_s2(), 0.01);  // 50 rad/s^2 decayed over 20 time constants
  // The same rates after the stall: only the (vanishing) learnt acceleration.
  EXPECT_LT(m.variance_rad2(0.004, 0.0045, -0.02, 0.03), 1e-6 * worst(c, 0.004));
}

TEST(StallError, ASinusoidalMotionReadsAsItsRmsAcceleration) {
  StallErrorModel m;
  const double amp_rad_s = 0.2;
  const double f_hz = 2.0;
  const double w = 2.0 * std::numbers::pi * f_hz;
  for (int i = 0; i < 20'000; ++i) {
    const double t = i * kTick_s;
    m.observe(est::Vec3(0.0, amp_rad_s * std::sin(w * t), 0.0), kTick_s);
  }
  // RMS of a sine's derivative: amp w / sqrt(2) = 1.78 rad/s^2; the exponential mean over
  // 0.5 s (one period of 2 Hz) ripples by a few per cent.
  EXPECT_NEAR(m.accel_rms_rad_s2(), amp_rad_s * w / std::sqrt(2.0), 0.1 * amp_rad_s * w);
}

TEST(StallError, TheRateChangeAcrossTheStallCountsWhenItIsLarger) {
  const StallErrorConfig c;
  StallErrorModel m(c);
  for (int i = 0; i < 20'000; ++i) {
    m.observe(est::Vec3(0.0, 0.0, 0.0), kTick_s);
  }
  // q jumped by 0.03 rad/s, r by 0.04 over 5 ms: 10 rad/s^2 over the 4.5 ms missed.
  const double tau_s = 0.0045;
  const double e = 10.0 * tau_s * tau_s;
  EXPECT_NEAR(m.variance_rad2(tau_s, 0.005, 0.03, 0.04), e * e, 1e-6 * e * e);
  // Never above the gimbal's worst case.
  EXPECT_DOUBLE_EQ(m.variance_rad2(tau_s, 0.005, 3.0, 4.0), worst(c, tau_s));
}

TEST(StallError, BadRatesTeachNothingAndResetIsTheWorstCaseAgain) {
  const StallErrorConfig c;
  StallErrorModel m(c);
  for (int i = 0; i < 20'000; ++i) {
    m.observe(est::Vec3::Zero(), kTick_s);
  }
  const double learnt = m.accel_rms_rad_s2();
  m.observe(est::Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), kTick_s);
  m.observe(est::Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0), kTick_s);
  m.observe(est::Vec3(1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(m.accel_rms_rad_s2(), learnt);
  EXPECT_LT(m.variance_rad2(0.004, 0.0045, 0.0, 0.0), 1e-6 * worst(c, 0.004));
  EXPECT_DOUBLE_EQ(m.variance_rad2(0.004, 0.0045, std::numeric_limits<double>::quiet_NaN(), 0.0),
                   worst(c, 0.004));
  m.reset();
  EXPECT_DOUBLE_EQ(m.variance_rad2(0.004, 0.0045, 0.0, 0.0), worst(c, 0.004));
}

}  // namespace
}  // namespace gimbal::fw
