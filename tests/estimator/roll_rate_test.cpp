// Eq. (4) against the inertial rate of m obtained by differentiating the DCM chain numerically.
#include <gtest/gtest.h>

#include <random>

#include "gimbal/estimator/frames.hpp"

namespace gimbal::est {
namespace {

struct ChainState {
  Vec3 euler;   // roll, pitch, yaw of the body w.r.t. inertial (earth rate aside)
  Vec3 joints;  // psi_t, psi_m, theta_m
};

Mat3 chain_C_n_m(const ChainState& s, bool elevation_about_y) {
  const JointAngles j{s.joints.x(), s.joints.y(), s.joints.z()};
  const Mat3 c_t_m = elevation_about_y ? C_t_m(j) : Mat3(R3(j.psi_m_rad) * R3(j.theta_m_rad));
  return C_n_b_from_euler(s.euler.x(), s.euler.y(), s.euler.z()) * C_b_t(j) * c_t_m;
}

// w_m_0_m from C' = C [w x] by central differences along a straight path in angle space.
Vec3 numeric_w_m(const ChainState& s, const ChainState& rates, double h, bool about_y) {
  const ChainState p{s.euler + h * rates.euler, s.joints + h * rates.joints};
  const ChainState m{s.euler - h * rates.euler, s.joints - h * rates.joints};
  const Mat3 c = chain_C_n_m(s, about_y);
  return vee(c.transpose() * (chain_C_n_m(p, about_y) - chain_C_n_m(m, about_y)) / (2.0 * h));
}

class RollRateReconstruction : public ::testing::Test {
 protected:
  std::mt19937_64 rng{12345};
  std::uniform_real_distribution<double> angle{-1.2, 1.2};
  std::uniform_real_distribution<double> rate{-2.0, 2.0};
  ChainState random_state() {
    return {Vec3(angle(rng), angle(rng), 3.0 * angle(rng)),
            Vec3(3.0 * angle(rng), 3.0 * angle(rng), angle(rng))};
  }
  ChainState random_rates() {
    return {Vec3(rate(rng), rate(rng), rate(rng)), Vec3(rate(rng), rate(rng), rate(rng))};
  }
};

TEST_F(RollRateReconstruction, Eq4MatchesNumericallyDifferentiatedChainForRandomStates) {
  for (int trial = 0; trial < 200; ++trial) {
    const ChainState s = random_state();
    const ChainState d = random_rates();
    const Vec3 w_m = numeric_w_m(s, d, 1e-6, true);
    const Vec3 w_b = euler_rate_matrix(s.euler.x(), s.euler.y()) * d.euler;
    const JointAngles j{s.joints.x(), s.joints.y(), s.joints.z()};
    const double p_m = roll_rate_from_kinematics(w_b.x(), w_b.y(), w_m.z(), j);
    EXPECT_NEAR(p_m, w_m.x(), 1e-7 * (1.0 + std::abs(w_m.x()))) << "trial " << trial;
  }
}

TEST_F(RollRateReconstruction, ChainRatesMatchNumericallyDifferentiatedChain) {
  for (int trial = 0; trial < 100; ++trial) {
    const ChainState s = random_state();
    const ChainState d = random_rates();
    const Vec3 w_b = euler_rate_matrix(s.euler.x(), s.euler.y()) * d.euler;
    const ChainRates r = chain_rates(w_b, {s.joints.x(), s.joints.y(), s.joints.z()},
                                     {d.joints.x(), d.joints.y(), d.joints.z()});
    EXPECT_TRUE(r.w_m_0_m.isApprox(numeric_w_m(s, d, 1e-6, true), 1e-7)) << "trial " << trial;
  }
}

TEST_F(RollRateReconstruction, Eq4FailsWithThePrintedR3ElevationTypo) {
  // With C_t_m = R3(psi_m) R3(theta_m) as printed, eq. (4) is off by the order of the rates.
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const ChainState s = random_state();
    const ChainState d = random_rates();
    const Vec3 w_m = numeric_w_m(s, d, 1e-6, false);
    const Vec3 w_b = euler_rate_matrix(s.euler.x(), s.euler.y()) * d.euler;
    const JointAngles j{s.joints.x(), s.joints.y(), s.joints.z()};
    worst = std::max(worst,
                     std::abs(roll_rate_from_kinematics(w_b.x(), w_b.y(), w_m.z(), j) - w_m.x()));
  }
  EXPECT_GT(worst, 0.1);
}

}  // namespace
}  // namespace gimbal::est
