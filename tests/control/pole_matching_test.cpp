// pole_matched_pi_gains(): the sampled closed loop of the inverted joint (y[k+1] = y[k] +
// T ydd_c[k]) has its poles at exp(s_i T) of s^2 + 2 xi wn s + wn^2.
#include "gimbal/control/pole_matching.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace gimbal::ctl {
namespace {

using cd = std::complex<double>;

struct Case {
  double wn_hz, xi, rate_hz;
};

class PoleMatching : public ::testing::TestWithParam<Case> {};

TEST_P(PoleMatching, DiscreteCharacteristicRootsAreExpOfContinuousPoles) {
  const Case c = GetParam();
  const double wn = 2.0 * std::numbers::pi * c.wn_hz;
  const double T = 1.0 / c.rate_hz;
  const DiscretePiGains g = pole_matched_pi_gains(wn, c.xi, T);
  // Closed loop: z^2 + (T kp + T^2 ki - 2) z + (1 - T kp).
  const double b = T * g.kp_1_s + T * T * g.ki_1_s2 - 2.0;
  const double a0 = 1.0 - T * g.kp_1_s;
  const cd root = std::sqrt(cd(b * b - 4.0 * a0, 0.0));
  const cd z1 = 0.5 * (-b + root);
  const cd z2 = 0.5 * (-b - root);
  const cd sroot = std::sqrt(cd(c.xi * c.xi - 1.0, 0.0));
  const cd s1 = wn * (-c.xi + sroot);
  const cd s2 = wn * (-c.xi - sroot);
  const cd e1 = std::exp(s1 * T);
  const cd e2 = std::exp(s2 * T);
  // Match as sets (order of the two roots is not fixed).
  const double d_same = std::abs(z1 - e1) + std::abs(z2 - e2);
  const double d_swap = std::abs(z1 - e2) + std::abs(z2 - e1);
  EXPECT_LT(std::min(d_same, d_swap), 1e-6) << "z1=" << z1 << " z2=" << z2;
}

INSTANTIATE_TEST_SUITE_P(Designs, PoleMatching,
                         ::testing::Values(Case{100.0, 0.8, 2000.0}, Case{50.0, 0.8, 4000.0},
                                           Case{100.0, 1.0, 2000.0}, Case{60.0, 1.5, 2000.0},
                                           Case{300.0, 0.3, 2000.0}));

TEST(PoleMatching, GainsTendToContinuousDesignAsPeriodShrinks) {
  const double wn = 2.0 * std::numbers::pi * 100.0;
  const DiscretePiGains g = pole_matched_pi_gains(wn, 0.8, 1e-7);
  EXPECT_NEAR(g.kp_1_s / (2.0 * 0.8 * wn), 1.0, 1e-4);
  EXPECT_NEAR(g.ki_1_s2 / (wn * wn), 1.0, 1e-4);
}

TEST(PoleMatching, GainsAtPaperDesignAreBelowContinuousOnes) {
  // wn T = 0.314: kp_d = 0.786 kp, ki_d = 0.780 ki (documented in pole_matching.hpp).
  const double wn = 2.0 * std::numbers::pi * 100.0;
  const DiscretePiGains g = pole_matched_pi_gains(wn, 0.8, 1.0 / 2000.0);
  EXPECT_NEAR(g.kp_1_s / (2.0 * 0.8 * wn), 0.786, 0.001);
  EXPECT_NEAR(g.ki_1_s2 / (wn * wn), 0.780, 0.001);
}

}  // namespace
}  // namespace gimbal::ctl
