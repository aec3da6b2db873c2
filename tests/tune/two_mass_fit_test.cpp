// fit_plant on a two-mass axis: a rotor (J_r = 0.02 kg m^2) driving the payload (J_p = 0.18)
// through a shaft whose stiffness and damping give a 150 Hz mode of damping 0.02
// (w^2 = k (1/J_r + 1/J_p), zeta = c / (2 w J_e), J_e = 1 / (1/J_r + 1/J_p)); the rate is the
// payload's (non-collocated), integrated with RK4 at 40 kHz and sampled at 2 kHz, the torque
// held per 2-kHz sample. At low frequency the axis is one body of J_r + J_p.
#include <gtest/gtest.h>

#include <cstdio>

#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/plant_fit.hpp"
#include "tune_simulation.hpp"

namespace gimbal::tune {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' simulation

TEST(FitPlant, TwoMassAxisHasOneResonance) {
  const TwoMass axis;
  const std::vector<double> u = white_noise(kRecord, 1.0, 21);
  const std::vector<double> y = simulate_two_mass(u, axis);
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  const auto fit = fit_plant(*r);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  const double total = axis.rotor_inertia + axis.payload_inertia;
  ASSERT_EQ(fit->resonances.size(), 1U);
  const Resonance& m = fit->resonances[0];
  std::printf(
      "[ figures  ] two-mass: J %+.2f %% of J_r + J_p, mode %.2f Hz (%+.2f %%), damping %.4f, "
      "delay %.3f samples, rms log error %.4f\n",
      100.0 * (fit->inertia_kg_m2 / total - 1.0), m.frequency_hz,
      100.0 * (m.frequency_hz / axis.mode_hz - 1.0), m.damping, fit->delay_s * kFs,
      fit->rms_log_error);
  EXPECT_NEAR(m.frequency_hz, axis.mode_hz, 0.03 * axis.mode_hz);
  EXPECT_NEAR(fit->inertia_kg_m2, total, 0.05 * total);
  // Not the payload alone (0.18, 10 % low) nor the rotor.
  EXPECT_GT(fit->inertia_kg_m2, 0.19);
  EXPECT_NEAR(m.damping, axis.mode_damping, 0.3 * axis.mode_damping);
  // The shaft's damping makes a zero at k / c = 3750 Hz, which the model has not: a few
  // hundredths of a sample of phase lead, so a delay near 0 (not the hold's half sample).
  EXPECT_NEAR(fit->delay_s, 0.0, 0.25 * kPeriod);
  EXPECT_LT(fit->rms_log_error, 0.05);
}

TEST(FitPlant, TwoMassAxisWithAResonanceLimitFitsTheRigidBodyOnly) {
  const TwoMass axis;
  const std::vector<double> u = white_noise(kRecord, 1.0, 22);
  const std::vector<double> y = simulate_two_mass(u, axis);
  const auto r = estimate_h1(u, y, kFs);
  ASSERT_TRUE(r.has_value()) << r.error();
  FitOptions o;
  o.max_resonances = 0;
  o.f_max_hz = 30.0;  // well below the mode: a rigid body (4 % stiffer at 30 Hz)
  const auto fit = fit_plant(*r, o);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  EXPECT_TRUE(fit->resonances.empty());
  EXPECT_NEAR(fit->inertia_kg_m2, axis.rotor_inertia + axis.payload_inertia, 0.05 * 0.2);
}

}  // namespace
}  // namespace gimbal::tune
