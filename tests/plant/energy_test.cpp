// Energy of the free gimbal on a fixed base, integrated with RK4 at the inner-loop rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gimbal/plant/integrator.hpp"
#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

constexpr double kStep_s = 1.0 / 2000.0;

double kinetic_energy_J(const GimbalDynamics& dyn, const GimbalState& s, const BaseMotion& b) {
  return dyn.mechanical_energy_fixed_base_J(s, b) -
         dyn.mechanical_energy_fixed_base_J({s.psi_m_rad, s.theta_m_rad, 0.0, 0.0}, b);
}

// Parameters: exaggerated_params() (centimetre CG offsets, point m off the azimuth axis,
// products of inertia), friction removed. With the defaults point m sits on the azimuth axis
// and the centripetal terms of f_m and f_Gm do no work on a fixed base, so a wrong sign there
// would go unseen.
//
// Checked in scratch builds (largest |E - E0| over the 10 s, relative to the initial kinetic
// energy; the energy is not normalised by E0, whose potential part depends on the arbitrary
// reference point t): correct plant 1e-12 (rounding); w_m x (thd y) of alpha_m negated 0.38;
// w x (w x r) of f_Gm or of f_m negated 0.14 / 0.10; the elevation reaction C_a_m N_m left
// out of the azimuth balance 1.2. The bound 1e-10 fails for each. The gyroscopic terms
// w x J w cannot be caught by any energy test: they do no work (w . (w x J w) = 0), and their
// sign flips leave the energy at 1e-12; the Euler-Lagrange test (lagrange_test.cpp) catches
// them.
TEST(GimbalEnergy, FrictionlessFreeGimbalConservesEnergyOver10sAt2kHz) {
  const GimbalDynamics dyn(test::without_friction(test::exaggerated_params()));
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  GimbalState s{0.3, 0.2, 1.0, 0.7};
  const double e0_J = dyn.mechanical_energy_fixed_base_J(s, base);
  const double k0_J = kinetic_energy_J(dyn, s, base);
  double max_rel_change = 0.0;
  double k_min_J = k0_J;
  double k_max_J = k0_J;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    s = rk4_step(dyn, s, i * kStep_s, kStep_s, JointTorques{}, base_at);
    const double e_J = dyn.mechanical_energy_fixed_base_J(s, base);
    max_rel_change = std::max(max_rel_change, std::abs(e_J - e0_J) / k0_J);
    const double k_J = kinetic_energy_J(dyn, s, base);
    k_min_J = std::min(k_min_J, k_J);
    k_max_J = std::max(k_max_J, k_J);
  }
  EXPECT_LT(max_rel_change, 1e-10);
  // The check means something only if gravity and the coupling exchange energy on the way.
  EXPECT_GT((k_max_J - k_min_J) / k0_J, 0.05);
}

TEST(GimbalEnergy, WithFrictionEnergyDecreasesMonotonically) {
  const GimbalDynamics dyn(test::exaggerated_params());
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  GimbalState s{0.3, 0.2, 1.0, 0.7};
  const double e0_J = dyn.mechanical_energy_fixed_base_J(s, base);
  double e_prev_J = e0_J;
  int increases = 0;
  for (int i = 0; i < 6000; ++i) {  // 3 s, a few azimuth time constants
    s = rk4_step(dyn, s, i * kStep_s, kStep_s, JointTorques{}, base_at);
    const double e_J = dyn.mechanical_energy_fixed_base_J(s, base);
    if (!(e_J < e_prev_J)) {
      ++increases;
    }
    e_prev_J = e_J;
  }
  EXPECT_EQ(increases, 0);
  EXPECT_LT(e_prev_J, e0_J - 0.5 * kinetic_energy_J(dyn, {0.3, 0.2, 1.0, 0.7}, base));
}

// dE/dt = -b_a psid^2 - b_e thd^2: the energy lost over the run equals the friction work,
// integrated here with the trapezoidal rule on the step-end states.
TEST(GimbalEnergy, EnergyLostEqualsFrictionWork) {
  const ctl::GimbalParams p = test::exaggerated_params();
  const GimbalDynamics dyn(p);
  const BaseMotion base = test::tilted_fixed_base();
  auto base_at = [&base](double) -> const BaseMotion& { return base; };
  auto friction_power_W = [&p](const GimbalState& st) {
    return p.b_a_N_m_s_rad * st.psi_m_rate_rad_s * st.psi_m_rate_rad_s +
           p.b_e_N_m_s_rad * st.theta_m_rate_rad_s * st.theta_m_rate_rad_s;
  };
  GimbalState s{0.3, 0.2, 1.0, 0.7};
  const double e0_J = dyn.mechanical_energy_fixed_base_J(s, base);
  double work_J = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const GimbalState next = rk4_step(dyn, s, i * kStep_s, kStep_s, JointTorques{}, base_at);
    work_J += 0.5 * kStep_s * (friction_power_W(s) + friction_power_W(next));
    s = next;
  }
  const double lost_J = e0_J - dyn.mechanical_energy_fixed_base_J(s, base);
  EXPECT_NEAR(lost_J, work_J, 1e-6 * work_J);
}

}  // namespace
}  // namespace gimbal::sim::plant
