// estimate_h1 on the exactly discretized rigid axis (tune_simulation.hpp). Noise-free, it is the
// exact zero-order-hold transfer function wherever the coherence is near 1; with white noise on
// the rate the coherence falls but H1 is not biased by it (an H2 = S_yy / S_uy would read high
// by 1 / coherence).
//
// Two limits of Welch's method on this plant set the options. The Hann window smooths H over
// neighbouring bins, which for a 1/s response biases bin k by about 0.33 / k^2, and loses about
// as much coherence: at a coherence of 0.99 that bias alone is near 1 %. And the estimate varies
// by about sqrt((1 - coherence) / (2 segments)). So the 1 %-at-0.99 check uses short segments
// (many averages: only the window's bias is left), and at the default 4096 samples (57 averages)
// the same tolerances hold where the coherence exceeds 0.999.
#include "gimbal/tune/frequency_response.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' simulation

struct ExactMatch {
  std::size_t bins = 0;
  double worst_magnitude = 0.0;
  double worst_phase_deg = 0.0;
};

ExactMatch compare_with_exact_rigid(const FrequencyResponse& r, double min_coherence,
                                    std::size_t delay_samples) {
  ExactMatch m;
  for (std::size_t k = 0; k < r.h.size(); ++k) {
    if (r.coherence[k] > min_coherence) {
      const std::complex<double> truth =
          rigid_zoh_response(r.frequency_hz[k], kInertia, kFriction, delay_samples);
      m.worst_magnitude = std::max(m.worst_magnitude, magnitude_error(r.h[k], truth));
      m.worst_phase_deg = std::max(m.worst_phase_deg, phase_error_deg(r.h[k], truth));
      ++m.bins;
    }
  }
  return m;
}

TEST(EstimateH1, NoiseFreeRigidAxisIsTheExactZohResponse) {
  const std::vector<double> u = white_noise(kRecord, 1.0, 1);
  const std::vector<double> y = simulate_rigid(u, kInertia, kFriction, 0);

  const auto fine = estimate_h1(u, y, kFs);
  ASSERT_TRUE(fine.has_value()) << fine.error();
  ASSERT_EQ(fine->frequency_hz.size(), 2048U);
  EXPECT_EQ(fine->segments, 57U);  // 1 + (120000 - 4096) / 2048
  EXPECT_DOUBLE_EQ(fine->frequency_hz[0], kFs / 4096.0);
  EXPECT_DOUBLE_EQ(fine->frequency_hz.back(), kFs / 2.0);
  EXPECT_DOUBLE_EQ(fine->sample_rate_hz, kFs);
  const ExactMatch at_default = compare_with_exact_rigid(*fine, 0.999, 0);
  EXPECT_GT(at_default.bins, 2000U);
  EXPECT_LT(at_default.worst_magnitude, 0.01);
  EXPECT_LT(at_default.worst_phase_deg, 1.0);

  const auto many = estimate_h1(u, y, kFs, {.segment = 128, .overlap = 0.9});
  ASSERT_TRUE(many.has_value()) << many.error();
  const ExactMatch at_099 = compare_with_exact_rigid(*many, 0.99, 0);
  std::printf(
      "[ figures  ] noise-free H1: 4096 x 57: %zu bins coherence > 0.999, worst %.3f %% %.3f deg;"
      " 128 x %zu: %zu of %zu bins > 0.99, worst %.3f %% %.3f deg\n",
      at_default.bins, 100.0 * at_default.worst_magnitude, at_default.worst_phase_deg,
      many->segments, at_099.bins, many->h.size(), 100.0 * at_099.worst_magnitude,
      at_099.worst_phase_deg);
  EXPECT_GT(at_099.bins, 55U);  // of 64: all but the lowest, window-biased, bins
  EXPECT_LT(at_099.worst_magnitude, 0.01);
  EXPECT_LT(at_099.worst_phase_deg, 1.0);

  // White torque of unit variance: a one-sided PSD of 2 / fs.
  double psd_mean = 0.0;
  for (double p : fine->input_psd) {
    psd_mean += p / static_cast<double>(fine->input_psd.size());
  }
  EXPECT_NEAR(psd_mean, 2.0 / kFs, 0.03 * 2.0 / kFs);
}

