// Vehicle and revolving-base motion: the paper's profile, analytic derivatives against finite
// differences, the chain rates, the earth rate and the lever arm.
#include "gimbal/scenario/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/frames.hpp"

namespace gimbal::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using est::units::kDeg;

constexpr double kLat = 39.9 * kDeg;
constexpr double kH = 1e-5;  // finite-difference step, s

MotionProfile rough() { return *motion_preset("rough"); }

template <class F>
auto central(const F& f, double t) {
  using R = decltype(f(t));
  return R((f(t + kH) - f(t - kH)) / (2.0 * kH));
}

TEST(Motion, PaperPresetIsSectionSixsProfile) {
  const VehicleMotion m(paper_motion(), false, 0.0);
  const double pi = std::numbers::pi;
  for (const double t : {0.0, 1.234, 77.7}) {
    const MotionSample s = m.sample(t);
    const double delta = 0.01 * kDeg * std::sin(101.0 * t) + 0.0001 * kDeg * std::sin(258.0 * t);
    EXPECT_NEAR(s.roll.angle_rad,
                1.5 * kDeg * std::sin(0.6 * t) + 1.0 * kDeg * std::sin(0.3 * t) + delta, 1e-15);
    EXPECT_NEAR(s.pitch.angle_rad,
                -1.5 * kDeg * std::sin(0.6 * t) + 1.0 * kDeg * std::sin(0.3 * t) + delta, 1e-15);
    EXPECT_NEAR(s.yaw.angle_rad,
                1.5 * kDeg * std::sin(0.6 * t + pi / 3.0) +
                    1.0 * kDeg * std::sin(0.3 * t + pi / 3.0) + delta,
                1e-15);
    EXPECT_NEAR(s.psi_t.angle_rad, 0.1 * kDeg * std::sin(60.0 * t + pi / 4.0) + delta, 1e-15);
    EXPECT_TRUE(s.a_b_0_b_m_s2.isZero());
    // The attitude and the Euler-rate relation are the estimator's conventions.
    const Matrix3d c = est::C_n_b_from_euler(s.roll.angle_rad, s.pitch.angle_rad, s.yaw.angle_rad);
    EXPECT_LT((s.C_n_b - c).cwiseAbs().maxCoeff(), 1e-15);
    const Vector3d w = est::euler_rate_matrix(s.roll.angle_rad, s.pitch.angle_rad) *
                       Vector3d(s.roll.rate_rad_s, s.pitch.rate_rad_s, s.yaw.rate_rad_s);
    EXPECT_LT((s.w_b_n_b_rad_s - w).norm(), 1e-17);
  }
}

TEST(Motion, PresetsAreFoundByNameAndUnknownNamesAreRefused) {
  for (const std::string_view name : motion_preset_names()) {
    EXPECT_TRUE(motion_preset(name).has_value()) << name;
  }
  EXPECT_EQ(*motion_preset("paper"), paper_motion());
  EXPECT_EQ(*motion_preset("static"), MotionProfile{});
  const auto bad = motion_preset("bumpy");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("bumpy"), std::string::npos);
  // "rough" is rougher than the paper on every angle.
  const MotionSample r = VehicleMotion(rough(), false, 0.0).sample(3.0);
  const MotionSample p = VehicleMotion(paper_motion(), false, 0.0).sample(3.0);
  EXPECT_GT(r.w_b_n_b_rad_s.norm(), p.w_b_n_b_rad_s.norm());
}

TEST(Motion, AngleRatesAndAccelerationsMatchFiniteDifferences) {
  const VehicleMotion m(rough(), true, kLat);
  using Get = double (*)(const MotionSample&);
  const Get getters[] = {[](const MotionSample& s) { return s.roll.angle_rad; },
                         [](const MotionSample& s) { return s.pitch.angle_rad; },
                         [](const MotionSample& s) { return s.yaw.angle_rad; },
                         [](const MotionSample& s) { return s.psi_t.angle_rad; }};
  const Get rates[] = {[](const MotionSample& s) { return s.roll.rate_rad_s; },
                       [](const MotionSample& s) { return s.pitch.rate_rad_s; },
                       [](const MotionSample& s) { return s.yaw.rate_rad_s; },
                       [](const MotionSample& s) { return s.psi_t.rate_rad_s; }};
  const Get accels[] = {[](const MotionSample& s) { return s.roll.accel_rad_s2; },
                        [](const MotionSample& s) { return s.pitch.accel_rad_s2; },
                        [](const MotionSample& s) { return s.yaw.accel_rad_s2; },
                        [](const MotionSample& s) { return s.psi_t.accel_rad_s2; }};
  for (const double t : {0.3, 12.0, 101.7}) {
    for (int i = 0; i < 4; ++i) {
      const auto at = [&](Get g) { return [&m, g](double tt) { return g(m.sample(tt)); }; };
      const MotionSample s = m.sample(t);
      EXPECT_NEAR(rates[i](s), central(at(getters[i]), t), 1e-7 * (1.0 + std::abs(rates[i](s))))
          << "angle " << i << " t " << t;
      EXPECT_NEAR(accels[i](s), central(at(rates[i]), t), 1e-6 * (1.0 + std::abs(accels[i](s))))
          << "angle " << i << " t " << t;
    }
  }
}

