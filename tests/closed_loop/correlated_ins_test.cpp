// The estimator with a correlated INS (issue 17, deliverable 2; docs/estimator.md, "A correlated
// INS"): the INS's Euler-angle errors first-order Gauss-Markov at the paper's RMS, and the
// filter with or without the three INS-error states (ins_error_model).
//
// Figures over an ensemble of seeds at given times: the RMS over the seeds of the DTG bias
// error, against the bound sqrt(mean P_bb) of the filter told the simulator's true INS model
// (the full augmented filter: with its model right, its covariance is the error covariance of
// the optimal filter), and the median sight-line drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <thread>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {
namespace {

/// Figures of one ensemble at one time.
struct EnsembleAt {
  double t_s = 0.0;
  double rms_y_deg_h = 0.0;  ///< RMS over the seeds of b_hat - b_true
  double rms_z_deg_h = 0.0;
  double sigma_y_deg_h = 0.0;  ///< sqrt(mean over the seeds of the filter's P_bb)
  double sigma_z_deg_h = 0.0;
  double median_drift_deg = 0.0;
  /// Mean over the seeds and over the records in [t/2, t] of err^2 / P, both axes (1 if the
  /// filter's covariance is its error's).
  double normalised_error = 0.0;
};

/// The paper's scenario with a 100 Hz INS whose Euler errors are Gauss-Markov with tau_s, and
/// the filter's INS model (white: the paper's six states; Gauss-Markov: told tau_filter_s).
sim::SimConfig correlated(double duration_s, double tau_s, est::InsErrorModel model,
                          double tau_filter_s, double sigma_factor = 1.0) {
  sim::SimConfig c = sim::default_config();
  c.scenario.duration_s = duration_s;
  c.scenario.output_decimation = 400;
  c.sensors.ins.rate_hz = 100.0;
  // tau_s 0: white INS errors.
  c.sensors.ins.euler_error_model =
      tau_s > 0.0 ? InsEulerErrorModel::kGaussMarkov : InsEulerErrorModel::kWhite;
  c.sensors.ins.euler_tau_s = tau_s > 0.0 ? tau_s : 60.0;
  c.estimator.ins_error_model = model;
  c.estimator.ins_error_tau_s = est::Vec3::Constant(tau_filter_s);
  c.estimator.ins_euler_sigma_rad = sigma_factor * c.sensors.ins.euler_sigma_rad;
  sim::apply_derived(c);
  return c;
}

/// Seeds first_seed .. first_seed + seeds - 1, on two threads.
std::vector<EnsembleAt> run_ensemble(const sim::SimConfig& base, int seeds,
                                     std::span<const double> times_s,
                                     std::uint64_t first_seed = 1) {
  std::vector<std::vector<SeriesRecord>> series(static_cast<std::size_t>(seeds));
  std::vector<double> ends(static_cast<std::size_t>(seeds), 0.0);
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < seeds; i = next++) {
      sim::SimConfig c = base;
      c.scenario.seed = static_cast<std::uint64_t>(i) + first_seed;
      RunOptions o;
      o.record_series = true;
      auto r = run_closed_loop(c, o);
      if (r) {
        series[static_cast<std::size_t>(i)] = std::move(r->series);
      }
    }
  };
  std::thread a(worker);
  std::thread b(worker);
  a.join();
  b.join();
  std::vector<EnsembleAt> out;
  for (const double t : times_s) {
    EnsembleAt e;
    e.t_s = t;
    std::vector<double> drifts;
    double sq_y = 0.0, sq_z = 0.0, p_y = 0.0, p_z = 0.0, norm = 0.0;
    std::size_t n_norm = 0;
    for (const auto& s : series) {
      if (s.empty() || s.back().t_s + 1e-6 < t) {
        ADD_FAILURE() << "a run ended before " << t << " s";
        return out;
      }
      const auto at = std::lower_bound(s.begin(), s.end(), t - 1e-6,
                                       [](const SeriesRecord& r, double v) { return r.t_s < v; });
      sq_y += std::pow(at->bias_est_y_deg_h - at->bias_true_y_deg_h, 2);
      sq_z += std::pow(at->bias_est_z_deg_h - at->bias_true_z_deg_h, 2);
      p_y += std::pow(at->bias_sigma_y_deg_h, 2);
      p_z += std::pow(at->bias_sigma_z_deg_h, 2);
      drifts.push_back(at->drift_total_deg);
      for (const SeriesRecord& r : s) {
        if (r.t_s >= 0.5 * t && r.t_s <= t) {
          norm += std::pow(r.bias_est_y_deg_h - r.bias_true_y_deg_h, 2) /
                      std::pow(r.bias_sigma_y_deg_h, 2) +
                  std::pow(r.bias_est_z_deg_h - r.bias_true_z_deg_h, 2) /
                      std::pow(r.bias_sigma_z_deg_h, 2);
          n_norm += 2;
        }
      }
    }
    const double n = static_cast<double>(series.size());
    e.rms_y_deg_h = std::sqrt(sq_y / n);
    e.rms_z_deg_h = std::sqrt(sq_z / n);
    e.sigma_y_deg_h = std::sqrt(p_y / n);
    e.sigma_z_deg_h = std::sqrt(p_z / n);
    std::sort(drifts.begin(), drifts.end());
    e.median_drift_deg = drifts[drifts.size() / 2];
    e.normalised_error = norm / static_cast<double>(std::max<std::size_t>(n_norm, 1));
    out.push_back(e);
  }
  return out;
}

