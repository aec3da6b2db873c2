// The runner's contract: deterministic for a seed, different seeds differ, bad configs and
// diverging simulations stop with a clear error.
#include <gtest/gtest.h>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/closed_loop/report.hpp"

namespace gimbal::sim::closed_loop {
namespace {

sim::SimConfig short_config(double duration_s = 3.0) {
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = duration_s;
  return c;
}

TEST(ClosedLoopRunner, SameSeedGivesBitIdenticalSeries) {
  RunOptions opt;
  opt.record_series = true;
  auto a = run_closed_loop(short_config(), opt);
  auto b = run_closed_loop(short_config(), opt);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->series.size(), b->series.size());
  EXPECT_EQ(series_csv(a->series), series_csv(b->series));
  EXPECT_EQ(a->summary.los_drift_total_deg, b->summary.los_drift_total_deg);
}

TEST(ClosedLoopRunner, DifferentSeedsGiveDifferentNoise) {
  sim::SimConfig c = short_config();
  auto a = run_closed_loop(c);
  c.scenario.seed = 2;
  auto b = run_closed_loop(c);
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->summary.bias_error_rms_y_deg_h, b->summary.bias_error_rms_y_deg_h);
}

TEST(ClosedLoopRunner, SeriesIsDecimatedAsConfigured) {
  sim::SimConfig c = short_config(1.0);
  c.scenario.output_decimation = 100;  // 2 kHz / 100 = 20 records per second
  RunOptions opt;
  opt.record_series = true;
  auto r = run_closed_loop(c, opt);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->series.size(), 21U);
  EXPECT_DOUBLE_EQ(r->series.back().t_s, 1.0);
}

TEST(ClosedLoopRunner, InvalidConfigIsRefusedBeforeRunning) {
  sim::SimConfig c = short_config();
  c.scenario.estimator_rate_hz = 300.0;  // 2000 is not a multiple of 300
  auto r = run_closed_loop(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("estimator_rate_hz"), std::string::npos) << r.error();
}

TEST(ClosedLoopRunner, DivergingSimulationStopsWithTheTimeItHappened) {
  sim::SimConfig c = short_config();
  // Every key in its range, but the damping over the elevation's inertia, 1e4 / 0.18 /s, times
  // the 0.5 ms step is 28: far outside RK4's stability region, the state grows until it
  // overflows. (An initial rate of 1e200 rad/s, once used here, is refused as a config now.)
  c.plant.b_a_N_m_s_rad = 1e4;
  c.plant.b_e_N_m_s_rad = 1e4;
  auto r = run_closed_loop(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("diverged at t = "), std::string::npos) << r.error();
}

TEST(ClosedLoopRunner, BandwidthOfTheDesignIsTheMinus3dBPoint) {
  // |T(jw)|^2 evaluated directly at the returned frequency is one half.
  for (double xi : {0.5, 0.8, 1.0}) {
    const double wn = 100.0;
    const double f = closed_loop_bandwidth_hz(wn, xi);
    const double w = f / wn;
    const double mag2 =
        (1.0 + 4.0 * xi * xi * w * w) / ((1.0 - w * w) * (1.0 - w * w) + 4.0 * xi * xi * w * w);
    EXPECT_NEAR(mag2, 0.5, 1e-12) << xi;
  }
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