TEST(Motion, BodyRateMatchesTheKinematicsOfTheAttitude) {
  // C_n_b' = C_n_b [w_b_n_b x]: an independent check of the Euler-rate matrix use.
  const VehicleMotion m(rough(), false, 0.0);
  for (const double t : {0.5, 9.0, 33.3}) {
    const Matrix3d c_dot = central([&](double tt) { return m.sample(tt).C_n_b; }, t);
    const MotionSample s = m.sample(t);
    const Vector3d w = est::vee(s.C_n_b.transpose() * c_dot);
    EXPECT_LT((w - s.w_b_n_b_rad_s).norm(), 2e-7) << t;
  }
}

TEST(Motion, BodyAccelerationsMatchFiniteDifferencesOfTheRates) {
  const VehicleMotion m(rough(), true, kLat);
  for (const double t : {0.5, 9.0, 33.3}) {
    const MotionSample s = m.sample(t);
    const Vector3d d_wbn = central([&](double tt) { return m.sample(tt).w_b_n_b_rad_s; }, t);
    const Vector3d d_wb0 = central([&](double tt) { return m.sample(tt).w_b_0_b_rad_s; }, t);
    EXPECT_LT((d_wbn - s.alpha_b_n_b_rad_s2).norm(), 1e-6 * (1.0 + s.alpha_b_n_b_rad_s2.norm()));
    EXPECT_LT((d_wb0 - s.alpha_b_0_b_rad_s2).norm(), 1e-6 * (1.0 + s.alpha_b_0_b_rad_s2.norm()));
  }
}

TEST(Motion, RevolvingBaseRateIsTheChainRateOfEquation2a) {
  const VehicleMotion m(paper_motion(), true, kLat);
  for (const double t : {0.01, 4.0, 60.5}) {
    const MotionSample s = m.sample(t);
    const est::JointAngles j{s.psi_t.angle_rad, 0.0, 0.0};
    const est::JointRates jd{s.psi_t.rate_rad_s, 0.0, 0.0};
    const est::ChainRates chain = est::chain_rates(s.w_b_0_b_rad_s, j, jd);
    EXPECT_LT((chain.w_t_0_t - s.w_t_0_t_rad_s).norm(), 1e-15);
    EXPECT_LT((s.C_n_t - s.C_n_b * est::R3(s.psi_t.angle_rad)).norm(), 1e-15);
  }
}

TEST(Motion, RevolvingBaseAccelerationMatchesFiniteDifferenceOfItsRate) {
  const VehicleMotion m(rough(), true, kLat);
  for (const double t : {0.5, 9.0, 33.3}) {
    const MotionSample s = m.sample(t);
    const Vector3d d = central([&](double tt) { return m.sample(tt).w_t_0_t_rad_s; }, t);
    EXPECT_LT((d - s.alpha_t_0_t_rad_s2).norm(), 1e-6 * (1.0 + s.alpha_t_0_t_rad_s2.norm())) << t;
  }
}

TEST(Motion, RevolvingBaseRateIsTheInertialRateOfItsInertialAttitude) {
  // C_0_t = C_0_n C_n_t and C_0_t' = C_0_t [w_t_0_t x]: ties the earth rate in the rates to
  // the attitude of n.
  const VehicleMotion m(rough(), true, kLat);
  const auto c_0_t = [&](double tt) { return Matrix3d(m.C_0_n(tt) * m.sample(tt).C_n_t); };
  for (const double t : {2.0, 500.0}) {
    const Vector3d w = est::vee(c_0_t(t).transpose() * central(c_0_t, t));
    // Far below the earth rate (7.3e-5 rad/s), so a missing or wrong earth term shows.
    EXPECT_LT((w - m.sample(t).w_t_0_t_rad_s).norm(), 2e-7) << t;
  }
}

