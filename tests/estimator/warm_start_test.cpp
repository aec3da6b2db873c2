// The bias warm start's prior (est::warm_start_prior) and the filter's prior check
// (AttitudeBiasEkf::bias_prior_consistency, restart_bias_cold); docs/estimator.md, "Warm start".
#include "gimbal/estimator/warm_start.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ekf_truth_sim.hpp"

namespace gimbal::est {
namespace {

using units::kDegPerHour;

SavedBias a_save() {
  SavedBias s;
  s.bias_rad_s = Vec3(3.0, 40.0, -25.0) * kDegPerHour;
  s.sigma_rad_s = Vec3(2.0, 4.0, 5.0) * kDegPerHour;
  s.temperature_c = 30.0;
  s.time_s = 1.8e9;
  return s;
}

TEST(WarmStartPrior, AgesTheSaveByRepeatabilityInstabilityAndTemperature) {
  const EkfConfig c;
  const SavedBias s = a_save();
  const double age_s = 600.0;
  const double dt_k = -4.0;
  const BiasPrior p = warm_start_prior(s, s.time_s + age_s, s.temperature_c + dt_k, c);
  EXPECT_FALSE(p.warm[0]);  // x, the INS side of eq. (4): always cold
  EXPECT_EQ(p.bias_rad_s.x(), 0.0);
  EXPECT_EQ(p.sigma_rad_s.x(), c.bias_prior_rad_s.x());
  for (int i = 1; i < 3; ++i) {
    const double bi = c.bias_instability_rad_s(i);
    const double var = s.sigma_rad_s(i) * s.sigma_rad_s(i) +
                       std::pow(c.warm_start.repeatability_rad_s(i), 2) +
                       2.0 * bi * bi * (1.0 - std::exp(-age_s / c.bias_instability_tau_s(i))) +
                       std::pow(c.warm_start.temperature_rad_s_per_k(i) * dt_k, 2);
    ASSERT_TRUE(p.warm[i]) << i;
    EXPECT_EQ(p.bias_rad_s(i), s.bias_rad_s(i));
    EXPECT_NEAR(p.sigma_rad_s(i), std::sqrt(var), 1e-15) << i;
  }
  // Older is wider, up to the instability's 2 sigma^2.
  const BiasPrior later = warm_start_prior(s, s.time_s + 10.0 * age_s, s.temperature_c + dt_k, c);
  EXPECT_GT(later.sigma_rad_s.y(), p.sigma_rad_s.y());
}

TEST(WarmStartPrior, StartsColdOnAStaleSaveABackwardClockOrAnythingNotFinite) {
  const EkfConfig c;
  const SavedBias s = a_save();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    SavedBias save;
    double now_s;
    double temperature_c;
  };
  SavedBias nan_bias = s;
  nan_bias.bias_rad_s.y() = nan;
  SavedBias inf_sigma = s;
  inf_sigma.sigma_rad_s.z() = inf;
  const Case cases[] = {
      {"older than max_age_s", s, s.time_s + c.warm_start.max_age_s + 1.0, s.temperature_c},
      {"the clock went backwards", s, s.time_s - 1.0, s.temperature_c},
      {"now is NaN", s, nan, s.temperature_c},
      {"the temperature is NaN", s, s.time_s + 1.0, nan},
      {"a saved bias is NaN", nan_bias, s.time_s + 1.0, s.temperature_c},
      {"a saved sigma is infinite", inf_sigma, s.time_s + 1.0, s.temperature_c},
      // 200 K at 1 deg/h/K: wider than the cold prior (150 deg/h), so no better than cold.
      {"a temperature change the prior cannot bridge", s, s.time_s + 1.0, s.temperature_c + 200.0},
  };
  for (const Case& k : cases) {
    const BiasPrior p = warm_start_prior(k.save, k.now_s, k.temperature_c, c);
    EXPECT_FALSE(p.warm[0] || p.warm[1] || p.warm[2]) << k.what;
    EXPECT_EQ(p.bias_rad_s, Vec3::Zero()) << k.what;
    EXPECT_EQ(p.sigma_rad_s, c.bias_prior_rad_s) << k.what;
  }
}

/// The standardized movement of the bias from its prior after `seconds`, per run, the truth
/// drawn from N(prior mean + offset, prior sigma^2) on the y and z axes.
/// A DTG whose fixed bias dominates (in-run instability 3 deg/h), the case a warm start is for.
std::vector<Vec3> prior_check_runs(int runs, double seconds, double offset_sigmas) {
  EkfConfig c;
  c.bias_instability_rad_s = Vec3(1.0, 3.0, 3.0) * kDegPerHour;
  const Vec3 prior_mean = Vec3(0.0, 40.0, -25.0) * kDegPerHour;
  const Vec3 prior_sigma = Vec3(c.bias_prior_rad_s.x() / kDegPerHour, 7.0, 7.0) * kDegPerHour;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  std::vector<Vec3> z;
  for (int run = 0; run < runs; ++run) {
    Vec3 b_true = prior_mean;
    for (int k = 0; k < 3; ++k) {
      b_true(k) += prior_sigma(k) * (n01(rng) + (k > 0 ? offset_sigmas : 0.0));
    }
    testing::EkfTruthSim sim(c, 500 + static_cast<std::uint64_t>(run), {0.2, -0.3, 0.4},
                             Vec3(0.02, -0.015, 0.01), b_true);
    AttitudeBiasEkf ekf;
    EXPECT_EQ(ekf.configure(c), EkfStatus::kOk);
    EXPECT_EQ(ekf.initialize(sim.measure(), prior_mean, prior_sigma), EkfStatus::kOk);
    const double dt = 1.0 / c.rate_hz;
    for (int k = 1; k <= static_cast<int>(seconds * c.rate_hz); ++k) {
      EXPECT_EQ(ekf.propagate(sim.step(dt)), EkfStatus::kOk);
      if (k % 2 == 0) {
        (void)ekf.update(sim.measure());
      }
    }
    z.push_back(ekf.bias_prior_consistency());
  }
  return z;
}

TEST(EkfPriorCheck, IsStandardNormalUnderARightPrior) {
  const std::vector<Vec3> z = prior_check_runs(200, 20.0, 0.0);
  for (int axis = 1; axis < 3; ++axis) {
    double sum = 0.0;
    double sum_sq = 0.0;
    for (const Vec3& v : z) {
      sum += v(axis);
      sum_sq += v(axis) * v(axis);
    }
    const double n = static_cast<double>(z.size());
    const double mean = sum / n;
    const double sd = std::sqrt(sum_sq / n - mean * mean);
    std::printf("axis %d: z mean %.3f, sd %.3f over %zu runs\n", axis, mean, sd, z.size());
    EXPECT_LT(std::abs(mean), 0.25) << axis;  // 3.5 sigma of a mean of 200 draws
    EXPECT_GT(sd, 0.8) << axis;
    EXPECT_LT(sd, 1.2) << axis;
  }
}

TEST(EkfPriorCheck, GrowsPastTheRejectionUnderAPriorFourteenSigmasOff) {
  // 100 deg/h off a 7 deg/h prior, as the closed-loop test's changed DTG.
  for (const Vec3& v : prior_check_runs(20, 20.0, 100.0 / 7.0)) {
    EXPECT_GT(std::abs(v.y()), 4.0);
    EXPECT_GT(std::abs(v.z()), 4.0);
  }
}

TEST(EkfPriorCheck, ARestartIsAColdStartThatKeepsTheAttitude) {
  const EkfConfig c;
  testing::EkfTruthSim sim(c, 3, {0.2, -0.3, 0.4}, Vec3(0.02, -0.015, 0.01), Vec3::Zero());
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(sim.measure(), Vec3(0.0, 1e-4, -1e-4), Vec3::Constant(3e-5)),
            EkfStatus::kOk);
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(ekf.propagate(sim.step(1.0 / c.rate_hz)), EkfStatus::kOk);
    (void)ekf.update(sim.measure());
  }
  const Mat3 attitude = ekf.C_n_m();
  ekf.restart_bias_cold();
  EXPECT_EQ(ekf.C_n_m(), attitude);
  EXPECT_EQ(ekf.bias_rad_s(), Vec3::Zero());
  Mat6 p = Mat6::Zero();
  p.topLeftCorner<3, 3>() = c.attitude_prior_rad.cwiseAbs2().asDiagonal();
  p.bottomRightCorner<3, 3>() = c.bias_prior_rad_s.cwiseAbs2().asDiagonal();
  EXPECT_EQ(ekf.covariance(), p);
  EXPECT_EQ(ekf.bias_prior_consistency(), Vec3::Zero());
}

}  // namespace
}  // namespace gimbal::est
