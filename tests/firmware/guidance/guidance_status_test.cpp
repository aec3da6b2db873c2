// Guidance: configure()'s validation, bad input (zero set-points, state untouched), the
// no-attitude fall-back and the HOLD engage/disengage rules.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gimbal/firmware/guidance/guidance.hpp"

namespace gimbal::fw {
namespace {

using est::Mat3;
using est::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(GuidanceConfigure, DefaultsAreAcceptedAndEachBadFieldIsRefused) {
  Guidance g;
  EXPECT_EQ(g.configure(GuidanceConfig{}), GuidanceStatus::kOk);
  std::vector<GuidanceConfig> bad(14);
  bad[0].slew_max_rate_rad_s = 0.0;
  bad[1].slew_max_accel_rad_s2 = -1.0;
  bad[2].cage_gain_1_s = kNaN;
  bad[3].cage_max_rate_rad_s = 0.0;
  bad[4].hold_gain_1_s = 0.0;
  bad[5].hold_integral_gain_1_s2 = -1e-3;
  bad[6].hold_max_rate_rad_s = kInf;
  bad[7].hold_max_accel_rad_s2 = 0.0;
  bad[8].latitude_rad = 1.6;
  bad[9].earth_rate_rad_s = -1e-5;
  bad[10].max_dt_s = 0.0;
  bad[11].cage_gain_1_s = 20.0;  // K dt = 2 at max_dt 0.1 s: the discrete loop would ring
  bad[12].max_dt_s = kNaN;
  bad[13].latitude_rad = kNaN;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(g.configure(bad[i]), GuidanceStatus::kBadConfig) << i;
    GuidanceInput in;
    in.mode = GuidanceMode::kSlew;
    in.dt_s = 0.01;
    in.slew_q_rad_s = 0.5;
    const RateSetpoint sp = g.step(in);
    EXPECT_EQ(sp.q_md_rad_s, 0.0) << i;
    EXPECT_EQ(g.last_status(), GuidanceStatus::kBadConfig) << i;
  }
  EXPECT_EQ(g.configure(GuidanceConfig{}), GuidanceStatus::kOk);
}

GuidanceInput good_input(double time_s) {
  GuidanceInput in;
  in.mode = GuidanceMode::kHold;
  in.earth_fixed = false;
  in.dt_s = 0.01;
  in.time_s = time_s;
  in.attitude_valid = true;
  in.C_n_m_hat = est::R3(0.002 * time_s) * est::R2(0.001 * time_s);  // drifting estimate
  return in;
}

// Two guidance objects see the same good steps; one also gets a bad step before each. Their
// outputs and states stay bit-identical, and each bad step answers kBadInput with zero rates.
TEST(GuidanceBadInput, GivesZeroSetpointAndLeavesTheStateUnchanged) {
  GuidanceConfig c;
  c.latitude_rad = 0.7;
  Guidance clean;
  Guidance hit;
  ASSERT_EQ(clean.configure(c), GuidanceStatus::kOk);
  ASSERT_EQ(hit.configure(c), GuidanceStatus::kOk);
  std::vector<GuidanceInput> bads;
  for (int k = 0; k < 10; ++k) {
    GuidanceInput b = good_input(0.0);
    bads.push_back(b);
  }
  bads[0].dt_s = 0.0;
  bads[1].dt_s = -0.01;
  bads[2].dt_s = kNaN;
  bads[3].dt_s = 1.0;                          // above max_dt_s
  bads[4].C_n_m_hat(1, 2) = kNaN;              // non-finite attitude
  bads[5].C_n_m_hat = 1.1 * Mat3::Identity();  // not a rotation
  bads[6].slew_r_rad_s = kInf;
  bads[7].joints.theta_m_rad = kNaN;
  bads[8].mode = static_cast<GuidanceMode>(7);
  bads[9].time_s = kNaN;

  for (int k = 0; k < 60; ++k) {
    const GuidanceInput in = good_input(0.01 * k);
    GuidanceInput bad = bads[static_cast<std::size_t>(k) % bads.size()];
    bad.time_s = std::isnan(bad.time_s) ? bad.time_s : in.time_s;
    if (k > 0 && k % 10 == 5) {
      bad = in;
      bad.time_s = in.time_s - 0.02;  // time going backwards
    }
    const RateSetpoint b = hit.step(bad);
    EXPECT_EQ(hit.last_status(), GuidanceStatus::kBadInput) << k;
    EXPECT_EQ(b.q_md_rad_s, 0.0);
    EXPECT_EQ(b.r_md_rad_s, 0.0);
    const RateSetpoint x = clean.step(in);
    const RateSetpoint y = hit.step(in);
    EXPECT_EQ(x.q_md_rad_s, y.q_md_rad_s) << k;
    EXPECT_EQ(x.r_md_rad_s, y.r_md_rad_s) << k;
    EXPECT_EQ(clean.hold_error_rad(), hit.hold_error_rad()) << k;
    EXPECT_EQ(clean.hold_reference_n(), hit.hold_reference_n()) << k;
    EXPECT_EQ(hit.last_status(), GuidanceStatus::kOk);
  }
  // The comparison is not empty: the drifting estimate gives a non-zero correction.
  EXPECT_GT(clean.hold_error_rad().norm(), 1e-4);
}

TEST(GuidanceNoAttitude, HoldAndEarthFixedFallBackToZeroRateAndSaySo) {
  Guidance g;
  GuidanceInput in;
  in.dt_s = 0.01;
  in.attitude_valid = false;
  in.C_n_m_hat = est::R3(1.0);
  in.mode = GuidanceMode::kHold;
  RateSetpoint sp = g.step(in);
  EXPECT_EQ(g.last_status(), GuidanceStatus::kNoAttitude);
  EXPECT_FALSE(g.hold_engaged());  // nothing to capture without an attitude
  EXPECT_EQ(sp.q_md_rad_s, 0.0);
  EXPECT_EQ(sp.r_md_rad_s, 0.0);

  in.mode = GuidanceMode::kStabilize;
  in.earth_fixed = true;
  sp = g.step(in);
  EXPECT_EQ(g.last_status(), GuidanceStatus::kNoAttitude);
  EXPECT_EQ(sp.r_md_rad_s, 0.0);

  // SLEW keeps the operator's rate, drops only the earth feed-forward.
  in.mode = GuidanceMode::kSlew;
  in.slew_q_rad_s = 0.1;
  in.dt_s = 0.1;  // one step reaches it: 10 rad/s^2 * 0.1 s
  sp = g.step(in);
  EXPECT_EQ(g.last_status(), GuidanceStatus::kNoAttitude);
  EXPECT_DOUBLE_EQ(sp.q_md_rad_s, 0.1);

  // CAGE needs no attitude, earth-fixed or not.
  in.mode = GuidanceMode::kCage;
  static_cast<void>(g.step(in));
  EXPECT_EQ(g.last_status(), GuidanceStatus::kOk);
}

TEST(GuidanceHold, EngagesOnEntryAndLeavingForgetsTheReference) {
  Guidance g;
  GuidanceInput in;
  in.dt_s = 0.01;
  in.attitude_valid = true;
  in.mode = GuidanceMode::kHold;
  in.C_n_m_hat = est::R3(0.5);
  static_cast<void>(g.step(in));
  ASSERT_TRUE(g.hold_engaged());
  const Vec3 first = g.hold_reference_n();
  EXPECT_NEAR((first - est::R3(0.5).col(0)).norm(), 0.0, 1e-15);

  in.C_n_m_hat = est::R3(0.6);  // staying in HOLD: the reference does not follow the estimate
  static_cast<void>(g.step(in));
  EXPECT_NEAR((g.hold_reference_n() - first).norm(), 0.0, 1e-15);
  EXPECT_GT(g.hold_error_rad().norm(), 0.09);

  in.mode = GuidanceMode::kStabilize;
  static_cast<void>(g.step(in));
  EXPECT_FALSE(g.hold_engaged());
  EXPECT_EQ(g.hold_reference_n(), Vec3::Zero());

  in.mode = GuidanceMode::kHold;  // re-entry captures where the sight is now
  static_cast<void>(g.step(in));
  EXPECT_NEAR((g.hold_reference_n() - est::R3(0.6).col(0)).norm(), 0.0, 1e-15);

  g.reset();
  EXPECT_FALSE(g.hold_engaged());
}

}  // namespace
}  // namespace gimbal::fw