TEST(Motion, EarthRateAppearsInTheBodyRateWithAStaticProfile) {
  MotionProfile p = *motion_preset("static");
  p.roll.offset_rad = 5.0 * kDeg;
  p.pitch.offset_rad = -3.0 * kDeg;
  p.yaw.offset_rad = 40.0 * kDeg;
  const VehicleMotion with(p, true, kLat);
  const VehicleMotion without(p, false, kLat);
  for (const double t : {0.0, 100.0}) {
    const MotionSample s = with.sample(t);
    const Vector3d expected = s.C_n_b.transpose() * est::earth_rate_n(kLat);
    EXPECT_LT((s.w_b_0_b_rad_s - expected).norm(), 1e-18);
    EXPECT_NEAR(s.w_b_0_b_rad_s.norm(), 7.292115e-5, 1e-12);
    EXPECT_TRUE(s.w_b_n_b_rad_s.isZero());
    EXPECT_TRUE(s.alpha_b_0_b_rad_s2.isZero());
    EXPECT_TRUE(without.sample(t).w_b_0_b_rad_s.isZero());
  }
}

TEST(Motion, NavigationFrameTurnsAboutTheEarthAxisInInertialSpace) {
  const VehicleMotion m(paper_motion(), true, kLat);
  const Vector3d w = est::earth_rate_n(kLat);
  EXPECT_TRUE(m.C_0_n(0.0).isIdentity(0.0));
  const double t = 3600.0;
  const Matrix3d c = m.C_0_n(t);
  EXPECT_LT((c * w - w).norm(), 1e-18);  // the axis is fixed
  // A 1 s step: the truncation error (w^3 h^2 / 6) is far below the rounding of a 10 us one.
  const Matrix3d c_dot = (m.C_0_n(t + 1.0) - m.C_0_n(t - 1.0)) / 2.0;
  EXPECT_LT((c_dot - c * est::skew(w)).norm(), 1e-12);
  EXPECT_NEAR(std::acos(0.5 * (c.trace() - 1.0)), 7.292115e-5 * t, 1e-9);
  EXPECT_TRUE(VehicleMotion(paper_motion(), false, kLat).C_0_n(t).isIdentity(0.0));
}

TEST(Motion, PointTAccelerationIsTheSecondDerivativeOfItsInertialPosition) {
  // Body reference point fixed at the inertial origin: p_t(t) = C_0_n C_n_b r.
  MotionProfile p = rough();
  p.linear_accel_terms.clear();
  p.r_t_b_b_m = Vector3d(0.4, -0.3, -0.5);
  const VehicleMotion m(p, true, kLat);
  const auto pos = [&](double tt) {
    return Vector3d(m.C_0_n(tt) * m.sample(tt).C_n_b * p.r_t_b_b_m);
  };
  constexpr double kH2 = 1e-4;
  for (const double t : {1.0, 20.0}) {
    const Vector3d acc_0 = (pos(t + kH2) - 2.0 * pos(t) + pos(t - kH2)) / (kH2 * kH2);
    const MotionSample s = m.sample(t);
    const Vector3d acc_t = (m.C_0_n(t) * s.C_n_t).transpose() * acc_0;
    EXPECT_LT((acc_t - s.a_t_0_t_m_s2).norm(), 1e-4 * (1.0 + s.a_t_0_t_m_s2.norm())) << t;
    EXPECT_GT(s.a_t_0_t_m_s2.norm(), 1e-3);  // the lever arm is exercised
  }
}

TEST(Motion, LinearAccelerationOfTheVehicleReachesPointTInFrameT) {
  MotionProfile p = *motion_preset("static");
  p.psi_t.offset_rad = 30.0 * kDeg;
  p.linear_accel_b_m_s2 = Vector3d(1.0, 2.0, 3.0);
  p.linear_accel_terms = {AccelSineTerm{Vector3d(0.0, 0.0, 0.5), 4.0, 0.2}};
  const VehicleMotion m(p, false, 0.0);
  const double t = 0.7;
  const Vector3d a_b = p.linear_accel_b_m_s2 + Vector3d(0.0, 0.0, 0.5 * std::sin(4.0 * t + 0.2));
  const MotionSample s = m.sample(t);
  EXPECT_LT((s.a_b_0_b_m_s2 - a_b).norm(), 1e-15);
  EXPECT_LT((s.a_t_0_t_m_s2 - est::R3(30.0 * kDeg).transpose() * a_b).norm(), 1e-15);
}

TEST(Motion, BaseMotionCarriesTheRevolvingBaseKinematics) {
  const MotionSample s = VehicleMotion(rough(), true, kLat).sample(2.5);
  const sim::plant::BaseMotion b = base_motion(s);
  EXPECT_EQ(b.C_n_t, s.C_n_t);
  EXPECT_EQ(b.w_t_0_t_rad_s, s.w_t_0_t_rad_s);
  EXPECT_EQ(b.alpha_t_0_t_rad_s2, s.alpha_t_0_t_rad_s2);
  EXPECT_EQ(b.a_t_0_t_m_s2, s.a_t_0_t_m_s2);
}

}  // namespace
}  // namespace gimbal::sim
