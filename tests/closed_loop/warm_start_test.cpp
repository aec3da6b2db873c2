// The bias warm start in closed loop (issue 16, deliverable 4; est::warm_start_prior and the
// prior check of fw::FusionEstimator; docs/estimator.md, "Warm start"): a run of seed 1 saves its
// converged bias estimate after 120 s; the next run starts from it ten minutes later at the same
// DTG temperature, with the same DTG (the fixed bias of the config; the in-run part is each
// seed's). Against a cold start of the same seed. The DTG is one whose fixed bias dominates (in-
// run instability 3 deg/h, the filter told so), the case a warm start is for.
//
// Converged, here: the bias error within 10 deg/h and the filter's own sigma below 10 deg/h on
// the axis. RunSummary::bias_convergence_*_s (the first time within 10 deg/h) is also reported
// and asserted for the right prior, but it is no convergence time of a cold start: the estimate
// sweeps through the band by chance while its sigma is still 90 deg/h.
#include "gimbal/estimator/warm_start.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {
namespace {

using est::units::kDegPerHour;

constexpr double kBand_deg_h = 10.0;

sim::SimConfig stable_dtg() {
  sim::SimConfig c = sim::default_config();
  c.sensors.dtg.bias_instability_rad_s = 3.0 * kDegPerHour;
  c.estimator.bias_instability_rad_s = est::Vec3(1.0, 3.0, 3.0) * kDegPerHour;
  return c;
}

/// The sanitizer build runs two seeds (GIMBAL_TEST_REDUCED), the others five.
std::vector<std::uint64_t> warm_start_seeds() {
  if (std::getenv("GIMBAL_TEST_REDUCED") != nullptr) {
    return {2, 3};
  }
  return {2, 3, 4, 5, 6};
}

struct Started {
  RunSummary summary;
  double drift_10s_deg = 0.0;
  std::array<double, 2> converged_s = {-1.0, -1.0};  ///< y, z; -1: never
};

Started run_from(std::uint64_t seed, const std::optional<est::BiasPrior>& prior) {
  sim::SimConfig c = stable_dtg();
  c.scenario.seed = seed;
  c.scenario.duration_s = 30.0;
  RunOptions o;
  o.record_series = true;
  o.warm_prior = prior;
  auto r = run_closed_loop(c, o);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error());
  Started s;
  if (!r) {
    return s;
  }
  s.summary = r->summary;
  for (const SeriesRecord& rec : r->series) {
    if (rec.t_s <= 10.0) {
      s.drift_10s_deg = rec.drift_total_deg;
    }
    const std::array<double, 2> err = {rec.bias_est_y_deg_h - rec.bias_true_y_deg_h,
                                       rec.bias_est_z_deg_h - rec.bias_true_z_deg_h};
    const std::array<double, 2> sigma = {rec.bias_sigma_y_deg_h, rec.bias_sigma_z_deg_h};
    for (std::size_t i = 0; i < 2; ++i) {
      if (s.converged_s[i] < 0.0 && std::abs(err[i]) < kBand_deg_h && sigma[i] < kBand_deg_h) {
        s.converged_s[i] = rec.t_s;
      }
    }
  }
  return s;
}

/// What the first run saves (as the firmware does): its last bias estimate and sigmas, at
/// Unix time 0 and 25 degC.
est::SavedBias saved_after_120s_of_seed_1() {
  sim::SimConfig c = stable_dtg();
  c.scenario.seed = 1;
  c.scenario.duration_s = 120.0;
  RunOptions o;
  o.record_series = true;
  auto r = run_closed_loop(c, o);
  EXPECT_TRUE(r.has_value());
  est::SavedBias s;
  if (!r || r->series.empty()) {
    return s;
  }
  const SeriesRecord& last = r->series.back();
  s.bias_rad_s =
      est::Vec3(last.bias_est_x_deg_h, last.bias_est_y_deg_h, last.bias_est_z_deg_h) * kDegPerHour;
  s.sigma_rad_s = est::Vec3(c.estimator.bias_prior_rad_s.x() / kDegPerHour, last.bias_sigma_y_deg_h,
                            last.bias_sigma_z_deg_h) *
                  kDegPerHour;
  s.time_s = 0.0;
  s.temperature_c = 25.0;
  return s;
}

