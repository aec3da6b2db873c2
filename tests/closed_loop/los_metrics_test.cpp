#include "gimbal/closed_loop/los_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gimbal::sim::closed_loop {
namespace {

TEST(LosMetrics, DriftOfARotatedDirectionIsTheRotation) {
  DriftTracker d;
  d.start(Eigen::Vector3d::UnitX());
  // 0.01 rad up (NED: up is -z).
  const DriftSample s = d.sample(Eigen::Vector3d(std::cos(0.01), 0.0, -std::sin(0.01)));
  EXPECT_NEAR(s.el_rad, 0.01, 1e-15);
  EXPECT_NEAR(s.az_rad, 0.0, 1e-15);
  EXPECT_NEAR(s.total_rad, 0.01, 1e-15);
  const DriftSample w = d.sample(Eigen::Vector3d(std::cos(3.1), -std::sin(3.1), 0.0));
  EXPECT_NEAR(w.az_rad, -3.1, 1e-12);  // no wrap-around jump
}

TEST(LosMetrics, SightLineMotionSumsWhatTheLineTurnedThroughTheZenith) {
  // Pitching up from 80 to 100 deg in 0.1 deg steps: 20 deg of elevation, no azimuth, though
  // the line's azimuth against the horizon flips by 180 deg at the zenith.
  SightLineMotion m;
  AzEl a{};
  for (int i = 0; i <= 200; ++i) {
    const double theta = (80.0 + 0.1 * i) * std::numbers::pi / 180.0;
    a = m.step(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix());
  }
  EXPECT_NEAR(a.el_rad, 20.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(a.az_rad, 0.0, 1e-12);
  // Turning right by 400 deg about the line's own z: 400 deg of azimuth, never wrapped.
  SightLineMotion t;
  for (int i = 0; i <= 400; ++i) {
    a = t.step(Eigen::AngleAxisd(i * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix());
  }
  EXPECT_NEAR(a.az_rad, 400.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(a.el_rad, 0.0, 1e-12);
}

TEST(LosMetrics, ToneAmplitudeRecoversEachToneOfAMixture) {
  ToneAmplitude a60(60.0);
  ToneAmplitude a101(101.0);
  // 100 s, as in a run: the leakage of a tone of amplitude A at a distance dw is about
  // A / (dw T) = 3 / (41 * 100) = 7e-4 here.
  for (int k = 0; k < 200000; ++k) {
    const double t = k * 5e-4;
    const double x =
        3.0 * std::sin(60.0 * t + 0.3) + 0.5 * std::sin(101.0 * t) + 1e-3 * std::sin(258.0 * t);
    a60.add(t, x);
    a101.add(t, x);
  }
  EXPECT_NEAR(a60.amplitude(), 3.0, 1e-3);
  EXPECT_NEAR(a101.amplitude(), 0.5, 1.5e-3);
}

TEST(LosMetrics, HighPassRemovesARampAndPassesA60RadPerSecondTone) {
  HighPass2 hp(5.0, 2000.0);
  double last = 0.0;
  ToneAmplitude tone(60.0);
  for (int k = 0; k < 40000; ++k) {
    const double t = k * 5e-4;
    last = hp.step(0.05 * t + 1e-3 * std::sin(60.0 * t));
    if (t > 5.0) {
      tone.add(t, last);
    }
  }
  EXPECT_NEAR(tone.amplitude(), 1e-3, 0.1e-3);  // 9.5 Hz is above the 5 Hz corner
  EXPECT_LT(std::abs(last), 2e-3);              // the ramp is gone
}

TEST(LosMetrics, PercentileInterpolates) {
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile({0.0, 10.0}, 0.95), 9.5);
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