TEST(EstimateH1, RandomBinaryTorqueAndThreeSamplesOfDelay) {
  const std::vector<double> u = random_binary(kRecord, 0.5, 2);
  const std::vector<double> y = simulate_rigid(u, kInertia, kFriction, 3);
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  const ExactMatch m = compare_with_exact_rigid(*r, 0.999, 3);
  EXPECT_GT(m.bins, 2000U);
  EXPECT_LT(m.worst_magnitude, 0.01);
  EXPECT_LT(m.worst_phase_deg, 1.0);
  // At 100 Hz: -90 deg of the body (less its friction's 0.15) and 3.5 samples of 18 deg (the
  // delay and the hold's half), -152.7 deg; a mistaken conjugate (S_uy for S_yu) reads +152.7.
  const std::size_t k100 = 203;  // 99.6 Hz
  const double f = r->frequency_hz[k100];
  const double w = 2.0 * std::numbers::pi * f;
  const double expected_deg =
      (-std::atan2(kInertia * w, kFriction) - 3.5 * w * kPeriod) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(std::arg(r->h[k100]) * 180.0 / std::numbers::pi, expected_deg, 1.0);
}

TEST(EstimateH1, OutputNoiseLowersTheCoherenceNotTheEstimate) {
  const std::vector<double> u = white_noise(kRecord, 1.0, 3);
  const std::vector<double> clean = simulate_rigid(u, kInertia, kFriction, 0);
  // A coherence of about 0.9 near 200 Hz: |H| = 1 / (J w) = 4.4e-3 there; sigma = |H| / 3.
  const std::vector<double> y = plus(clean, white_noise(kRecord, 1.5e-3, 4));
  const WelchOptions o{.segment = 256, .overlap = 0.75};  // 1872 averages
  const auto noisy = estimate_h1(u, y, kFs, o);
  const auto reference = estimate_h1(u, clean, kFs, o);
  ASSERT_TRUE(noisy.has_value()) << noisy.error();
  ASSERT_TRUE(reference.has_value()) << reference.error();
  std::size_t band = 0;
  double worst = 0.0;
  double worst_exact = 0.0;
  std::complex<double> ratio_sum = 0.0;
  for (std::size_t k = 0; k < noisy->h.size(); ++k) {
    if (noisy->coherence[k] <= 0.9) {
      continue;
    }
    // Against the noise-free estimate of the same record (the window's bias is common to both)
    // and, where that is itself exact (coherence > 0.99), against the exact response.
    const std::complex<double> ratio = noisy->h[k] / reference->h[k];
    worst = std::max(worst, std::abs(ratio - 1.0));
    if (reference->coherence[k] > 0.99) {
      const std::complex<double> truth =
          rigid_zoh_response(noisy->frequency_hz[k], kInertia, kFriction, 0);
      worst_exact = std::max(worst_exact, std::abs(noisy->h[k] / truth - 1.0));
    }
    ratio_sum += ratio;
    ++band;
  }
  const std::complex<double> mean_ratio = ratio_sum / static_cast<double>(band);
  std::printf(
      "[ figures  ] noisy H1: %zu bins coherence > 0.9, worst %.2f %% (exact: %.2f %%), mean "
      "ratio %.4f%+.4fj\n",
      band, 100.0 * worst, 100.0 * worst_exact, mean_ratio.real(), mean_ratio.imag());
  EXPECT_LT(*std::min_element(noisy->coherence.begin(), noisy->coherence.end()), 0.5);
  EXPECT_GT(band, 15U);
  EXPECT_LT(worst, 0.03);
  EXPECT_LT(worst_exact, 0.03);
  // An H2 would read 1 / coherence, several per cent high on average over this band.
  EXPECT_LT(std::abs(mean_ratio - 1.0), 0.005);
}

}  // namespace
}  // namespace gimbal::tune
