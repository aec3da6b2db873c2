// The tuning excitations: the sweep follows its logarithmic law, the multisine holds its tones
// and nothing else, the PRBS is a maximal-length sequence; none exceeds its amplitude.
#include "gimbal/control/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace gimbal::ctl {
namespace {

std::vector<double> all_of(Excitation& e) {
  std::vector<double> v;
  while (!e.done()) {
    v.push_back(e.next());
  }
  return v;
}

TEST(Excitation, TheSweepFollowsItsLogarithmicLaw) {
  Excitation e;
  const ExcitationConfig c{.kind = ExcitationKind::kSweep,
                           .amplitude_N_m = 0.5,
                           .f_start_hz = 2.0,
                           .f_end_hz = 300.0,
                           .duration_s = 20.0,
                           .taper_s = 0.5};
  ASSERT_EQ(e.configure(c), ExcitationStatus::kOk);
  const std::vector<double> v = all_of(e);
  ASSERT_EQ(v.size(), 40000U);
  EXPECT_EQ(v.front(), 0.0);  // faded in
  double peak = 0.0;
  for (const double x : v) {
    peak = std::max(peak, std::abs(x));
  }
  EXPECT_LE(peak, 0.5);
  EXPECT_GT(peak, 0.49);
  // The frequency between zero crossings against f(t) = f0 (f1 / f0)^(t / T).
  std::vector<double> crossings;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if ((v[i - 1] < 0.0) != (v[i] < 0.0)) {
      crossings.push_back((static_cast<double>(i) - 1.0 + v[i - 1] / (v[i - 1] - v[i])) / 2000.0);
    }
  }
  for (const double t_check : {2.0, 8.0, 14.0, 18.0}) {
    const auto it = std::lower_bound(crossings.begin(), crossings.end(), t_check);
    ASSERT_NE(it + 2, crossings.end());
    const double f_measured = 1.0 / (*(it + 2) - *it);  // two half periods
    const double t_mid = 0.5 * (*it + *(it + 2));
    const double f_law = 2.0 * std::pow(150.0, t_mid / 20.0);
    EXPECT_NEAR(f_measured / f_law, 1.0, 0.01) << "at t = " << t_check;
  }
}

TEST(Excitation, TheMultisineHoldsItsTonesAndNothingElse) {
  Excitation e;
  const ExcitationConfig c{.kind = ExcitationKind::kMultisine,
                           .amplitude_N_m = 1.0,
                           .f_start_hz = 1.0,
                           .f_end_hz = 400.0,
                           .duration_s = 10.0,
                           .taper_s = 0.0,
                           .period_samples = 4096};
  ASSERT_EQ(e.configure(c), ExcitationStatus::kOk);
  ASSERT_GE(e.tone_count(), 20U);
  std::vector<double> period(4096);
  double peak = 0.0;
  for (double& x : period) {
    x = e.next();
    peak = std::max(peak, std::abs(x));
  }
  EXPECT_LE(peak, 1.0);
  EXPECT_GT(peak, 0.3);  // 0.49: the tones' phases do not all meet
  // The DFT of one period: each tone's bin has the same amplitude, every other bin none.
  std::vector<bool> is_tone(2049, false);
  for (std::size_t i = 0; i < e.tone_count(); ++i) {
    is_tone[e.tone_bin(i)] = true;
  }
  double tone_amplitude = -1.0;
  for (std::size_t k = 1; k < 2048; ++k) {
    std::complex<double> sum = 0.0;
    for (std::size_t n = 0; n < 4096; ++n) {
      sum += period[n] *
             std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * n) / 4096.0);
    }
    const double amplitude = 2.0 * std::abs(sum) / 4096.0;
    if (is_tone[k]) {
      if (tone_amplitude < 0.0) {
        tone_amplitude = amplitude;
      }
      EXPECT_NEAR(amplitude, tone_amplitude, 1e-9) << "bin " << k;
    } else {
      EXPECT_LT(amplitude, 1e-9) << "bin " << k;
    }
  }
  EXPECT_NEAR(tone_amplitude, 1.0 / static_cast<double>(e.tone_count()), 1e-12);
  // The next period is the same.
  for (std::size_t n = 0; n < 4096; ++n) {
    ASSERT_EQ(e.next(), period[n]) << n;
  }
}

