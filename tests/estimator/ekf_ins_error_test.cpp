// The INS Euler-error states (ins_error_model = kGaussMarkov; docs/estimator.md, "A correlated
// INS"): against a truth whose INS errors are the filter's own Gauss-Markov processes, the
// nine-state filter is consistent (NEES, 9 dof) and the paper's six-state one is not; the
// configuration checks, the switch on a running filter, and the white model left untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ekf_truth_sim.hpp"

namespace gimbal::est {
namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;

EkfConfig gauss_markov_config(double tau_s) {
  EkfConfig c;
  c.ins_error_model = InsErrorModel::kGaussMarkov;
  c.ins_error_tau_s = Vec3::Constant(tau_s);
  return c;
}

/// steps x (5-ms propagation, one update) of the truth through the filter.
void run_filter(AttitudeBiasEkf& ekf, testing::EkfTruthSim& sim, int steps) {
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(ekf.propagate(sim.step(0.005)), EkfStatus::kOk);
    static_cast<void>(ekf.update(sim.measure()));
  }
}

struct InsErrorMc {
  double nees9_mean = 0.0;         ///< the nine-state filter, over runs and checkpoints after 5 s
  double nees6_of_paper = 0.0;     ///< the six-state filter on the same data
  double bias_rms_z9_deg_h = 0.0;  ///< at the end, over runs
  double bias_rms_z6_deg_h = 0.0;
  int rejected9 = 0;
};

/// runs x duration_s of the truth with Gauss-Markov INS errors (tau_s), INS at 100 Hz, a sight
/// raised 30 deg, both filters fed the same increments and measurements.
InsErrorMc run_ins_error_mc(int runs, double duration_s, double tau_s) {
  const EkfConfig c9 = gauss_markov_config(tau_s);
  EkfConfig c6 = c9;
  c6.ins_error_model = InsErrorModel::kWhite;
  const double dt = 1.0 / c9.rate_hz;
  const int steps = static_cast<int>(duration_s * c9.rate_hz);
  InsErrorMc f;
  std::mt19937_64 prior_rng(7);
  std::normal_distribution<double> n01;
  int samples = 0;
  for (int run = 0; run < runs; ++run) {
    Vec3 b0;
    for (int k = 0; k < 3; ++k) {
      b0(k) = c9.bias_prior_rad_s(k) * n01(prior_rng);
    }
    testing::EkfTruthSim sim(c9, 500 + static_cast<std::uint64_t>(run), {0.2, -0.3, 0.5236},
                             Vec3(0.02, -0.015, 0.01), b0);
    AttitudeBiasEkf ekf9;
    AttitudeBiasEkf ekf6;
    EXPECT_EQ(ekf9.configure(c9), EkfStatus::kOk);
    EXPECT_EQ(ekf6.configure(c6), EkfStatus::kOk);
    const AttitudeMeasurement z0 = sim.measure();
    EXPECT_EQ(ekf9.initialize(z0), EkfStatus::kOk);
    EXPECT_EQ(ekf6.initialize(z0), EkfStatus::kOk);
    for (int k = 1; k <= steps; ++k) {
      const RateIncrement inc = sim.step(dt);
      EXPECT_EQ(ekf9.propagate(inc), EkfStatus::kOk);
      EXPECT_EQ(ekf6.propagate(inc), EkfStatus::kOk);
      if (k % 2 == 0) {
        const AttitudeMeasurement z = sim.measure();
        f.rejected9 += ekf9.update(z).accepted ? 0 : 1;
        static_cast<void>(ekf6.update(z));
      }
      if (k % 200 == 0 && k >= 1000) {
        const Vec9 dx9 = sim.error9_of(ekf9);
        f.nees9_mean += dx9.dot(ekf9.full_covariance().ldlt().solve(dx9));
        const Vec6 dx6 = sim.error_of(ekf6);
        f.nees6_of_paper += dx6.dot(ekf6.covariance().ldlt().solve(dx6));
        ++samples;
      }
    }
    f.bias_rms_z9_deg_h += std::pow(sim.error_of(ekf9)(5) / units::kDegPerHour, 2);
    f.bias_rms_z6_deg_h += std::pow(sim.error_of(ekf6)(5) / units::kDegPerHour, 2);
  }
  f.nees9_mean /= samples;
  f.nees6_of_paper /= samples;
  f.bias_rms_z9_deg_h = std::sqrt(f.bias_rms_z9_deg_h / runs);
  f.bias_rms_z6_deg_h = std::sqrt(f.bias_rms_z6_deg_h / runs);
  return f;
}

