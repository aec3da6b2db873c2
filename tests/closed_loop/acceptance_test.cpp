// The closed-loop acceptance figures of the paper scenario (issue: results to reach) on a
// reduced, fixed set of seeds, through the same runner gimbal-sim uses. docs/results.md has
// the 50-seed figures. Under the sanitizer preset (GIMBAL_TEST_REDUCED=1) fewer, shorter runs.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gimbal/closed_loop/monte_carlo.hpp"

namespace gimbal::loop {
namespace {

bool reduced() { return std::getenv("GIMBAL_TEST_REDUCED") != nullptr; }

std::vector<std::uint64_t> seeds() {
  return reduced() ? std::vector<std::uint64_t>{1, 2}
                   : std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8};
}

std::vector<RunSummary> run(bool bias_estimation, double duration_s) {
  sim::SimConfig c = sim::default_config();
  c.scenario.bias_estimation = bias_estimation;
  c.scenario.duration_s = duration_s;
  auto r = run_monte_carlo(c, seeds(), {2, {}});
  EXPECT_TRUE(r.has_value()) << r.error();
  return r.value_or(std::vector<RunSummary>{});
}

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const double d = reduced() ? 30.0 : 120.0;
    off_ = new std::vector<RunSummary>(run(false, d));
    on_ = new std::vector<RunSummary>(run(true, d));
  }
  static void TearDownTestSuite() {
    delete off_;
    delete on_;
  }
  static std::vector<RunSummary>* off_;
  static std::vector<RunSummary>* on_;
};
std::vector<RunSummary>* PaperScenario::off_ = nullptr;
std::vector<RunSummary>* PaperScenario::on_ = nullptr;

TEST_F(PaperScenario, WithoutTheFilterTheSightDrifts2p5To4p5DegIn120s) {
  ASSERT_FALSE(off_->empty());
  const SummaryStats st = summarize(*off_);
  const double scale = reduced() ? 30.0 / 120.0 : 1.0;  // the drift is a ramp
  EXPECT_GE(st.median.los_drift_az_deg, 2.5 * scale);
  EXPECT_LE(st.median.los_drift_az_deg, 4.5 * scale);
  EXPECT_GE(st.median.los_drift_el_deg, 2.5 * scale);
  EXPECT_LE(st.median.los_drift_el_deg, 4.5 * scale);
}

TEST_F(PaperScenario, WithTheFilterTheDriftIsNegligible) {
  ASSERT_FALSE(on_->empty());
  const SummaryStats st = summarize(*on_);
  EXPECT_LE(st.median.los_drift_total_deg, 0.1);
  double worst = 0.0;
  for (const RunSummary& r : *on_) {
    worst = std::max(worst, r.los_drift_total_deg);
  }
  EXPECT_LE(worst, 0.25);
}

TEST_F(PaperScenario, BiasErrorRmsMeetsTheFigures) {
  ASSERT_FALSE(on_->empty());
  const SummaryStats st = summarize(*on_);
  EXPECT_LE(st.median.bias_error_rms_y_deg_h, 10.0);
  EXPECT_LE(st.median.bias_error_rms_z_deg_h, 12.0);
}

TEST_F(PaperScenario, BiasEstimatesComeWithin10DegPerHourInUnder10s) {
  ASSERT_FALSE(on_->empty());
  const SummaryStats st = summarize(*on_);
  EXPECT_LT(st.median.bias_convergence_y_s, 10.0);
  EXPECT_LT(st.median.bias_convergence_z_s, 10.0);
}

TEST_F(PaperScenario, JitterIsReportedAndTheLoopIsolatesTheBaseTones) {
  ASSERT_FALSE(on_->empty());
  const RunSummary& r = on_->front();
  EXPECT_GT(r.los_jitter_rms_urad, 0.0);
  // The 60 rad/s turret oscillation (0.1 deg = 1745 urad at the base) must be attenuated.
  const double base = std::hypot(r.base_tone_az_urad[0], r.base_tone_el_urad[0]);
  const double los = std::hypot(r.jitter_tone_az_urad[0], r.jitter_tone_el_urad[0]);
  EXPECT_GT(base, 1000.0);
  EXPECT_LT(los, 0.01 * base);
}

}  // namespace
}  // namespace gimbal::loop
