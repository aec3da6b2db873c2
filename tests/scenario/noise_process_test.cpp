// Statistics of the sensor error processes: Gauss-Markov variance and correlation, and the
// angle random walk of the white rate noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/random.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"
#include "gimbal/scenario/sensors/gauss_markov.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"

namespace gimbal::sim {
namespace {

// One long chain: sigma = 2, tau = 1 s, dt = tau / 10.
struct Chain {
  static constexpr double kSigma = 2.0;
  static constexpr double kTau = 1.0;
  static constexpr double kDt = 0.1;
  static constexpr int kN = 2000000;
  std::vector<double> x;
  Chain() {
    Rng rng(11, 1);
    GaussMarkov gm(kSigma, kTau, kDt);
    gm.start(rng);
    x.reserve(kN);
    for (int i = 0; i < kN; ++i) {
      x.push_back(gm.value());
      static_cast<void>(gm.step(rng));
    }
  }
};

const Chain& chain() {
  static const Chain c;
  return c;
}

TEST(GaussMarkov, StationaryVarianceIsSigmaSquared) {
  const auto& x = chain().x;
  double s2 = 0.0;
  for (const double v : x) {
    s2 += v * v;
  }
  const double var = s2 / static_cast<double>(x.size());
  // Var of the estimator for AR(1): 2 sigma^4 (1 + phi^2) / (1 - phi^2) / N.
  const double phi = std::exp(-Chain::kDt / Chain::kTau);
  const double rel_sd =
      std::sqrt(2.0 * (1.0 + phi * phi) / (1.0 - phi * phi) / static_cast<double>(x.size()));
  EXPECT_NEAR(var / (Chain::kSigma * Chain::kSigma), 1.0, 5.0 * rel_sd);
}

TEST(GaussMarkov, AutocorrelationAtLagTauIsOneOverE) {
  const auto& x = chain().x;
  const int lag = static_cast<int>(std::lround(Chain::kTau / Chain::kDt));
  double s0 = 0.0;
  double sl = 0.0;
  const std::size_t n = x.size() - static_cast<std::size_t>(lag);
  for (std::size_t i = 0; i < n; ++i) {
    s0 += x[i] * x[i];
    sl += x[i] * x[i + static_cast<std::size_t>(lag)];
  }
  // Bartlett's variance of a lag-k sample autocorrelation of AR(1):
  // [(1 + phi^2)(1 - phi^2k) / (1 - phi^2) - 2 k phi^2k] / N.
  const double phi = std::exp(-Chain::kDt / Chain::kTau);
  const double p2k = std::pow(phi, 2.0 * lag);
  const double var = ((1.0 + phi * phi) * (1.0 - p2k) / (1.0 - phi * phi) - 2.0 * lag * p2k) /
                     static_cast<double>(n);
  EXPECT_NEAR(sl / s0, std::exp(-1.0), 5.0 * std::sqrt(var));
}

TEST(GaussMarkov, StartsStationaryAndKeepsItsVarianceForAnyStep) {
  // Many independent processes, with a step twice the time constant (where an Euler
  // discretisation would be far off): variance sigma^2 at the start and after each step.
  constexpr int kM = 100000;
  constexpr double kSigma = 0.5;
  Rng rng(3, 3);
  std::vector<GaussMarkov> procs(kM, GaussMarkov(kSigma, 1.0, 2.0));
  for (auto& p : procs) {
    p.start(rng);
  }
  for (int step = 0; step < 3; ++step) {
    double s2 = 0.0;
    for (auto& p : procs) {
      s2 += p.value() * p.value();
      static_cast<void>(p.step(rng));
    }
    EXPECT_NEAR(s2 / kM / (kSigma * kSigma), 1.0, 5.0 * std::sqrt(2.0 / kM)) << "step " << step;
  }
}

// Variance of the rate integrated over windows of length T, from one long record.
double integrated_variance(const std::vector<double>& rate, double dt, int samples_per_window) {
  const int windows = static_cast<int>(rate.size()) / samples_per_window;
  double s2 = 0.0;
  for (int w = 0; w < windows; ++w) {
    double angle = 0.0;
    for (int k = 0; k < samples_per_window; ++k) {
      angle += rate[static_cast<std::size_t>(w * samples_per_window + k)] * dt;
    }
    s2 += angle * angle;
  }
  return s2 / windows;
}

TEST(DtgModel, AngleRandomWalkGivesAngleVarianceArwSquaredTimesT) {
  DtgConfig c;
  c.fixed_bias_rad_s.setZero();
  c.bias_instability_rad_s = 0.0;
  constexpr double kDt = 1.0 / 2000.0;
  DtgModel dtg(c, kDt, 21);
  constexpr int kWindowShort = 500;  // 0.25 s
  constexpr int kWindows = 16000;    // of the short window
  std::vector<double> q;
  q.reserve(kWindowShort * kWindows);
  for (int i = 0; i < kWindowShort * kWindows; ++i) {
    q.push_back(dtg.measure(Eigen::Vector3d::Zero()).q_m_rad_s);
  }
  const double arw2 = c.arw_rad_sqrt_s * c.arw_rad_sqrt_s;
  // Over T = 0.25 s and T = 1 s: the variance grows as ARW^2 T.
  for (const int window : {kWindowShort, 4 * kWindowShort}) {
    const double t = window * kDt;
    const int m = kWindowShort * kWindows / window;
    EXPECT_NEAR(integrated_variance(q, kDt, window) / (arw2 * t), 1.0, 5.0 * std::sqrt(2.0 / m))
        << "T = " << t;
  }
}

TEST(InsModel, RateAngleRandomWalkGivesAngleVarianceArwSquaredTimesT) {
  InsConfig c;
  c.rate_fixed_bias_rad_s.setZero();
  c.rate_bias_instability_rad_s = 0.0;
  InsModel ins(c, 22);
  const MotionSample still;     // zero truth
  constexpr int kWindow = 100;  // 1 s at 100 Hz
  constexpr int kWindows = 20000;
  std::vector<double> p;
  p.reserve(kWindow * kWindows);
  for (int i = 0; i < kWindow * kWindows; ++i) {
    p.push_back(ins.measure(still, 0.0).w_b_0_b_rad_s.x());
  }
  const double t = kWindow * ins.period_s();
  EXPECT_NEAR(integrated_variance(p, ins.period_s(), kWindow) /
                  (c.rate_arw_rad_sqrt_s * c.rate_arw_rad_sqrt_s * t),
              1.0, 5.0 * std::sqrt(2.0 / kWindows));
}

TEST(InsModel, GaussMarkovEulerErrorsHaveTheirSigmaAndTimeConstant) {
  InsConfig c;
  c.euler_error_model = InsEulerErrorModel::kGaussMarkov;
  c.euler_tau_s = 0.5;  // 50 messages at 100 Hz
  InsModel ins(c, 23);
  const MotionSample still;
  constexpr int kN = 400000;
  double s2 = 0.0;
  double s_lag = 0.0;
  double previous = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double e = ins.measure(still, 0.0).yaw_rad;
    s2 += e * e;
    s_lag += e * previous;
    previous = e;
  }
  const double sigma = c.euler_sigma_rad.z();
  const double phi = std::exp(-ins.period_s() / c.euler_tau_s);
  const double rel_sd = std::sqrt(2.0 * (1.0 + phi * phi) / (1.0 - phi * phi) / kN);
  EXPECT_NEAR(s2 / kN / (sigma * sigma), 1.0, 5.0 * rel_sd);
  EXPECT_NEAR(s_lag / s2, phi, 5.0 * std::sqrt((1.0 - phi * phi) / kN));
}

}  // namespace
}  // namespace gimbal::sim
