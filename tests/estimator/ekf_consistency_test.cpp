// Filter consistency over Monte Carlo runs: NEES (6 dof) and NIS (3 dof) inside their
// chi-square bounds, and bias convergence with the paper's sensor figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "ekf_truth_sim.hpp"

namespace gimbal::est {
namespace {

// Wilson-Hilferty approximation of the chi-square quantile (k dof, standard normal z).
double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

struct McFigures {
  std::vector<double> nees_mean;  // per checkpoint, averaged over runs
  std::vector<double> nis_mean;
  std::vector<std::vector<double>> bias_err_y_deg_h;  // [checkpoint][run]
  std::vector<std::vector<double>> bias_err_z_deg_h;
  int rejected = 0;  // updates gated out (NIS above the gate)
};

McFigures run_monte_carlo(int runs, double duration_s, double theta_m_rad) {
  EkfConfig c;  // the paper's figures, earth rate on
  const double dt = 1.0 / c.rate_hz;
  const int steps = static_cast<int>(duration_s * c.rate_hz);
  const int checkpoint_every = 100;  // 0.5 s
  const auto checkpoints = static_cast<std::size_t>(steps / checkpoint_every);
  McFigures f;
  f.nees_mean.assign(checkpoints, 0.0);
  f.nis_mean.assign(checkpoints, 0.0);
  f.bias_err_y_deg_h.assign(checkpoints, {});
  f.bias_err_z_deg_h.assign(checkpoints, {});
  std::mt19937_64 prior_rng(99);
  std::normal_distribution<double> n01;
  for (int run = 0; run < runs; ++run) {
    Vec3 b0;
    for (int k = 0; k < 3; ++k) {
      b0(k) = c.bias_prior_rad_s(k) * n01(prior_rng);
    }
    testing::EkfTruthSim sim(c, 1000 + static_cast<std::uint64_t>(run), {0.2, -0.3, theta_m_rad},
                             Vec3(0.02, -0.015, 0.01), b0);
    AttitudeBiasEkf ekf;
    EXPECT_EQ(ekf.configure(c), EkfStatus::kOk);
    // Start exactly at the prior: attitude error drawn from the attitude prior.
    EXPECT_EQ(ekf.initialize(sim.measure()), EkfStatus::kOk);
    std::size_t cp = 0;
    double last_nis = 0.0;
    for (int k = 1; k <= steps; ++k) {
      EXPECT_EQ(ekf.propagate(sim.step(dt)), EkfStatus::kOk);
      if (k % 2 == 0) {  // INS at 100 Hz
        const UpdateResult r = ekf.update(sim.measure());
        f.rejected += r.accepted ? 0 : 1;
        last_nis = r.nis;
      }
      if (k % checkpoint_every == 0 && cp < checkpoints) {
        const Vec6 dx = sim.error_of(ekf);
        f.nees_mean[cp] += dx.dot(ekf.covariance().ldlt().solve(dx)) / runs;
        f.nis_mean[cp] += last_nis / runs;
        f.bias_err_y_deg_h[cp].push_back(std::abs(dx(4)) / units::kDegPerHour);
        f.bias_err_z_deg_h[cp].push_back(std::abs(dx(5)) / units::kDegPerHour);
        ++cp;
      }
    }
  }
  return f;
}

double fraction_inside(const std::vector<double>& v, double lo, double hi, std::size_t from) {
  std::size_t inside = 0;
  for (std::size_t i = from; i < v.size(); ++i) {
    inside += (v[i] >= lo && v[i] <= hi) ? 1U : 0U;
  }
  return static_cast<double>(inside) / static_cast<double>(v.size() - from);
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

class EkfConsistency : public ::testing::Test {
 protected:
  static constexpr int kRuns = 40;
  static void SetUpTestSuite() { figures_ = new McFigures(run_monte_carlo(kRuns, 60.0, 0.5236)); }
  static void TearDownTestSuite() { delete figures_; }
  static McFigures* figures_;
};
McFigures* EkfConsistency::figures_ = nullptr;

TEST_F(EkfConsistency, NeesStaysInsideItsChiSquareBoundsOver40Runs) {
  const double lo = chi2_quantile(6.0 * kRuns, -1.96) / kRuns;
  const double hi = chi2_quantile(6.0 * kRuns, 1.96) / kRuns;
  const auto& v = figures_->nees_mean;
  EXPECT_GE(fraction_inside(v, lo, hi, 0), 0.85) << "95% bounds [" << lo << ", " << hi << "]";
  double mean = 0.0;
  for (double x : v) {
    mean += x / static_cast<double>(v.size());
  }
  EXPECT_GT(mean, 5.4);
  EXPECT_LT(mean, 6.6);
}

TEST_F(EkfConsistency, GateRejectsAlmostNoConsistentMeasurement) {
  // 40 runs x 6000 updates; P(chi2(3) > 30) = 1.4e-6, so about 0.3 rejections are expected.
  EXPECT_LE(figures_->rejected, 3);
}

TEST_F(EkfConsistency, NisStaysInsideItsChiSquareBoundsOver40Runs) {
  const double lo = chi2_quantile(3.0 * kRuns, -1.96) / kRuns;
  const double hi = chi2_quantile(3.0 * kRuns, 1.96) / kRuns;
  EXPECT_GE(fraction_inside(figures_->nis_mean, lo, hi, 0), 0.85) << "[" << lo << ", " << hi << "]";
}

TEST_F(EkfConsistency, BiasEstimatesConvergeWithin10DegPerHourIn10s) {
  const std::size_t at_10s = 10 * 2 - 1;  // checkpoints every 0.5 s
  EXPECT_LT(median(figures_->bias_err_y_deg_h[at_10s]), 10.0);
  EXPECT_LT(median(figures_->bias_err_z_deg_h[at_10s]), 10.0);
}

}  // namespace
}  // namespace gimbal::est
