// The closed-loop acceptance figures of the paper scenario (issue: results to reach) on a
// reduced, fixed set of seeds, through the same runner gimbal-sim uses. docs/results.md has
// the 50-seed figures.
//
// Under the sanitizer preset (GIMBAL_TEST_REDUCED=1, code about ten times slower) the runs
// are 2 seeds of 30 s: too short for figures defined over 120 s (the bias RMS over the last
// 60 s would include the convergence), so those tests skip there, saying so, and
// ShortRunFilterBeatsTheRawLoop checks what a short run can show. The release run checks
// every figure.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gimbal/closed_loop/monte_carlo.hpp"

namespace gimbal::sim::closed_loop {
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

// The runs, made once per process on first use (a skipped test makes none; ctest runs each
// test in its own process).
struct Runs {
  std::vector<RunSummary> off;
  std::vector<RunSummary> on;
};
const Runs& runs() {
  static const Runs r = [] {
    const double d = reduced() ? 30.0 : 120.0;
    return Runs{run(false, d), run(true, d)};
  }();
  return r;
}

class PaperScenario : public ::testing::Test {
 protected:
  const std::vector<RunSummary>* off_ = nullptr;
  const std::vector<RunSummary>* on_ = nullptr;
  void load() {
    off_ = &runs().off;
    on_ = &runs().on;
  }
};

#define SKIP_IF_REDUCED()                                                                   \
  if (reduced()) {                                                                          \
    GTEST_SKIP() << "figure defined over 120 s; checked by the release run, not the short " \
                    "sanitizer run";                                                        \
  }

TEST_F(PaperScenario, ShortRunFilterBeatsTheRawLoop) {
  load();
  ASSERT_EQ(off_->size(), on_->size());
  ASSERT_FALSE(on_->empty());
  for (std::size_t i = 0; i < on_->size(); ++i) {
    EXPECT_LT(5.0 * (*on_)[i].los_drift_total_deg, (*off_)[i].los_drift_total_deg);
    EXPECT_LT((*on_)[i].bias_convergence_y_s, 10.0);
    EXPECT_LT((*on_)[i].bias_convergence_z_s, 10.0);
  }
}

TEST_F(PaperScenario, WithoutTheFilterTheSightDrifts2p5To4p5DegIn120s) {
  SKIP_IF_REDUCED();
  load();
  ASSERT_FALSE(off_->empty());
  const SummaryStats st = summarize(*off_);
  EXPECT_GE(st.median.los_drift_az_deg, 2.5);
  EXPECT_LE(st.median.los_drift_az_deg, 4.5);
  EXPECT_GE(st.median.los_drift_el_deg, 2.5);
  EXPECT_LE(st.median.los_drift_el_deg, 4.5);
}

TEST_F(PaperScenario, WithTheFilterTheDriftIsNegligible) {
  SKIP_IF_REDUCED();
  load();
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
  SKIP_IF_REDUCED();
  load();
  ASSERT_FALSE(on_->empty());
  const SummaryStats st = summarize(*on_);
  EXPECT_LE(st.median.bias_error_rms_y_deg_h, 10.0);
  EXPECT_LE(st.median.bias_error_rms_z_deg_h, 12.0);
}

TEST_F(PaperScenario, BiasEstimatesComeWithin10DegPerHourInUnder10s) {
  SKIP_IF_REDUCED();
  load();
  ASSERT_FALSE(on_->empty());
  const SummaryStats st = summarize(*on_);
  EXPECT_LT(st.median.bias_convergence_y_s, 10.0);
  EXPECT_LT(st.median.bias_convergence_z_s, 10.0);
}

TEST_F(PaperScenario, JitterIsReportedAndTheLoopIsolatesTheBaseTones) {
  SKIP_IF_REDUCED();
  load();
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
}  // namespace gimbal::sim::closed_loop
