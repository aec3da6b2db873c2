// Guidance: CAGE on a moving base (the joint loop with the base motion fed forward) and SLEW's
// rate and acceleration limits, both through an ideal rate loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gimbal/estimator/frames.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "sight_sim.hpp"

namespace gimbal::fw {
namespace {

using est::Mat3;
using est::Vec3;
using test::kDeg;
using test::kDegPerHour;

struct CageRun {
  double error_end_rad = 0.0;       ///< |joint error| at the end
  double error_late_max_rad = 0.0;  ///< over the last 5 s
  double joint_rate_max_rad_s = 0.0;
};

// The base rolls, pitches and yaws and the turret turns; the sight's true inertial rates are
// the set-points (plus a bias); the joints move as the chain (eqs. 2-3) says they must:
//   theta_m_dot = q_m - (C_m_t w_t_0_t)_y,  psi_m_dot = (r_m - (C_m_t w_t_0_t)_z) / cos theta_m.
CageRun run_cage(bool ins_rates_valid, double bias_rad_s) {
  Guidance g;
  EXPECT_EQ(g.configure(GuidanceConfig{}), GuidanceStatus::kOk);
  est::JointAngles j{0.2, 0.4, -0.1};
  constexpr double kDt = 1e-3;
  CageRun r;
  for (int k = 0; k < 10000; ++k) {
    const double t = kDt * k;
    const Vec3 w_b_0_b(0.2 * std::sin(1.3 * t), 0.15 * std::sin(0.9 * t + 1.0),
                       0.3 * std::sin(0.5 * t));
    const double psi_t_rate = 0.2 * std::cos(0.4 * t);
    GuidanceInput in;
    in.mode = GuidanceMode::kCage;
    in.dt_s = kDt;
    in.time_s = t;
    in.joints = j;
    in.psi_t_rate_rad_s = psi_t_rate;
    in.ins_rates_valid = ins_rates_valid;
    in.w_b_0_b_rad_s = w_b_0_b;
    in.cage_psi_m_rad = -0.3;
    in.cage_theta_m_rad = 0.25;
    const RateSetpoint sp = g.step(in);
    EXPECT_EQ(g.last_status(), GuidanceStatus::kOk);
    EXPECT_EQ(sp.feedforward_missing, !ins_rates_valid);

    const Vec3 w_t_0_t = est::C_b_t(j).transpose() * w_b_0_b + psi_t_rate * Vec3::UnitZ();
    const Vec3 a = est::C_t_m(j).transpose() * w_t_0_t;
    const double theta_rate = sp.q_md_rad_s + bias_rad_s - a.y();
    const double psi_rate = (sp.r_md_rad_s + bias_rad_s - a.z()) / std::cos(j.theta_m_rad);
    r.joint_rate_max_rad_s = std::max(r.joint_rate_max_rad_s, std::hypot(psi_rate, theta_rate));
    j.psi_t_rad += psi_t_rate * kDt;
    j.psi_m_rad += psi_rate * kDt;
    j.theta_m_rad += theta_rate * kDt;
    const double e = std::hypot(j.psi_m_rad + 0.3, j.theta_m_rad - 0.25);
    if (k >= 5000) {
      r.error_late_max_rad = std::max(r.error_late_max_rad, e);
    }
    r.error_end_rad = e;
  }
  return r;
}

TEST(GuidanceCageSim, ConvergesToTheCommandedJointsOnAMovingBase) {
  const CageRun ff = run_cage(true, 0.0);
  EXPECT_LT(ff.error_late_max_rad, 1e-6);          // the base motion is cancelled exactly
  EXPECT_LE(ff.joint_rate_max_rad_s, 0.5 + 1e-9);  // the cage rate limit holds
  EXPECT_GT(ff.joint_rate_max_rad_s, 0.49);        // and was reached (0.86 rad away)
  // An uncorrected 100 deg/h bias leaves b / K_c (1e-4 rad) at most.
  const CageRun biased = run_cage(true, 100.0 * kDegPerHour);
  EXPECT_LT(biased.error_late_max_rad, 1.5 * std::sqrt(2.0) * 100.0 * kDegPerHour / 5.0);
  // Without the INS rates the loop still converges but lags the base (0.3 rad/s / K_c):
  // the feed-forward is what cancels it.
  const CageRun no_ff = run_cage(false, 0.0);
  EXPECT_GT(no_ff.error_late_max_rad, 0.02);
  EXPECT_LT(no_ff.error_late_max_rad, 0.2);
}

TEST(GuidanceSlew, RespectsRateAndAccelerationLimitsAndReachesTheCommand) {
  GuidanceConfig c;  // 1 rad/s, 10 rad/s^2
  Guidance g;
  ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
  constexpr double kDt = 5e-4;
  GuidanceInput in;
  in.mode = GuidanceMode::kSlew;
  in.dt_s = kDt;
  in.slew_q_rad_s = 3.0;  // |(3, 4)| = 5: limited to 1 rad/s along (0.6, 0.8)
  in.slew_r_rad_s = 4.0;
  double q = 0.0;
  double r = 0.0;
  for (int k = 0; k < 400; ++k) {
    in.time_s = kDt * k;
    const RateSetpoint sp = g.step(in);
    EXPECT_LE(std::hypot(sp.q_md_rad_s, sp.r_md_rad_s), c.slew_max_rate_rad_s + 1e-12);
    EXPECT_LE(std::hypot(sp.q_md_rad_s - q, sp.r_md_rad_s - r),
              c.slew_max_accel_rad_s2 * kDt + 1e-12);
    EXPECT_TRUE(sp.limited);  // the rate limit acts throughout
    if (k == 100) {
      EXPECT_NEAR(sp.q_md_rad_s, 0.6 * 101 * 10.0 * kDt, 1e-12);  // still ramping at 10 rad/s^2
    }
    q = sp.q_md_rad_s;
    r = sp.r_md_rad_s;
  }
  EXPECT_NEAR(q, 0.6, 1e-12);  // reached after 0.1 s, direction kept
  EXPECT_NEAR(r, 0.8, 1e-12);

  in.slew_q_rad_s = 0.2;  // inside the limits: reached, then not limited
  in.slew_r_rad_s = -0.1;
  RateSetpoint sp;
  for (int k = 0; k < 400; ++k) {
    in.time_s += kDt;
    sp = g.step(in);
  }
  EXPECT_DOUBLE_EQ(sp.q_md_rad_s, 0.2);
  EXPECT_DOUBLE_EQ(sp.r_md_rad_s, -0.1);
  EXPECT_FALSE(sp.limited);

  // Leaving SLEW drops the operator rate; re-entering ramps up from zero again.
  in.mode = GuidanceMode::kStabilize;
  in.time_s += kDt;
  sp = g.step(in);
  EXPECT_EQ(sp.q_md_rad_s, 0.0);
  in.mode = GuidanceMode::kSlew;
  in.time_s += kDt;
  sp = g.step(in);
  EXPECT_LE(std::hypot(sp.q_md_rad_s, sp.r_md_rad_s), c.slew_max_accel_rad_s2 * kDt + 1e-12);
}

TEST(GuidanceSlew, EarthFixedAddsTheEarthRateSeenInM) {
  GuidanceConfig c;
  c.latitude_rad = 40.0 * kDeg;
  Guidance g;
  ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
  GuidanceInput in;
  in.mode = GuidanceMode::kSlew;
  in.earth_fixed = true;
  in.dt_s = 0.1;
  in.attitude_valid = true;
  in.C_n_m_hat = est::R3(1.2) * est::R2(-0.4);
  in.slew_q_rad_s = 0.05;
  in.slew_r_rad_s = 0.02;
  const RateSetpoint sp = g.step(in);
  const Vec3 ff = in.C_n_m_hat.transpose() * g.earth_rate_n();
  EXPECT_NEAR(sp.q_md_rad_s, 0.05 + ff.y(), 1e-15);
  EXPECT_NEAR(sp.r_md_rad_s, 0.02 + ff.z(), 1e-15);
  EXPECT_GT(std::abs(ff.y()) + std::abs(ff.z()), 1e-5);  // not a vanishing check
}

}  // namespace
}  // namespace gimbal::fw