TEST(Excitation, ThePrbsIsAMaximalLengthSequence) {
  for (unsigned order = 3; order <= 20; ++order) {
    const double bits = (1U << order) - 1.0;
    Excitation e;
    // One sample per bit (f_end 800 Hz at 2 kHz), and f_start that asks for exactly this order.
    const ExcitationConfig c{.kind = ExcitationKind::kPrbs,
                             .amplitude_N_m = 0.25,
                             .f_start_hz = 2000.0 / bits,
                             .f_end_hz = 800.0,
                             .duration_s = 2.0 * bits / 2000.0 + 0.01};
    ASSERT_EQ(e.configure(c), ExcitationStatus::kOk) << order;
    ASSERT_EQ(e.prbs_order(), order);
    ASSERT_EQ(e.prbs_divider(), 1U);
    const auto n = static_cast<std::size_t>(bits);
    std::vector<double> v(2 * n);
    for (double& x : v) {
      x = e.next();
    }
    std::size_t ones = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(v[i] == 0.25 || v[i] == -0.25);
      ones += v[i] > 0.0 ? 1U : 0U;
      ASSERT_EQ(v[i], v[i + n]) << "order " << order << " at " << i;  // period 2^n - 1
    }
    // An m-sequence has 2^(n-1) ones in its period; a shorter cycle would not.
    EXPECT_EQ(ones, std::size_t{1} << (order - 1)) << order;
  }
}

TEST(Excitation, ThePrbsHoldsEachBitForItsDivider) {
  Excitation e;
  ASSERT_EQ(e.configure({.kind = ExcitationKind::kPrbs,
                         .amplitude_N_m = 1.0,
                         .f_start_hz = 0.5,
                         .f_end_hz = 100.0,
                         .duration_s = 10.0}),
            ExcitationStatus::kOk);
  EXPECT_EQ(e.prbs_divider(), 8U);  // floor(2000 / 250)
  const std::vector<double> v = all_of(e);
  for (std::size_t i = 0; i + 8 <= v.size(); i += 8) {
    for (std::size_t j = 1; j < 8; ++j) {
      ASSERT_EQ(v[i + j], v[i]) << i;
    }
  }
  // The period (2^n - 1) x 8 samples lasts at least 1 / f_start = 2 s.
  EXPECT_GE(((1U << e.prbs_order()) - 1U) * 8U, 4000U);
}

TEST(Excitation, ItEndsAtZeroAndReplaysFromTheStart) {
  Excitation e;
  ASSERT_EQ(e.configure({.kind = ExcitationKind::kSweep,
                         .amplitude_N_m = 1.0,
                         .f_start_hz = 5.0,
                         .f_end_hz = 50.0,
                         .duration_s = 1.0,
                         .taper_s = 0.1}),
            ExcitationStatus::kOk);
  const std::vector<double> first = all_of(e);
  EXPECT_TRUE(e.done());
  EXPECT_EQ(e.next(), 0.0);
  EXPECT_LT(std::abs(first.back()), 1e-3);  // faded out
  e.restart();
  EXPECT_EQ(all_of(e), first);
  Excitation none;
  EXPECT_TRUE(none.done());
  EXPECT_EQ(none.next(), 0.0);
}

TEST(Excitation, BadConfigsAreRefusedAndTheOldOneKept) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Excitation e;
  const ExcitationConfig good{.amplitude_N_m = 1.0};
  ASSERT_EQ(e.configure(good), ExcitationStatus::kOk);
  struct Refused {
    ExcitationConfig c;
    ExcitationStatus want;
  };
  const Refused cases[] = {
      {{.amplitude_N_m = nan}, ExcitationStatus::kNotFinite},
      {{.amplitude_N_m = 0.0}, ExcitationStatus::kBadAmplitude},
      {{.amplitude_N_m = 1.0, .sample_rate_hz = -1.0}, ExcitationStatus::kBadSampleRate},
      {{.amplitude_N_m = 1.0, .f_start_hz = 0.0}, ExcitationStatus::kBadBand},
      {{.amplitude_N_m = 1.0, .f_start_hz = 50.0, .f_end_hz = 40.0}, ExcitationStatus::kBadBand},
      {{.amplitude_N_m = 1.0, .f_end_hz = 900.0}, ExcitationStatus::kBadBand},
      {{.amplitude_N_m = 1.0, .duration_s = 0.5}, ExcitationStatus::kBadDuration},  // < 1 / f0
      {{.amplitude_N_m = 1.0, .duration_s = 4000.0}, ExcitationStatus::kBadDuration},
      {{.amplitude_N_m = 1.0, .taper_s = 10.0}, ExcitationStatus::kBadTaper},
      {{.kind = ExcitationKind::kMultisine, .amplitude_N_m = 1.0, .period_samples = 1000},
       ExcitationStatus::kBadPeriod},
      {{.kind = ExcitationKind::kMultisine,
        .amplitude_N_m = 1.0,
        .f_start_hz = 0.1,
        .f_end_hz = 0.2,
        .duration_s = 20.0,
        .period_samples = 64},
       ExcitationStatus::kBadPeriod},  // no bin of the 31-Hz grid in band
  };
  for (const Refused& r : cases) {
    EXPECT_EQ(e.configure(r.c), r.want) << to_string(r.want);
    EXPECT_EQ(e.config().amplitude_N_m, 1.0);
  }
}

}  // namespace
}  // namespace gimbal::ctl
