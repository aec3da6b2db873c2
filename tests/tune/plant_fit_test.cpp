// fit_plant on the rigid axis (J = 0.18 kg m^2, b = 0.3 N m s/rad, 60 s of white torque at
// 2 kHz): the fit models the hold and the sampler (plant_fit.hpp), so that J is not biased by the
// hold's magnitude and the delay it reports is the delay beyond the hold: 0 for a rate sample
// that is the first to see the torque held from the sample before, k samples for k more. A
// continuous-only fit would read about half a sample more.
#include "gimbal/tune/plant_fit.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "gimbal/tune/frequency_response.hpp"
#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' simulation

struct TimedFit {
  std::expected<PlantFit, std::string> fit;
  double milliseconds;
};

TimedFit identify_rigid(std::size_t delay_samples, double noise_sigma, std::uint64_t seed) {
  const std::vector<double> u = white_noise(kRecord, 1.0, seed);
  std::vector<double> y = simulate_rigid(u, kInertia, kFriction, delay_samples);
  if (noise_sigma > 0.0) {
    y = plus(y, white_noise(kRecord, noise_sigma, seed + 1000));
  }
  const auto start = std::chrono::steady_clock::now();
  const auto r = estimate_h1(u, y, kFs);
  if (!r) {
    return {std::unexpected(r.error()), 0.0};
  }
  auto fit = fit_plant(*r);
  const auto stop = std::chrono::steady_clock::now();
  return {std::move(fit), std::chrono::duration<double, std::milli>(stop - start).count()};
}

void print_rigid_fit(const char* what, const TimedFit& t) {
  const PlantFit& f = *t.fit;
  std::printf(
      "[ figures  ] %s: J %+.3f %%, b %+.2f %%, delay %.3f samples, %zu resonances, rms log "
      "error %.4f over %zu bins; estimate_h1 + fit_plant %.1f ms\n",
      what, 100.0 * (f.inertia_kg_m2 / kInertia - 1.0),
      100.0 * (f.friction_N_m_s_rad / kFriction - 1.0), f.delay_s * kFs, f.resonances.size(),
      f.rms_log_error, f.bins_used, t.milliseconds);
}

TEST(FitPlant, NoiseFreeRigidAxis) {
  const TimedFit t = identify_rigid(0, 0.0, 11);
  ASSERT_TRUE(t.fit.has_value()) << t.fit.error();
  print_rigid_fit("rigid, noise-free", t);
  const PlantFit& f = *t.fit;
  EXPECT_NEAR(f.inertia_kg_m2, kInertia, 0.01 * kInertia);
  EXPECT_NEAR(f.friction_N_m_s_rad, kFriction, 0.10 * kFriction);
  EXPECT_NEAR(f.delay_s, 0.0, kPeriod);
  EXPECT_TRUE(f.resonances.empty());
  EXPECT_DOUBLE_EQ(f.sample_rate_hz, kFs);
  EXPECT_LT(f.rms_log_error, 0.01);
  EXPECT_GT(f.bins_used, 1800U);  // 1 .. 900 Hz
}

TEST(FitPlant, DelayIsTheDelayBeyondTheHold) {
  const TimedFit t = identify_rigid(2, 0.0, 12);
  ASSERT_TRUE(t.fit.has_value()) << t.fit.error();
  print_rigid_fit("rigid, 2 samples of delay", t);
  // Within a tenth of a sample: a fit that took the hold for delay would read 2.5.
  EXPECT_NEAR(t.fit->delay_s, 2.0 * kPeriod, 0.1 * kPeriod);
  EXPECT_NEAR(t.fit->inertia_kg_m2, kInertia, 0.01 * kInertia);
  // The sampled model is what was fitted: it matches the exact response, the continuous one
  // differs near Nyquist by the hold (1 / sinc(w T / 2): 8.9 % at 0.45 fs).
  const std::complex<double> exact = rigid_zoh_response(900.0, kInertia, kFriction, 2);
  EXPECT_LT(magnitude_error(evaluate_sampled(*t.fit, 900.0), exact), 0.005);
  EXPECT_GT(magnitude_error(evaluate(*t.fit, 900.0), exact), 0.06);
}

TEST(FitPlant, FractionalDelay) {
  // 1.3 samples: the torque reaches the axis 26 of 20 parts of a sample after it is held.
  const std::vector<double> u = white_noise(kRecord, 1.0, 14);
  const std::vector<double> y = simulate_rigid_substeps(u, kInertia, kFriction, 26, 20);
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  const auto fit = fit_plant(*r);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  std::printf("[ figures  ] rigid, 1.3 samples of delay: J %+.3f %%, delay %.3f samples\n",
              100.0 * (fit->inertia_kg_m2 / kInertia - 1.0), fit->delay_s * kFs);
  EXPECT_NEAR(fit->delay_s, 1.3 * kPeriod, 0.05 * kPeriod);
  EXPECT_NEAR(fit->inertia_kg_m2, kInertia, 0.01 * kInertia);
  // The sampled model is the simulation's response: within 0.5 % up to 0.45 fs where the
  // estimate is exact (coherence > 0.999).
  for (std::size_t k = 0; k < r->h.size() && r->frequency_hz[k] <= 900.0; ++k) {
    if (r->coherence[k] > 0.999) {
      EXPECT_LT(std::abs(evaluate_sampled(*fit, r->frequency_hz[k]) / r->h[k] - 1.0), 0.005)
          << r->frequency_hz[k] << " Hz";
    }
  }
}

TEST(FitPlant, NoisyRigidAxisWithDelay) {
  const TimedFit t = identify_rigid(4, 1.5e-3, 13);
  ASSERT_TRUE(t.fit.has_value()) << t.fit.error();
  print_rigid_fit("rigid, noisy, 4 samples of delay", t);
  const PlantFit& f = *t.fit;
  EXPECT_NEAR(f.inertia_kg_m2, kInertia, 0.05 * kInertia);
  EXPECT_NEAR(f.delay_s, 4.0 * kPeriod, kPeriod);
  EXPECT_TRUE(f.resonances.empty());
  EXPECT_LT(f.bins_used, 1000U);  // the noise took the upper half of the band
}

TEST(FitPlant, EvaluateIsTheModelsFormula) {
  const PlantFit f{0.2, 0.5, 0.001, {{150.0, 0.05}}, 0.0, 0, 2000.0};
  const double w = 2.0 * std::numbers::pi * 40.0;
  const std::complex<double> s(0.0, w);
  const double wr = 2.0 * std::numbers::pi * 150.0;
  const std::complex<double> expected =
      std::exp(-s * 0.001) / (0.2 * s + 0.5) * wr * wr / (s * s + 2.0 * 0.05 * wr * s + wr * wr);
  EXPECT_LT(std::abs(evaluate(f, 40.0) / expected - 1.0), 1e-12);
  // Far below Nyquist the hold is half a sample of delay and little else.
  const std::complex<double> half_sample = std::exp(-s * 0.5 / 2000.0);
  EXPECT_LT(std::abs(evaluate_sampled(f, 40.0) / (expected * half_sample) - 1.0), 2e-3);
}

}  // namespace
}  // namespace gimbal::tune
