// Guidance in closed loop with an ideal rate loop (sight_sim.hpp): HOLD against an uncorrected
// gyro bias and a noisy estimator, earth-fixed vs inertial stabilization with the earth rate
// on, and a jump of the attitude estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gimbal/firmware/guidance/guidance.hpp"
#include "sight_sim.hpp"

namespace gimbal::fw {
namespace {

using est::Mat3;
using est::R2;
using est::R3;
using est::Vec3;
using test::kDeg;
using test::kDegPerHour;

constexpr double kHoldLatitude_rad = 40.0 * kDeg;

struct LongRun {
  double error_end_rad = 0.0;          ///< true LOS vs the target, at the end
  double error_300_rad = 0.0;          ///< same, at 300 s
  double error_max_rad = 0.0;          ///< over the whole run
  double error_max_late_rad = 0.0;     ///< over the second half
  double estimator_los_max_rad = 0.0;  ///< largest LOS part of the estimator's error
};

// 600 s at 1 kHz, estimator at 200 Hz, earth-fixed, 40 deg latitude, 100 deg/h on both gyro
// axes, a sight looking north-north-east 5 deg up, rolling with the base.
LongRun run_600_s(GuidanceMode mode, std::uint64_t seed) {
  GuidanceConfig c;
  c.latitude_rad = kHoldLatitude_rad;
  Guidance g;
  EXPECT_EQ(g.configure(c), GuidanceStatus::kOk);
  test::SightTruth truth;
  truth.w_n_0_n = g.earth_rate_n();
  truth.C_n_m = R3(30.0 * kDeg) * R2(-5.0 * kDeg);
  const Vec3 target_n = truth.los_n();
  test::AttitudeErrorModel m;
  m.constant_sigma_rad = 0.03 * kDeg;
  m.gauss_markov_sigma_rad = 0.03 * kDeg;
  m.gauss_markov_tau_s = 30.0;
  m.white_sigma_rad = 0.01 * kDeg;
  test::AttitudeError estimator_error(m, seed);
  const double bias_rad_s = 100.0 * kDegPerHour;

  constexpr double kDt = 1e-3;
  constexpr int kSteps = 600000;
  LongRun r;
  Mat3 C_hat = Mat3::Identity();
  for (int k = 0; k < kSteps; ++k) {
    const double t = kDt * k;
    if (k % 5 == 0) {
      const Vec3 dpsi = estimator_error.next(5 * kDt);
      C_hat = est::exp_so3(dpsi) * truth.C_n_m;
      r.estimator_los_max_rad =
          std::max(r.estimator_los_max_rad, test::los_part(dpsi, truth.los_n()));
    }
    GuidanceInput in;
    in.mode = mode;
    in.earth_fixed = true;
    in.dt_s = kDt;
    in.time_s = t;
    in.attitude_valid = true;
    in.C_n_m_hat = C_hat;
    const RateSetpoint sp = g.step(in);
    EXPECT_EQ(g.last_status(), GuidanceStatus::kOk);
    const Vec3 w_m_0_m(0.02 * std::sin(0.5 * t), sp.q_md_rad_s + bias_rad_s,
                       sp.r_md_rad_s - bias_rad_s);
    truth.step(w_m_0_m, kDt);
    const double e = test::angle_between(truth.los_n(), target_n);
    r.error_max_rad = std::max(r.error_max_rad, e);
    if (k >= kSteps / 2) {
      r.error_max_late_rad = std::max(r.error_max_late_rad, e);
    }
    if (k == kSteps / 2) {
      r.error_300_rad = e;
    }
    r.error_end_rad = e;
  }
  return r;
}

TEST(GuidanceHoldSim, LosErrorStaysBoundedOver600sWith100DegPerHourBiasWhileStabilizeDrifts) {
  const LongRun hold = run_600_s(GuidanceMode::kHold, 11);
  const LongRun stab = run_600_s(GuidanceMode::kStabilize, 11);
  // Plain (earth-fixed) STABILIZE turns with the bias: |b| t = 141 deg/h * 600 s = 23.6 deg,
  // half of it at 300 s.
  const double drift_600_rad = std::sqrt(2.0) * 100.0 * kDegPerHour * 600.0;
  EXPECT_NEAR(stab.error_end_rad, drift_600_rad, 0.02 * drift_600_rad);
  EXPECT_NEAR(stab.error_300_rad, 0.5 * drift_600_rad, 0.02 * drift_600_rad);
  // HOLD: the estimator's error (at engage, where the reference was taken, and now) plus the
  // PI loop's transient while its integrator learns the bias (peak |b| / (w e) = 0.14 deg),
  // and no growth: the second half is within the estimator's error alone.
  EXPECT_LT(hold.error_max_rad, 2.0 * hold.estimator_los_max_rad + 0.15 * kDeg);
  EXPECT_LT(hold.error_max_late_rad, 2.0 * hold.estimator_los_max_rad + 0.01 * kDeg);
  EXPECT_LT(hold.error_end_rad, 0.3 * kDeg);
  EXPECT_LT(hold.estimator_los_max_rad, 0.2 * kDeg);  // the model is what it says
}

// A level sight looking north at 40 deg latitude, perfect estimator, no bias, one hour.
double stabilize_one_hour(bool earth_fixed, Vec3* los_end_n) {
  GuidanceConfig c;
  c.latitude_rad = kHoldLatitude_rad;
  Guidance g;
  EXPECT_EQ(g.configure(c), GuidanceStatus::kOk);
  test::SightTruth truth;
  truth.w_n_0_n = g.earth_rate_n();
  constexpr double kDt = 0.01;
  for (int k = 0; k < 360000; ++k) {
    GuidanceInput in;
    in.earth_fixed = earth_fixed;
    in.dt_s = kDt;
    in.time_s = kDt * k;
    in.attitude_valid = true;
    in.C_n_m_hat = truth.C_n_m;
    const RateSetpoint sp = g.step(in);
    truth.step(Vec3(0.0, sp.q_md_rad_s, sp.r_md_rad_s), kDt);
  }
  *los_end_n = truth.los_n();
  return test::angle_between(truth.los_n(), Vec3::UnitX());
}

TEST(GuidanceStabilizeSim, EarthFixedStaysOnTheGroundInertialTurnsAbout10DegPerHour) {
  Vec3 los_n;
  EXPECT_LT(stabilize_one_hour(true, &los_n), 1e-7);
  const double inertial_rad = stabilize_one_hour(false, &los_n);
  // Omega sin(40 deg) = 9.67 deg/h, towards the east (a star below the pole rises in the east).
  EXPECT_NEAR(inertial_rad / kDeg, 15.041 * std::sin(kHoldLatitude_rad), 0.02);
  EXPECT_GT(los_n.y(), 0.16);
}

// Inertial HOLD over an hour: the sight follows its reference fixed in inertial space, which
// moves in n at -w_n_0_n.
TEST(GuidanceHoldSim, InertialHoldFollowsAReferenceFixedInInertialSpace) {
  GuidanceConfig c;
  c.latitude_rad = kHoldLatitude_rad;
  Guidance g;
  ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
  test::SightTruth truth;
  truth.w_n_0_n = g.earth_rate_n();
  truth.C_n_m = R3(-60.0 * kDeg) * R2(10.0 * kDeg);
  const Vec3 los0_n = truth.los_n();
  constexpr double kDt = 0.01;
  double worst_rad = 0.0;
  for (int k = 0; k < 360000; ++k) {
    const double t = kDt * k;
    GuidanceInput in;
    in.mode = GuidanceMode::kHold;
    in.dt_s = kDt;
    in.time_s = t;
    in.attitude_valid = true;
    in.C_n_m_hat = truth.C_n_m;
    const RateSetpoint sp = g.step(in);
    truth.step(Vec3(0.0, sp.q_md_rad_s, sp.r_md_rad_s), kDt);
    const Vec3 los_inertial_n = est::exp_so3(-truth.w_n_0_n * (t + kDt)) * los0_n;
    worst_rad = std::max(worst_rad, test::angle_between(truth.los_n(), los_inertial_n));
  }
  EXPECT_LT(worst_rad, 1e-6);
  EXPECT_GT(test::angle_between(truth.los_n(), los0_n), 5.0 * kDeg);  // it did turn in n
}

// The estimator has drifted 2.2 deg during an INS gap; the first fusion removes it at 10 s.
// The correction is rate- and acceleration-limited and the sight reaches the reference.
TEST(GuidanceHoldSim, AttitudeEstimateJumpGivesABoundedSmoothSetpoint) {
  GuidanceConfig c;
  c.latitude_rad = kHoldLatitude_rad;
  Guidance g;
  ASSERT_EQ(g.configure(c), GuidanceStatus::kOk);
  test::SightTruth truth;
  truth.w_n_0_n = g.earth_rate_n();
  const Vec3 dpsi_gap(0.0, 1.0 * kDeg, 2.0 * kDeg);
  constexpr double kDt = 1e-3;
  double prev_q = 0.0;
  double prev_r = 0.0;
  double prev_ff_q = 0.0;
  double prev_ff_r = 0.0;
  double max_correction = 0.0;
  int limited_steps = 0;
  est::Vec2 jump_direction = est::Vec2::Zero();
  double overshoot_rad = 0.0;
  for (int k = 0; k < 150000; ++k) {
    const double t = kDt * k;
    GuidanceInput in;
    in.mode = GuidanceMode::kHold;
    in.earth_fixed = true;
    in.dt_s = kDt;
    in.time_s = t;
    in.attitude_valid = true;
    in.C_n_m_hat = t < 10.0 ? Mat3(est::exp_so3(dpsi_gap) * truth.C_n_m) : truth.C_n_m;
    const Vec3 ff = in.C_n_m_hat.transpose() * g.earth_rate_n();
    const RateSetpoint sp = g.step(in);
    const double correction = std::hypot(sp.q_md_rad_s - ff.y(), sp.r_md_rad_s - ff.z());
    max_correction = std::max(max_correction, correction);
    EXPECT_LE(correction, c.hold_max_rate_rad_s + 1e-12) << t;
    if (k > 0) {
      const double step_change = std::hypot(sp.q_md_rad_s - prev_q - (ff.y() - prev_ff_q),
                                            sp.r_md_rad_s - prev_r - (ff.z() - prev_ff_r));
      EXPECT_LE(step_change, c.hold_max_accel_rad_s2 * kDt + 1e-12) << t;
    }
    limited_steps += sp.limited ? 1 : 0;
    if (k == 10000) {
      jump_direction = g.hold_error_rad().normalized();
    }
    if (k > 10000) {  // the error along the jump: negative once the sight overshoots
      overshoot_rad = std::max(overshoot_rad, -g.hold_error_rad().dot(jump_direction));
    }
    prev_q = sp.q_md_rad_s;
    prev_r = sp.r_md_rad_s;
    prev_ff_q = ff.y();
    prev_ff_r = ff.z();
    truth.step(Vec3(0.0, sp.q_md_rad_s, sp.r_md_rad_s), kDt);
  }
  EXPECT_GT(max_correction, 0.99 * c.hold_max_rate_rad_s);  // the limit was reached ...
  EXPECT_GT(limited_steps, 1000);                           // ... for a while
  // The PI's zero overshoots a step by 6 % (0.14 deg of 2.2); an integrator that wound up
  // while the rate limit acted would add to it (0.48 deg without the conditional integration).
  EXPECT_LT(overshoot_rad, 0.2 * kDeg);
  // The reference was taken from the drifted estimate at engage; once the estimate is right
  // the true sight goes there.
  const Vec3 reference_true_n = est::exp_so3(dpsi_gap).col(0);
  EXPECT_LT(test::angle_between(truth.los_n(), reference_true_n), 0.01 * kDeg);
  EXPECT_LT(g.hold_error_rad().norm(), 0.01 * kDeg);
}

}  // namespace
}  // namespace gimbal::fw
