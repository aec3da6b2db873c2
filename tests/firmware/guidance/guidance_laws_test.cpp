// Guidance: each set-point law against hand-worked numbers or the project's own frame chain,
// in the project's convention (a transposed DCM or a flipped sign fails these).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "sight_sim.hpp"

namespace gimbal::fw {
namespace {

using est::Mat3;
using est::R2;
using est::R3;
using est::Vec3;
using test::kDeg;

constexpr double kOmega = 7.292115e-5;
constexpr double kLat = 40.0 * kDeg;

GuidanceConfig config_at_40_deg() {
  GuidanceConfig c;
  c.latitude_rad = kLat;
  return c;
}

GuidanceInput input(GuidanceMode mode, const Mat3& C_n_m_hat, double time_s) {
  GuidanceInput in;
  in.mode = mode;
  in.dt_s = 0.01;
  in.time_s = time_s;
  in.attitude_valid = true;
  in.C_n_m_hat = C_n_m_hat;
  return in;
}

TEST(GuidanceStabilize, InertialIsZeroRate) {
  Guidance g;
  ASSERT_EQ(g.configure(config_at_40_deg()), GuidanceStatus::kOk);
  const RateSetpoint sp = g.step(input(GuidanceMode::kStabilize, R3(1.0) * R2(0.3), 0.0));
  EXPECT_EQ(g.last_status(), GuidanceStatus::kOk);
  EXPECT_EQ(sp.q_md_rad_s, 0.0);
  EXPECT_EQ(sp.r_md_rad_s, 0.0);
}

// Sight looking east, raised 30 deg: C_n_m = R3(90 deg) R2(30 deg). By hand,
// C_m_n w_n_0_n = Omega [sin30 sinL, -cosL, -cos30 sinL] (C_n_m w would give other numbers).
TEST(GuidanceStabilize, EarthFixedIsEarthRateSeenInM) {
  Guidance g;
  ASSERT_EQ(g.configure(config_at_40_deg()), GuidanceStatus::kOk);
  GuidanceInput in = input(GuidanceMode::kStabilize, R3(90.0 * kDeg) * R2(30.0 * kDeg), 0.0);
  in.earth_fixed = true;
  const RateSetpoint sp = g.step(in);
  EXPECT_EQ(g.last_status(), GuidanceStatus::kOk);
  EXPECT_NEAR(sp.q_md_rad_s, -kOmega * std::cos(kLat), 1e-15);
  EXPECT_NEAR(sp.r_md_rad_s, -kOmega * std::cos(30.0 * kDeg) * std::sin(kLat), 1e-15);
  EXPECT_NEAR(g.earth_rate_n().z(), -kOmega * std::sin(kLat), 1e-18);  // NED: up is -z
}

// The outer loop's error: an estimate yawed right of the reference commands a left (negative
// r) turn; pitched up (R2(+) takes x towards -z) commands a negative q (nose down).
TEST(GuidanceHold, ErrorAndCorrectionPointBackToTheReference) {
  GuidanceConfig c = config_at_40_deg();
  c.earth_rate_rad_s = 0.0;
  c.hold_integral_gain_1_s2 = 0.0;
  c.hold_max_accel_rad_s2 = 1e3;  // the law alone, not its limits
  for (int axis = 0; axis < 2; ++axis) {
    Guidance g;
    ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
    static_cast<void>(g.step(input(GuidanceMode::kHold, Mat3::Identity(), 0.0)));
    ASSERT_TRUE(g.hold_engaged());
    EXPECT_NEAR((g.hold_reference_n() - Vec3::UnitX()).norm(), 0.0, 1e-15);
    const Mat3 moved = axis == 0 ? R3(0.01) : R2(0.01);
    const RateSetpoint sp = g.step(input(GuidanceMode::kHold, moved, 0.01));
    const double expected_q = axis == 0 ? 0.0 : -0.01 * c.hold_gain_1_s;
    const double expected_r = axis == 0 ? -0.01 * c.hold_gain_1_s : 0.0;
    EXPECT_NEAR(g.hold_error_rad()(0), expected_q / c.hold_gain_1_s, 1e-12);
    EXPECT_NEAR(g.hold_error_rad()(1), expected_r / c.hold_gain_1_s, 1e-12);
    EXPECT_NEAR(sp.q_md_rad_s, expected_q, 1e-12);
    EXPECT_NEAR(sp.r_md_rad_s, expected_r, 1e-12);
    EXPECT_FALSE(sp.limited);
  }
}

// With zero pointing error the set-point is the feed-forward alone: the earth rate seen in m
// for an earth-fixed hold, zero for an inertial one (its reference turns at -w_n_0_n in n).
TEST(GuidanceHold, FeedForwardIsEarthRateEarthFixedAndZeroInertial) {
  const Mat3 C = R3(0.7) * R2(0.2);
  for (const bool earth_fixed : {true, false}) {
    Guidance g;
    ASSERT_EQ(g.configure(config_at_40_deg()), GuidanceStatus::kOk);
    GuidanceInput in = input(GuidanceMode::kHold, C, 5.0);
    in.earth_fixed = earth_fixed;
    const RateSetpoint sp = g.step(in);
    const Vec3 ff = earth_fixed ? Vec3(C.transpose() * g.earth_rate_n()) : Vec3::Zero();
    EXPECT_NEAR(sp.q_md_rad_s, ff.y(), 1e-15) << earth_fixed;
    EXPECT_NEAR(sp.r_md_rad_s, ff.z(), 1e-15) << earth_fixed;
  }
}

// An inertial reference taken north and level at 40 deg latitude, 6 h later (a quarter turn of
// the earth): Rodrigues by hand gives [cos^2 L, sin L, -cos L sin L], i.e. it has moved east and
// up, as a star below the pole does. The opposite sign would put it west.
TEST(GuidanceHold, InertialReferenceTurnsInNAtMinusEarthRate) {
  Guidance g;
  ASSERT_EQ(g.configure(config_at_40_deg()), GuidanceStatus::kOk);
  static_cast<void>(g.step(input(GuidanceMode::kHold, Mat3::Identity(), 100.0)));
  const double quarter_day_s = 0.5 * std::numbers::pi / kOmega;
  static_cast<void>(g.step(input(GuidanceMode::kHold, Mat3::Identity(), 100.0 + quarter_day_s)));
  const double cL = std::cos(kLat);
  const double sL = std::sin(kLat);
  EXPECT_NEAR((g.hold_reference_n() - Vec3(cL * cL, sL, -cL * sL)).norm(), 0.0, 1e-12);

  // Earth-fixed: the reference stays where it was captured.
  Guidance e;
  ASSERT_EQ(e.configure(config_at_40_deg()), GuidanceStatus::kOk);
  GuidanceInput in = input(GuidanceMode::kHold, R3(0.3), 100.0);
  in.earth_fixed = true;
  static_cast<void>(e.step(in));
  in.time_s += quarter_day_s;
  static_cast<void>(e.step(in));
  EXPECT_NEAR((e.hold_reference_n() - R3(0.3).col(0)).norm(), 0.0, 1e-15);
}

// CAGE: the set-point is the y, z part of w_m_0_m from the project's frame chain (eqs. 2-3,
// est::chain_rates) with the joint-rate command K (cmd - joint) and the base motion.
TEST(GuidanceCage, SetpointIsTheChainRateWithTheJointCommand) {
  Guidance g;
  ASSERT_EQ(g.configure(GuidanceConfig{}), GuidanceStatus::kOk);
  GuidanceInput in;
  in.mode = GuidanceMode::kCage;
  in.dt_s = 5e-4;
  in.joints = {0.3, 0.5, 0.2};
  in.psi_t_rate_rad_s = 0.07;
  in.ins_rates_valid = true;
  in.w_b_0_b_rad_s = Vec3(0.05, -0.03, 0.11);
  in.cage_psi_m_rad = 0.5 + 0.02;  // K e = 0.1 and -0.05 rad/s: inside the rate limit
  in.cage_theta_m_rad = 0.2 - 0.01;
  const RateSetpoint sp = g.step(in);
  const est::ChainRates chain = est::chain_rates(in.w_b_0_b_rad_s, in.joints, {0.07, 0.1, -0.05});
  EXPECT_NEAR(sp.q_md_rad_s, chain.w_m_0_m.y(), 1e-15);
  EXPECT_NEAR(sp.r_md_rad_s, chain.w_m_0_m.z(), 1e-15);
  EXPECT_FALSE(sp.limited);
  EXPECT_FALSE(sp.feedforward_missing);

  // Azimuth error wraps: commanding -pi + 0.01 from pi - 0.01 is a +0.02 rad error, not -2 pi.
  in.joints = {0.0, std::numbers::pi - 0.01, 0.0};
  in.cage_psi_m_rad = -std::numbers::pi + 0.01;
  in.cage_theta_m_rad = 0.0;
  in.ins_rates_valid = false;
  in.psi_t_rate_rad_s = 0.0;
  const RateSetpoint wrapped = g.step(in);
  EXPECT_NEAR(wrapped.r_md_rad_s, 5.0 * 0.02, 1e-12);  // cos(theta) = 1
  EXPECT_TRUE(wrapped.feedforward_missing);
}

}  // namespace
}  // namespace gimbal::fw