// 40 runs of 60 s with 30-s INS errors: the nine-state NEES averages 9 (its 95 % band over
// 40 runs x 56 checkpoints, correlated in time, is about 9 +- 0.7); the six-state filter's
// NEES is far above its 6.
TEST(EkfInsError, TheNineStateFilterIsConsistentWithACorrelatedInsAndTheSixStateOneIsNot) {
  const InsErrorMc f = run_ins_error_mc(40, 60.0, 30.0);
  EXPECT_GT(f.nees9_mean, 8.0);
  EXPECT_LT(f.nees9_mean, 10.0);
  EXPECT_GT(f.nees6_of_paper, 12.0);
  EXPECT_LT(f.bias_rms_z9_deg_h, f.bias_rms_z6_deg_h);
  EXPECT_LE(f.rejected9, 2);
  std::printf(
      "NEES nine states %.2f (9), six states %.2f (6); bias z RMS at 60 s %.2f / %.2f deg/h\n",
      f.nees9_mean, f.nees6_of_paper, f.bias_rms_z9_deg_h, f.bias_rms_z6_deg_h);
}

TEST(EkfInsError, ConfigureRefusesAModelItCannotRun) {
  AttitudeBiasEkf ekf;
  EkfConfig c = gauss_markov_config(30.0);
  EXPECT_EQ(ekf.configure(c), EkfStatus::kOk);
  c.ins_euler_sigma_rad.z() = 0.0;  // a state with no variance
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(0.0);
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(std::numeric_limits<double>::infinity());
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(30.0);
  c.ins_euler_white_sigma_rad.x() = 0.0;  // R of rank 2
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c.ins_euler_white_sigma_rad.x() = -1e-4;
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c.ins_euler_white_sigma_rad.x() = std::nan("");
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(30.0);
  c.ins_error_model = static_cast<InsErrorModel>(7);
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(30.0);
  c.ins_euler_white_sigma_rad.y() = 1e-200;  // its square underflows: R singular again
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  c = gauss_markov_config(1e-320);  // subnormal: 2 sigma^2 / tau is infinite
  EXPECT_EQ(ekf.configure(c), EkfStatus::kBadConfig);
  // The white model does not use the white part: 0 is accepted there.
  c = EkfConfig{};
  c.ins_euler_white_sigma_rad = Vec3::Zero();
  EXPECT_EQ(ekf.configure(c), EkfStatus::kOk);
}

TEST(EkfInsError, AModelSwitchOnARunningFilterStartsTheStatesFromTheirPrior) {
  const EkfConfig c9 = gauss_markov_config(30.0);
  testing::EkfTruthSim sim(c9, 3, {0.1, 0.2, 0.3}, Vec3(0.01, 0.0, 0.02), Vec3::Zero());
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(EkfConfig{}), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(sim.measure()), EkfStatus::kOk);
  ASSERT_NO_FATAL_FAILURE(run_filter(ekf, sim, 400));
  EXPECT_TRUE(ekf.full_covariance().bottomRows<3>().isZero(0.0));  // white: never touched
  EXPECT_TRUE(ekf.ins_error_rad().isZero(0.0));
  const Mat6 p6 = ekf.covariance();
  const Mat3 c = ekf.C_n_m();
  const Vec3 b = ekf.bias_rad_s();
  ASSERT_EQ(ekf.retune(c9), EkfStatus::kOk);
  EXPECT_EQ(ekf.C_n_m(), c);
  EXPECT_EQ(ekf.bias_rad_s(), b);
  EXPECT_EQ(ekf.ins_error_sigma_rad(), c9.ins_euler_sigma_rad);
  // The six-state filter took the INS's error for attitude: its attitude error is J de, as at
  // the first alignment. The bias's covariance unchanged and not correlated with de.
  const Mat9 p9 = ekf.full_covariance();
  EXPECT_EQ((p9.block<3, 3>(3, 3)), (p6.bottomRightCorner<3, 3>()));
  EXPECT_TRUE((p9.block<3, 3>(3, 6).isZero(0.0)));
  EXPECT_FALSE((p9.block<3, 3>(0, 6).isZero(0.0)));
  EXPECT_GT((p9.topLeftCorner<3, 3>().trace()), (p6.topLeftCorner<3, 3>().trace()));
  EXPECT_TRUE(ekf.covariance_healthy());
  ASSERT_NO_FATAL_FAILURE(run_filter(ekf, sim, 400));
  EXPECT_FALSE((ekf.full_covariance().topRightCorner<6, 3>().isZero(0.0)));
  EXPECT_TRUE(ekf.covariance_healthy());
  ASSERT_EQ(ekf.retune(EkfConfig{}), EkfStatus::kOk);  // and back: the states gone
  EXPECT_TRUE(ekf.full_covariance().bottomRows<3>().isZero(0.0));
  EXPECT_TRUE(ekf.ins_error_rad().isZero(0.0));
}

