// The two-mass drive train: energy, the mode's frequency and damping, and a rigid drive train
// that is the paper's plant bit for bit.
#include "gimbal/plant/drive_train.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gimbal/plant/integrator.hpp"
#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

constexpr double kRotor_kg_m2 = 0.02;

/// A 150-Hz elevation mode, damping zeta, on the joint inertia at theta_m = 0.
DriveTrain elevation_mode(const GimbalDynamics& dyn, double zeta) {
  DriveTrain d;
  d.elevation = for_mode(150.0, zeta, kRotor_kg_m2, dyn.mass_matrix_kg_m2(0.0)(1, 1));
  return d;
}

// Both axes flexible, no friction, no shaft damping, on a tilted fixed base: gimbal, rotors and
// shafts together conserve energy. RK4's own loss, ~(w h)^6 / 72 of the modes' energy per
// step, is what is left: a model error would not shrink with the step.
TEST(DriveTrain, FrictionlessGimbalWithTwoFlexibleShaftsConservesEnergy) {
  const GimbalDynamics dyn(test::without_friction(test::exaggerated_params()));
  DriveTrain d;
  d.azimuth = for_mode(120.0, 0.0, kRotor_kg_m2, dyn.mass_matrix_kg_m2(0.2)(0, 0));
  d.elevation = for_mode(150.0, 0.0, kRotor_kg_m2, dyn.mass_matrix_kg_m2(0.2)(1, 1));
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  PlantState s{{0.3, 0.2, 1.0, 0.7}, {{1e-3, -2e-3}, {0.5, -0.3}}};
  const double e0 = mechanical_energy_fixed_base_J(dyn, d, s, base);
  const double k0 = e0 - mechanical_energy_fixed_base_J(
                             dyn, d, {{0.3, 0.2, 0.0, 0.0}, {{1e-3, -2e-3}, {-1.0, -0.7}}}, base);
  auto worst_over_half_a_second = [&](double h) {
    PlantState x = s;
    double worst = 0.0;
    for (int i = 0; i < static_cast<int>(0.5 / h); ++i) {
      x = rk4_step(dyn, d, x, i * h, h, JointTorques{}, base_at);
      worst = std::max(worst, std::abs(mechanical_energy_fixed_base_J(dyn, d, x, base) - e0));
    }
    EXPECT_GT(std::abs(x.drive.twist_rad[1]), 0.0);  // the shafts did move
    return worst / k0;
  };
  const double at_20_khz = worst_over_half_a_second(1.0 / 20000.0);
  const double at_40_khz = worst_over_half_a_second(1.0 / 40000.0);
  EXPECT_LT(at_40_khz, 1e-8);
  EXPECT_GT(at_20_khz / at_40_khz, 30.0);  // RK4's h^5 loss over a fixed time: 32
}

// With shaft damping and joint friction the energy only falls.
TEST(DriveTrain, DampedShaftsOnlyLoseEnergy) {
  const GimbalDynamics dyn(test::exaggerated_params());
  const DriveTrain d = elevation_mode(dyn, 0.05);
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  PlantState s{{0.3, 0.2, 1.0, 0.7}, {{0.0, 2e-3}, {0.0, 0.0}}};
  double e = mechanical_energy_fixed_base_J(dyn, d, s, base);
  const double h = 1.0 / 40000.0;
  for (int i = 0; i < 20000; ++i) {
    s = rk4_step(dyn, d, s, i * h, h, JointTorques{}, base_at);
    const double next = mechanical_energy_fixed_base_J(dyn, d, s, base);
    ASSERT_LE(next, e + 1e-12) << i;
    e = next;
  }
}