const est::SavedBias& saved() {
  static const est::SavedBias s = saved_after_120s_of_seed_1();
  return s;
}

void print(const char* what, std::uint64_t seed, const Started& cold, const Started& warm) {
  std::printf(
      "%s, seed %llu: converged cold y %.2f z %.2f s, warm y %.2f z %.2f s; first within 10 "
      "deg/h cold y %.2f z %.2f s, warm y %.2f z %.2f s; 10-s drift cold %.4f, warm %.4f deg; "
      "30-s drift cold %.4f, warm %.4f deg; prior rejected %llu\n",
      what, static_cast<unsigned long long>(seed), cold.converged_s[0], cold.converged_s[1],
      warm.converged_s[0], warm.converged_s[1], cold.summary.bias_convergence_y_s,
      cold.summary.bias_convergence_z_s, warm.summary.bias_convergence_y_s,
      warm.summary.bias_convergence_z_s, cold.drift_10s_deg, warm.drift_10s_deg,
      cold.summary.los_drift_total_deg, warm.summary.los_drift_total_deg,
      static_cast<unsigned long long>(warm.summary.warm_prior_rejected));
}

/// Both runs converged on both DTG axes, the warm one by `factor` times the cold one's time.
void expect_converged_by(const Started& warm, const Started& cold, double factor,
                         std::uint64_t seed) {
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_GE(cold.converged_s[i], 0.0) << "seed " << seed << " axis " << i;
    ASSERT_GE(warm.converged_s[i], 0.0) << "seed " << seed << " axis " << i;
    EXPECT_LE(warm.converged_s[i], factor * cold.converged_s[i])
        << "seed " << seed << " axis " << i;
  }
}

TEST(WarmStart, ConvergesThreeTimesFasterAndHalvesTheFirstTenSecondsDrift) {
  const est::BiasPrior prior = est::warm_start_prior(saved(), 600.0, 25.0, stable_dtg().estimator);
  ASSERT_FALSE(prior.warm[0]);  // x: the INS side, never warm
  ASSERT_TRUE(prior.warm[1] && prior.warm[2]);
  std::printf("prior sigma y %.2f z %.2f deg/h\n", prior.sigma_rad_s.y() / kDegPerHour,
              prior.sigma_rad_s.z() / kDegPerHour);
  for (const std::uint64_t seed : warm_start_seeds()) {
    const Started cold = run_from(seed, std::nullopt);
    const Started warm = run_from(seed, prior);
    print("right prior", seed, cold, warm);
    EXPECT_EQ(warm.summary.warm_prior_rejected, 0U) << "seed " << seed;
    expect_converged_by(warm, cold, 1.0 / 3.0, seed);
    EXPECT_LE(3.0 * warm.summary.bias_convergence_y_s, cold.summary.bias_convergence_y_s);
    EXPECT_LE(3.0 * warm.summary.bias_convergence_z_s, cold.summary.bias_convergence_z_s);
    EXPECT_LE(std::abs(warm.drift_10s_deg), 0.5 * std::abs(cold.drift_10s_deg)) << "seed " << seed;
  }
}

// The DTG changed since the save: the saved bias is 100 deg/h off on both DTG axes. The prior
// check rejects it and the filter starts again cold from there.
TEST(WarmStart, AWrongSavedBiasIsRejectedAndConvergesWithinTwiceTheColdTime) {
  est::SavedBias wrong = saved();
  wrong.bias_rad_s.y() += 100.0 * kDegPerHour;
  wrong.bias_rad_s.z() -= 100.0 * kDegPerHour;
  const est::BiasPrior prior = est::warm_start_prior(wrong, 600.0, 25.0, stable_dtg().estimator);
  ASSERT_TRUE(prior.warm[1] && prior.warm[2]);
  for (const std::uint64_t seed : warm_start_seeds()) {
    const Started cold = run_from(seed, std::nullopt);
    const Started warm = run_from(seed, prior);
    print("wrong prior", seed, cold, warm);
    EXPECT_EQ(warm.summary.warm_prior_rejected, 1U) << "seed " << seed;
    expect_converged_by(warm, cold, 2.0, seed);
  }
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
