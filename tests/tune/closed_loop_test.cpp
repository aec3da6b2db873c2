// estimate_from_excitation on the rigid axis under a PI rate loop: the excitation r is added
// to the controller's torque, and the rate fed back is measured with white noise. The noise
// reaches the torque through the controller, so a plain H1 from u to y is biased (towards
// -1 / C where the noise dominates u); G = S_yr / S_ur is not, and S = S_ur / S_rr is the
// input sensitivity 1 / (1 + C G).
//
// The loop (per sample, the controller reading the rate sample n and its torque held over
// sample n): e = -y_meas, i += Ki T e, u = Kp e + i + r, so C(z) = Kp + Ki T / (1 - z^-1); with
// Kp = 22.6 N m s/rad and the PI zero at 4 Hz the crossover is near 20 Hz.
//
// G is only as good as the lower of the coherence of y against r and that of u against r
// (where the fed-back noise dominates u, at low frequency, the latter): the checks use the
// bins where both exceed 0.9. To hold per bin at that coherence (a spread of
// sqrt((1 - 0.9) / (2 n)) per bin), the record is 10 minutes long, in 2048-sample segments
// overlapping by 3/4 (2300 averages).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/plant_fit.hpp"
#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' simulation

constexpr double kKp = 22.6;
constexpr double kKi = kKp * 2.0 * std::numbers::pi * 4.0;

struct LoopRecord {
  std::vector<double> r, u, y;
};

LoopRecord run_pi_loop(std::size_t samples, double noise_sigma, std::uint64_t seed) {
  LoopRecord rec{white_noise(samples, 1.0, seed), std::vector<double>(samples),
                 std::vector<double>(samples)};
  const std::vector<double> noise = white_noise(samples, noise_sigma, seed + 1);
  const double a = std::exp(-kFriction * kPeriod / kInertia);
  const double g = (1.0 - a) / kFriction;
  double w = 0.0;
  double integral = 0.0;
  for (std::size_t n = 0; n < samples; ++n) {
    rec.y[n] = w + noise[n];
    const double e = -rec.y[n];
    integral += kKi * kPeriod * e;
    rec.u[n] = kKp * e + integral + rec.r[n];
    w = a * w + g * rec.u[n];
  }
  return rec;
}

std::complex<double> pi_controller(double f_hz) {
  const std::complex<double> z =
      std::exp(std::complex<double>(0.0, 2.0 * std::numbers::pi * f_hz * kPeriod));
  return kKp + kKi * kPeriod / (1.0 - 1.0 / z);
}

TEST(EstimateFromExcitation, RecoversThePlantAndTheInputSensitivity) {
  const LoopRecord rec = run_pi_loop(600 * 2000, 0.002, 31);
  const auto e =
      estimate_from_excitation(rec.r, rec.u, rec.y, kFs, {.segment = 2048, .overlap = 0.75});
  ASSERT_TRUE(e.has_value()) << e.error();
  std::size_t band = 0;
  double worst_g = 0.0;
  double worst_s = 0.0;
  double f_lo = 0.0;
  double f_hi = 0.0;
  for (std::size_t k = 0; k < e->plant.h.size(); ++k) {
    if (std::min(e->plant.coherence[k], e->input_coherence[k]) <= 0.9) {
      continue;
    }
    const double f = e->plant.frequency_hz[k];
    const std::complex<double> g = rigid_zoh_response(f, kInertia, kFriction, 0);
    const std::complex<double> s = 1.0 / (1.0 + pi_controller(f) * g);
    worst_g = std::max(worst_g, std::abs(e->plant.h[k] / g - 1.0));
    worst_s = std::max(worst_s, std::abs(e->input_sensitivity[k] / s - 1.0));
    f_lo = band == 0 ? f : f_lo;
    f_hi = f;
    ++band;
  }
  std::printf(
      "[ figures  ] closed loop: %zu bins %.1f .. %.1f Hz with both coherences > 0.9: G worst "
      "%.2f %%, S worst %.2f %%\n",
      band, f_lo, f_hi, 100.0 * worst_g, 100.0 * worst_s);
  EXPECT_GT(band, 100U);
  EXPECT_LT(f_lo, 5.0);    // below the PI zero
  EXPECT_GT(f_hi, 100.0);  // five times the crossover
  EXPECT_LT(worst_g, 0.03);
  EXPECT_LT(worst_s, 0.05);

  // The plant fitted from the closed-loop estimate.
  const auto fit = fit_plant(e->plant);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  std::printf("[ figures  ] closed loop fit: J %+.2f %%, delay %.3f samples\n",
              100.0 * (fit->inertia_kg_m2 / kInertia - 1.0), fit->delay_s * kFs);
  EXPECT_NEAR(fit->inertia_kg_m2, kInertia, 0.05 * kInertia);
  EXPECT_NEAR(fit->delay_s, 0.0, kPeriod);
}

TEST(EstimateFromExcitation, PlainH1OnClosedLoopDataIsBiasedByTheFedBackNoise) {
  // Ten times the noise: at 2 Hz the controller's gain (about 50) makes its noise torque as
  // large as the excitation, so the coherence of u against r is about 0.5 there; 5 minutes.
  const LoopRecord rec = run_pi_loop(300 * 2000, 0.02, 32);
  const auto e = estimate_from_excitation(rec.r, rec.u, rec.y, kFs);
  const auto naive = estimate_h1(rec.u, rec.y, kFs);
  ASSERT_TRUE(e.has_value()) << e.error();
  ASSERT_TRUE(naive.has_value()) << naive.error();
  double naive_low = 0.0;
  double excitation_low = 0.0;
  std::size_t bins = 0;
  for (std::size_t k = 0; k < naive->h.size() && naive->frequency_hz[k] <= 3.0; ++k) {
    if (naive->frequency_hz[k] < 1.5) {
      continue;
    }
    const std::complex<double> g =
        rigid_zoh_response(naive->frequency_hz[k], kInertia, kFriction, 0);
    naive_low += std::abs(naive->h[k] / g - 1.0);
    excitation_low += std::abs(e->plant.h[k] / g - 1.0);
    ++bins;
  }
  naive_low /= static_cast<double>(bins);
  excitation_low /= static_cast<double>(bins);
  std::printf("[ figures  ] 1.5 .. 3 Hz, noisy loop: plain H1 off by %.1f %%, G by %.1f %%\n",
              100.0 * naive_low, 100.0 * excitation_low);
  EXPECT_GT(naive_low, 0.2);
  EXPECT_LT(excitation_low, 0.1);
}

}  // namespace
}  // namespace gimbal::tune
