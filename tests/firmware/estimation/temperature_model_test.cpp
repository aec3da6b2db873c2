// The DTG temperature model (firmware/estimation/temperature_model.hpp): the line it fits
// through its bins, when it is applied, and what it ignores.
#include "gimbal/firmware/estimation/temperature_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {
namespace {

using est::units::kDegPerHour;

Eigen::Vector2d line(double t_c) {
  return Eigen::Vector2d(100.0 + 4.0 * (t_c - 25.0), 60.0 - 3.0 * (t_c - 25.0)) * kDegPerHour;
}

TEST(TemperatureModel, FitsTheLineThroughItsBinsOnceTheySpanEnough) {
  TemperatureModel m;
  EXPECT_EQ(m.bias_at(30.0), Eigen::Vector2d::Zero());  // nothing learnt: no feed-forward
  // A warm-up from 20 to 26 degC: 6 K, below a 10-K span: not applied.
  for (double t = 20.0; t < 26.0; t += 0.05) {
    m.add(t, line(t));
  }
  EXPECT_FALSE(m.fit(10.0).active);
  EXPECT_EQ(m.bias_at(22.0), Eigen::Vector2d::Zero());
  for (double t = 26.0; t <= 46.0; t += 0.05) {
    m.add(t, line(t));
  }
  const TemperatureFit& f = m.fit(10.0);
  ASSERT_TRUE(f.active);
  EXPECT_GE(f.span_k, 24.0);
  // The bins hold means over 2 K: the line through them is the line (the means of a line).
  EXPECT_NEAR(f.slope_rad_s_per_k.x() / kDegPerHour, 4.0, 0.05);
  EXPECT_NEAR(f.slope_rad_s_per_k.y() / kDegPerHour, -3.0, 0.05);
  for (double t : {21.0, 33.3, 45.0}) {
    EXPECT_NEAR(m.bias_at(t).x() / kDegPerHour, line(t).x() / kDegPerHour, 0.5) << t;
    EXPECT_NEAR(m.bias_at(t).y() / kDegPerHour, line(t).y() / kDegPerHour, 0.5) << t;
  }
  // Not extrapolated: held at the span's ends.
  EXPECT_EQ(m.bias_at(80.0), m.bias_at(f.max_c));
  EXPECT_EQ(m.bias_at(-30.0), m.bias_at(f.min_c));
  EXPECT_EQ(m.bias_at(std::numeric_limits<double>::quiet_NaN()), Eigen::Vector2d::Zero());
}

TEST(TemperatureModel, IgnoresWhatIsNotFiniteOrOutsideItsBins) {
  TemperatureModel m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.add(nan, line(25.0));
  m.add(25.0, Eigen::Vector2d(nan, 0.0));
  m.add(-41.0, line(25.0));
  m.add(88.0, line(25.0));
  m.add(std::numeric_limits<double>::infinity(), line(25.0));
  EXPECT_EQ(m.observations(), 0U);
  EXPECT_EQ(m.bins(), TemperatureModel::Bins{});
}

TEST(TemperatureModel, ABinsWeightStopsAtItsCapSoThatAnAgingDtgIsFollowed) {
  TemperatureModel m;
  for (std::uint32_t i = 0; i < 2 * TemperatureModel::kMaxBinCount; ++i) {
    m.add(25.0, Eigen::Vector2d(1e-4, 0.0));
  }
  const TemperatureBin& b = m.bins()[32];  // [24, 26) degC
  EXPECT_EQ(b.count, TemperatureModel::kMaxBinCount);
  EXPECT_NEAR(b.bias_y_rad_s, 1e-4, 1e-12);
  // The DTG's bias moved: after one cap's worth of observations the mean is 1 - 1/e of the way.
  for (std::uint32_t i = 0; i < TemperatureModel::kMaxBinCount; ++i) {
    m.add(25.0, Eigen::Vector2d(2e-4, 0.0));
  }
  EXPECT_NEAR(m.bins()[32].bias_y_rad_s, 1e-4 + 1e-4 * (1.0 - std::exp(-1.0)), 2e-7);
}

}  // namespace
}  // namespace gimbal::fw