void print(const char* what, const std::vector<EnsembleAt>& e) {
  for (const EnsembleAt& x : e) {
    std::printf(
        "%s at %.0f s: bias error RMS y / z %.2f / %.2f deg/h, filter sigma %.2f / %.2f deg/h, "
        "median drift %.4f deg, err^2/P %.2f\n",
        what, x.t_s, x.rms_y_deg_h, x.rms_z_deg_h, x.sigma_y_deg_h, x.sigma_z_deg_h,
        x.median_drift_deg, x.normalised_error);
  }
}

// With 30-s INS errors the paper's six-state filter takes the INS's slow error for attitude and
// for bias; the filter with the INS-error states, told the true model, is consistent (its
// covariance is its error's) and its bias error is lower. Eight seeds at 120 s.
TEST(CorrelatedIns, TheInsErrorStatesAreConsistentAndBeatThePapersFilter) {
  if (std::getenv("GIMBAL_TEST_REDUCED") != nullptr) {
    GTEST_SKIP() << "sixteen 120-s runs";
  }
  constexpr int kSeeds = 8;
  const double times[] = {120.0};
  const auto paper =
      run_ensemble(correlated(120.0, 30.0, est::InsErrorModel::kWhite, 30.0), kSeeds, times);
  const auto augmented =
      run_ensemble(correlated(120.0, 30.0, est::InsErrorModel::kGaussMarkov, 30.0), kSeeds, times);
  print("six states", paper);
  print("nine states", augmented);
  ASSERT_EQ(paper.size(), 1U);
  ASSERT_EQ(augmented.size(), 1U);
  // Consistent: 2 x 8 seeds x about 300 records (5 Hz over 60 s) of err^2/P average 1; 0.5..2
  // allows their correlation over time.
  EXPECT_GT(augmented[0].normalised_error, 0.5);
  EXPECT_LT(augmented[0].normalised_error, 2.0);
  // The paper's filter is not: it believes the INS's error white.
  EXPECT_GT(paper[0].normalised_error, 2.0);
  EXPECT_LT(augmented[0].rms_y_deg_h, paper[0].rms_y_deg_h);
  EXPECT_LT(augmented[0].rms_z_deg_h, 0.7 * paper[0].rms_z_deg_h);
}

