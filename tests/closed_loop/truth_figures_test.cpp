// The truth figures of a run where the sight line turns far: through the zenith (the
// elevation joint through 90 deg, the two-axis gimbal's singular point) and past 180 deg of
// azimuth. The sight moves at a constant rate, so above 5 Hz it does not move at all: its
// jitter must be zero, not the 359 262 urad the issue saw from the azimuth flipping by 180 deg
// at the zenith (or jumping by 360 deg at the wrap) inside the high-pass.
#include "gimbal/closed_loop/truth_figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "gimbal/estimator/ekf.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {
namespace {

constexpr double kDeg = est::units::kDeg;

/// Observes 12 s at the inner rate with joints(t) and a level, still vehicle; the summary.
RunSummary observe_joints(const std::function<est::JointAngles(double)>& joints) {
  const sim::ScenarioConfig sc = sim::default_config().scenario;
  const double T = sim::inner_period_s(sc);
  TruthFigures figures(sc);
  const est::AttitudeBiasEkf ekf;  // not initialized: no attitude error is taken from it
  const Eigen::Matrix3d c_0_n = Eigen::Matrix3d::Identity();
  const sim::MotionSample still{};
  const Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  const auto steps = static_cast<std::uint64_t>(std::llround(12.0 / T));
  for (std::uint64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * T;
    const est::JointAngles j = joints(t);
    figures.observe({t, c_0_n, still, j, bias}, ekf);
  }
  RunSummary s;
  figures.finish(s, steps, T);
  return s;
}

TEST(TruthFigures, ASightLineThroughTheZenithHasNoJitterAndIsFlagged) {
  // 60 deg + 5 deg/s: the elevation joint passes 90 deg at t = 6 s, after the 5 s the jitter
  // leaves to the high-pass's start.
  const RunSummary s = observe_joints([](double t) {
    return est::JointAngles{0.0, 0.0, (60.0 + 5.0 * t) * kDeg};
  });
  EXPECT_LT(s.los_jitter_rms_urad, 0.01);
  for (const double tone : s.jitter_tone_az_urad) {
    EXPECT_LT(tone, 0.01);
  }
  EXPECT_NEAR(s.gimbal_lock_s, 6.0, 1e-3);
  EXPECT_NEAR(s.elevation_max_abs_deg, 120.0, 1e-6);
}

TEST(TruthFigures, ASightLineTurningPast180DegreesHasNoJitter) {
  // 22.5 deg/s in azimuth for 12 s: 270 deg, the drift's azimuth wraps from 180 to -180 at
  // t = 8 s.
  const RunSummary s = observe_joints([](double t) {
    return est::JointAngles{0.0, 22.5 * t * kDeg, 10.0 * kDeg};
  });
  EXPECT_LT(s.los_jitter_rms_urad, 0.01);
  EXPECT_TRUE(std::isinf(s.gimbal_lock_s));
  EXPECT_NEAR(s.elevation_max_abs_deg, 10.0, 1e-9);
}

TEST(TruthFigures, AnOscillationAbove5HzIsTheJitterWhateverTheAzimuth) {
  // A 1 mrad, 60 rad/s elevation oscillation while the sight turns past 180 deg: the jitter is
  // that tone through the 5 Hz Butterworth high-pass (gain r^2 / sqrt(1 + r^4), r = 9.55 / 5),
  // on the elevation axis; the azimuth axis sees only the kinematic coupling, the 22.5 deg/s
  // turn times d(cos theta_m) = sin(20 deg) 1e-3 at 60 rad/s: 0.39 * 0.34e-3 / 60 = 2.2 urad.
  const RunSummary s = observe_joints([](double t) {
    return est::JointAngles{0.0, 22.5 * t * kDeg, 20.0 * kDeg + 1e-3 * std::sin(60.0 * t)};
  });
  const double r = 60.0 / (2.0 * std::numbers::pi) / 5.0;
  const double amplitude_urad = 1000.0 * r * r / std::sqrt(1.0 + r * r * r * r);
  EXPECT_NEAR(s.jitter_tone_el_urad[0], amplitude_urad, 1.0);
  EXPECT_NEAR(s.jitter_tone_az_urad[0], 2.2, 0.2);
  EXPECT_NEAR(s.los_jitter_el_rms_urad, amplitude_urad / std::sqrt(2.0), 2.0);
  EXPECT_LT(s.los_jitter_az_rms_urad, 2.0);
}

}  // namespace
}  // namespace gimbal::sim::closed_loop

namespace gimbal::sim::closed_loop {
namespace {

// gimbal-sim --truth-rates: an elevation joint swinging at 7 Hz on a still, level vehicle is a
// sight rate about the sight's own elevation axis of the joint's rate (nose up positive, as
// theta_m), one value per inner step, and nothing about azimuth or of the base.
TEST(TruthFigures, InnerRatesAreTheSightsOwnRatePerStep) {
  const sim::ScenarioConfig sc = sim::default_config().scenario;
  const double T = sim::inner_period_s(sc);
  TruthFigures figures(sc);
  figures.keep_inner_rates(sc);
  const est::AttitudeBiasEkf ekf;
  const Eigen::Matrix3d c_0_n = Eigen::Matrix3d::Identity();
  const sim::MotionSample still{};
  const Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  constexpr double kA = 1e-3;
  const double w = 2.0 * std::numbers::pi * 7.0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * T;
    figures.observe({t, c_0_n, still, {0.0, 0.0, kA * std::sin(w * t)}, bias}, ekf);
  }
  const InnerRateTruth& r = figures.inner_rates();
  EXPECT_DOUBLE_EQ(r.sample_rate_hz, 2000.0);
  ASSERT_EQ(r.sight_el_rad_s.size(), 4001U);
  EXPECT_EQ(r.sight_el_rad_s[0], 0.0);
  for (std::size_t k = 1; k <= 4000; ++k) {
    // The step's mean rate: (theta(t_k) - theta(t_k-1)) / T.
    const double tk = static_cast<double>(k) * T;
    const double want = kA * (std::sin(w * tk) - std::sin(w * (tk - T))) / T;
    ASSERT_NEAR(r.sight_el_rad_s[k], want, 1e-9) << k;
    ASSERT_NEAR(r.sight_az_rad_s[k], 0.0, 1e-9) << k;
    ASSERT_NEAR(r.base_el_rad_s[k], 0.0, 1e-12) << k;
    ASSERT_NEAR(r.base_az_rad_s[k], 0.0, 1e-12) << k;
  }
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