// A cold restart of the bias keeps the INS-error states: they are not the bias's.
TEST(EkfInsError, ABiasColdRestartKeepsTheInsErrorStates) {
  const EkfConfig c9 = gauss_markov_config(30.0);
  testing::EkfTruthSim sim(c9, 5, {0.1, 0.2, 0.3}, Vec3(0.01, 0.0, 0.02), Vec3::Zero());
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c9), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(sim.measure()), EkfStatus::kOk);
  ASSERT_NO_FATAL_FAILURE(run_filter(ekf, sim, 400));
  const Vec3 e = ekf.ins_error_rad();
  const Mat9 before = ekf.full_covariance();
  ekf.restart_bias_cold();
  const Mat9 after = ekf.full_covariance();
  EXPECT_EQ(ekf.ins_error_rad(), e);
  EXPECT_EQ((after.bottomRightCorner<3, 3>()), (before.bottomRightCorner<3, 3>()));
  EXPECT_EQ((after.block<3, 3>(0, 6)), (before.block<3, 3>(0, 6)));
  EXPECT_TRUE((after.block<3, 3>(3, 6).isZero(0.0)));
  EXPECT_TRUE(ekf.bias_rad_s().isZero(0.0));
  EXPECT_TRUE(ekf.covariance_healthy());
  // The attitude's prior on top of what the INS errors explain.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(after(i, i), c9.attitude_prior_rad(i) * c9.attitude_prior_rad(i));
  }
}

// The attitude-only (Schmidt) update leaves the bias and the INS errors, with their covariance.
TEST(EkfInsError, AnAttitudeOnlyUpdateLeavesTheBiasAndTheInsErrors) {
  const EkfConfig c9 = gauss_markov_config(30.0);
  testing::EkfTruthSim sim(c9, 4, {0.1, 0.2, 0.3}, Vec3(0.01, 0.0, 0.02), Vec3::Zero());
  AttitudeBiasEkf ekf;
  ASSERT_EQ(ekf.configure(c9), EkfStatus::kOk);
  ASSERT_EQ(ekf.initialize(sim.measure()), EkfStatus::kOk);
  ASSERT_NO_FATAL_FAILURE(run_filter(ekf, sim, 200));
  ASSERT_EQ(ekf.propagate(sim.step(0.005)), EkfStatus::kOk);
  const Mat9 propagated = ekf.full_covariance();
  const Vec3 b = ekf.bias_rad_s();
  const Vec3 e = ekf.ins_error_rad();
  ASSERT_TRUE(ekf.update_attitude_only(sim.measure()).accepted);
  EXPECT_EQ(ekf.bias_rad_s(), b);
  EXPECT_EQ(ekf.ins_error_rad(), e);
  const Mat9 after = ekf.full_covariance();
  EXPECT_TRUE(
      (after.bottomRightCorner<6, 6>().isApprox(propagated.bottomRightCorner<6, 6>(), 1e-12)));
  EXPECT_LT((after.topLeftCorner<3, 3>().trace()), (propagated.topLeftCorner<3, 3>().trace()));
}

}  // namespace
}  // namespace gimbal::est
