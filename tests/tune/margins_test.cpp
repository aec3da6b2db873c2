// loop_margins against the hand-computed margins of L(s) = K / (s (s + a)), K = 4000 s^-2,
// a = 40 s^-1, on a log grid of 0.01 .. 1000 Hz (2000 points), without and with 5 ms of delay:
//
//   gain crossover  K / (w sqrt(w^2 + a^2)) = 1:  w_c^2 = (sqrt(a^4 + 4 K^2) - a^2) / 2;
//   phase margin    atan(a / w_c), less w_c tau with the delay;
//   phase crossover none without the delay (the phase tends to -180 deg); with it,
//                   atan(w / a) + w tau = pi / 2 (solved by bisection), the gain margin there
//                   -20 log10 |L|; the later crossovers (-540 deg, ...) have more margin;
//   bandwidth       |T| = |K / (s^2 + a s + K)| = 1/sqrt(2):
//                   w^2 = (2 K - a^2 + sqrt((2 K - a^2)^2 + 4 K^2)) / 2 without the delay; with it,
//                   the first fall of |L / (1 + L)| below 1/sqrt(2), by a scan and bisection.
#include "gimbal/tune/margins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

namespace gimbal::tune {
namespace {

constexpr double kLoopGain = 4000.0;
constexpr double kLoopPole = 40.0;
constexpr double kLoopDelay = 0.005;
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::complex<double> analytic_loop(double w, double delay) {
  const std::complex<double> s(0.0, w);
  return kLoopGain / (s * (s + kLoopPole)) * std::exp(-s * delay);
}

struct LoopOnGrid {
  std::vector<double> f;
  std::vector<std::complex<double>> l;
};

LoopOnGrid loop_on_log_grid(double delay) {
  LoopOnGrid g;
  constexpr std::size_t kPoints = 2000;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const double f = 0.01 * std::pow(1e5, static_cast<double>(i) / (kPoints - 1));
    g.f.push_back(f);
    g.l.push_back(analytic_loop(kTwoPi * f, delay));
  }
  return g;
}

/// The root of fn in [lo, hi] (fn(lo), fn(hi) of opposite signs).
double bisect_root(const std::function<double(double)>& fn, double lo, double hi) {
  const bool rising = fn(hi) > fn(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((fn(mid) > 0.0) == rising ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double crossover_rad_s() {
  const double a2 = kLoopPole * kLoopPole;
  return std::sqrt((std::sqrt(a2 * a2 + 4.0 * kLoopGain * kLoopGain) - a2) / 2.0);
}

void expect_within_percent(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 0.01 * std::abs(expected)) << what;
}

TEST(LoopMargins, DoubleIntegratorWithAPole) {
  const LoopOnGrid g = loop_on_log_grid(0.0);
  const LoopMargins m = loop_margins(g.f, g.l);
  const double wc = crossover_rad_s();
  ASSERT_TRUE(m.phase_margin_found);
  expect_within_percent(m.gain_crossover_hz, wc / kTwoPi, "gain crossover");
  expect_within_percent(m.phase_margin_deg, std::atan(kLoopPole / wc) * kDeg, "phase margin");
  EXPECT_FALSE(m.gain_margin_found);  // the phase only tends to -180 deg
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  const double k2 = 2.0 * kLoopGain - kLoopPole * kLoopPole;
  const double wb = std::sqrt((k2 + std::sqrt(k2 * k2 + 4.0 * kLoopGain * kLoopGain)) / 2.0);
  expect_within_percent(m.closed_loop_bandwidth_hz, wb / kTwoPi, "bandwidth");
}

TEST(LoopMargins, WithADelay) {
  const LoopOnGrid g = loop_on_log_grid(kLoopDelay);
  const LoopMargins m = loop_margins(g.f, g.l);
  const double wc = crossover_rad_s();  // the delay does not change |L|
  ASSERT_TRUE(m.phase_margin_found);
  ASSERT_TRUE(m.gain_margin_found);
  expect_within_percent(m.gain_crossover_hz, wc / kTwoPi, "gain crossover");
  expect_within_percent(m.phase_margin_deg, (std::atan(kLoopPole / wc) - wc * kLoopDelay) * kDeg,
                        "phase margin");
  const double wp = bisect_root(
      [](double w) { return std::atan(w / kLoopPole) + w * kLoopDelay - std::numbers::pi / 2.0; },
      wc, 1000.0);
  expect_within_percent(m.phase_crossover_hz, wp / kTwoPi, "phase crossover");
  expect_within_percent(m.gain_margin_db,
                        -20.0 * std::log10(std::abs(analytic_loop(wp, kLoopDelay))), "gain margin");
  // |T| peaks above 1 near the crossover (18.5 deg of phase margin) and is still 0.96 at the
  // phase crossover: the -3 dB point is the first fall below 1/sqrt(2) beyond.
  const auto t_minus_3db = [](double w) {
    const std::complex<double> l = analytic_loop(w, kLoopDelay);
    return std::abs(l / (1.0 + l)) - 1.0 / std::numbers::sqrt2;
  };
  double w_above = 1.0;
  while (t_minus_3db(w_above * 1.001) >= 0.0) {
    w_above *= 1.001;
  }
  const double wb = bisect_root(t_minus_3db, w_above, w_above * 1.001);
  expect_within_percent(m.closed_loop_bandwidth_hz, wb / kTwoPi, "bandwidth");
  std::printf(
      "[ figures  ] margins with 5 ms: PM %.3f deg at %.4f Hz (hand %.3f at %.4f), GM %.3f dB at "
      "%.4f Hz (hand %.3f at %.4f), bandwidth %.4f Hz (hand %.4f)\n",
      m.phase_margin_deg, m.gain_crossover_hz, (std::atan(kLoopPole / wc) - wc * kLoopDelay) * kDeg,
      wc / kTwoPi, m.gain_margin_db, m.phase_crossover_hz,
      -20.0 * std::log10(std::abs(analytic_loop(wp, kLoopDelay))), wp / kTwoPi,
      m.closed_loop_bandwidth_hz, wb / kTwoPi);
  // The hand figures, for the record: 9.1 Hz, 18.5 deg, 13.7 Hz, 6.2 dB.
  EXPECT_NEAR(m.phase_margin_deg, 18.5, 0.3);
  EXPECT_NEAR(m.gain_margin_db, 6.2, 0.3);
}

TEST(LoopMargins, UnstableLoopHasNegativeMargins) {
  // Five times the gain with the delay: past the 6.2 dB of gain margin.
  LoopOnGrid g = loop_on_log_grid(kLoopDelay);
  for (auto& l : g.l) {
    l *= 5.0;
  }
  const LoopMargins m = loop_margins(g.f, g.l);
  ASSERT_TRUE(m.phase_margin_found);
  ASSERT_TRUE(m.gain_margin_found);
  EXPECT_LT(m.phase_margin_deg, 0.0);
  EXPECT_LT(m.gain_margin_db, 0.0);
  EXPECT_NEAR(m.gain_margin_db, 6.2 - 20.0 * std::log10(5.0), 0.3);
}

TEST(LoopMargins, SensitivityAndComplementarySensitivity) {
  const LoopOnGrid g = loop_on_log_grid(kLoopDelay);
  const std::vector<std::complex<double>> s = sensitivity(g.l);
  const std::vector<std::complex<double>> t = complementary_sensitivity(g.l);
  ASSERT_EQ(s.size(), g.l.size());
  ASSERT_EQ(t.size(), g.l.size());
  for (std::size_t i = 0; i < g.l.size(); i += 97) {
    EXPECT_LT(std::abs(s[i] * (1.0 + g.l[i]) - 1.0), 1e-12);
    EXPECT_LT(std::abs(s[i] + t[i] - 1.0), 1e-12);
  }
  // At low frequency the loop gain is large: S -> 0, T -> 1.
  EXPECT_LT(std::abs(s[0]), 1e-3);
  EXPECT_NEAR(std::abs(t[0]), 1.0, 1e-3);
}

}  // namespace
}  // namespace gimbal::tune