// The campaign of docs/estimator.md ("A correlated INS"), 50 seeds: GM 30 and 300 s with the six-
// and the nine-state filter (told the true model: the bound) to 600 s, figures at 120 and 600 s;
// then the nine-state one told a time constant or a sigma 3x wrong, to 120 s. DISABLED for its
// length (about 8 min on 2 cores); run it with
// --gtest_also_run_disabled_tests --gtest_filter='CorrelatedIns.DISABLED_Campaign'.
TEST(CorrelatedIns, DISABLED_Campaign) {
  constexpr int kSeeds = 50;
  const double times[] = {120.0, 600.0};
  const double short_times[] = {120.0};
  using est::InsErrorModel;
  for (const double tau_s : {30.0, 300.0}) {
    char name[96];
    const auto bound =
        run_ensemble(correlated(600.0, tau_s, InsErrorModel::kGaussMarkov, tau_s), kSeeds, times);
    std::snprintf(name, sizeof name, "GM %.0f s, nine states, the true model", tau_s);
    print(name, bound);
    std::snprintf(name, sizeof name, "GM %.0f s, six states", tau_s);
    print(name,
          run_ensemble(correlated(600.0, tau_s, InsErrorModel::kWhite, tau_s), kSeeds, times));
    for (const double f : {1.0 / 3.0, 3.0}) {
      std::snprintf(name, sizeof name, "GM %.0f s, nine states told tau %.0f s", tau_s, f * tau_s);
      print(name, run_ensemble(correlated(120.0, tau_s, InsErrorModel::kGaussMarkov, f * tau_s),
                               kSeeds, short_times));
      std::snprintf(name, sizeof name, "GM %.0f s, nine states told sigma x%.2f", tau_s, f);
      print(name, run_ensemble(correlated(120.0, tau_s, InsErrorModel::kGaussMarkov, tau_s, f),
                               kSeeds, short_times));
    }
    // Issue 17's figure, within 15 % of the bound at each time. On 50 seeds one cell (GM 300 s
    // at 600 s, y) fails it by sampling spread, +17 %; DISABLED_TheSlowCaseOn200Seeds shows it.
    // And consistent over the seeds and the run's second half.
    for (std::size_t i = 0; i < bound.size(); ++i) {
      EXPECT_LT(bound[i].rms_y_deg_h, 1.15 * bound[i].sigma_y_deg_h) << tau_s << " s, " << i;
      EXPECT_LT(bound[i].rms_z_deg_h, 1.15 * bound[i].sigma_z_deg_h) << tau_s << " s, " << i;
      EXPECT_GT(bound[i].normalised_error, 0.8) << tau_s << " s, " << i;
      EXPECT_LT(bound[i].normalised_error, 1.25) << tau_s << " s, " << i;
    }
  }
}

// The campaign's one cell above the 15 % (GM 300 s at 600 s, y: 11.06 against 9.47 deg/h) on
// 200 other seeds (51-250), where an RMS's sampling spread is 5 % instead of 10 %. DISABLED
// (about 5 min on 2 cores); run it with --gtest_also_run_disabled_tests
// --gtest_filter='CorrelatedIns.DISABLED_TheSlowCaseOn200Seeds'.
TEST(CorrelatedIns, DISABLED_TheSlowCaseOn200Seeds) {
  const double times[] = {120.0, 600.0};
  const auto e = run_ensemble(correlated(600.0, 300.0, est::InsErrorModel::kGaussMarkov, 300.0),
                              200, times, 51);
  print("GM 300 s, nine states, the true model, seeds 51-250", e);
  ASSERT_EQ(e.size(), 2U);
  for (const EnsembleAt& x : e) {
    EXPECT_LT(x.rms_y_deg_h, 1.15 * x.sigma_y_deg_h) << x.t_s;
    EXPECT_LT(x.rms_z_deg_h, 1.15 * x.sigma_z_deg_h) << x.t_s;
  }
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