/// The twist's free oscillation from an initial twist: its frequency (from the zero crossings)
/// and its damping ratio (from the log decrement of successive peaks).
struct FreeMode {
  double frequency_hz = 0.0;
  double zeta = 0.0;
};
FreeMode free_elevation_mode(double zeta, double h_s) {
  const GimbalDynamics dyn(test::without_friction(test::balanced_symmetric_params()));
  const DriveTrain d = elevation_mode(dyn, zeta);
  const BaseMotion base;  // level, fixed: gravity along the azimuth axis
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  PlantState s{{0.0, 0.0, 0.0, 0.0}, {{0.0, 1e-4}, {0.0, 0.0}}};
  std::vector<double> crossings;
  std::vector<double> peaks;
  double prev = s.drive.twist_rad[1];
  double prev_rate = 0.0;
  const int n = static_cast<int>(0.2 / h_s);
  for (int i = 0; i < n; ++i) {
    s = rk4_step(dyn, d, s, i * h_s, h_s, JointTorques{}, base_at);
    const double x = s.drive.twist_rad[1];
    if ((prev < 0.0) != (x < 0.0)) {
      crossings.push_back((i + prev / (prev - x)) * h_s);
    }
    const double rate = s.drive.twist_rate_rad_s[1];
    if (prev_rate > 0.0 && rate <= 0.0) {
      peaks.push_back(x);
    }
    prev = x;
    prev_rate = rate;
  }
  FreeMode m;
  m.frequency_hz =
      0.5 * static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  const double delta =
      std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  m.zeta = delta / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + delta * delta);
  return m;
}

TEST(DriveTrain, TheModeRingsAtItsFrequencyWithItsDamping) {
  const FreeMode m = free_elevation_mode(0.02, 1.0 / 40000.0);
  // The damped frequency, 150 sqrt(1 - 0.02^2) = 149.97 Hz.
  EXPECT_NEAR(m.frequency_hz, 150.0 * std::sqrt(1.0 - 0.0004), 0.15);
  EXPECT_NEAR(m.zeta, 0.02, 0.0005);
}

// At the 2-kHz inner rate (w h = 0.47, the world's default plant step) RK4 keeps the mode: its
// own damping is ~(w h)^5 / 144 per radian, 1.6e-4, and its frequency error ~(w h)^4 / 120,
// 4e-4. The sampled peaks are 13 per cycle, so the decrement is read to about 1e-4.
TEST(DriveTrain, AtTheInnerRateTheModeIsKept) {
  const FreeMode m = free_elevation_mode(0.02, 1.0 / 2000.0);
  EXPECT_NEAR(m.frequency_hz, 150.0 * std::sqrt(1.0 - 0.0004), 0.15);
  EXPECT_NEAR(m.zeta, 0.02, 0.001);
}

TEST(DriveTrain, ARigidDriveTrainIsThePlainPlantBitForBit) {
  const GimbalDynamics dyn(test::exaggerated_params());
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  GimbalState plain{0.3, 0.2, 1.0, 0.7};
  PlantState with{plain, {}};
  const JointTorques u{0.4, -0.2};
  for (int i = 0; i < 2000; ++i) {
    plain = rk4_step(dyn, plain, i * 5e-4, 5e-4, u, base_at);
    with = rk4_step(dyn, DriveTrain{}, with, i * 5e-4, 5e-4, u, base_at);
    ASSERT_EQ(plain.psi_m_rad, with.gimbal.psi_m_rad) << i;
    ASSERT_EQ(plain.theta_m_rate_rad_s, with.gimbal.theta_m_rate_rad_s) << i;
  }
}

TEST(DriveTrain, ForModeGivesTheModeBack) {
  const TorsionalMode m = for_mode(150.0, 0.02, 0.02, 0.18);
  EXPECT_NEAR(mode_frequency_hz(m, 0.18), 150.0, 1e-9);
  const double j_e = 1.0 / (1.0 / 0.02 + 1.0 / 0.18);
  EXPECT_NEAR(m.damping_N_m_s_rad / (2.0 * 2.0 * std::numbers::pi * 150.0 * j_e), 0.02, 1e-12);
}

}  // namespace
}  // namespace gimbal::sim::plant
