// GimbalDynamics::kinematics against the estimator's chain_rates (eqs. 2.a, 2.c, 3.a) and
// against the time derivative of the rates (eq. 3.b).
#include <gtest/gtest.h>

#include "gimbal/estimator/frames.hpp"
#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

using test::Vec3;

void expect_near(const Vec3& a, const Vec3& b, double tol, int trial) {
  EXPECT_LT((a - b).norm(), tol) << "trial " << trial << "\n"
                                 << a.transpose() << "\n"
                                 << b.transpose();
}

TEST(GimbalKinematics, RatesAgreeWithEstimatorChainRatesForRandomStates) {
  const GimbalDynamics dyn(test::default_params());
  test::RandomPlantInputs rnd(17);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 w_b_0_b = rnd.vec(1.5);
    const est::JointAngles j{rnd.uniform(-3.0, 3.0), rnd.uniform(-3.0, 3.0),
                             rnd.uniform(-1.2, 1.2)};
    const est::JointRates jd{rnd.uniform(-2.0, 2.0), rnd.uniform(-2.0, 2.0),
                             rnd.uniform(-2.0, 2.0)};
    const est::ChainRates ref = est::chain_rates(w_b_0_b, j, jd);

    BaseMotion base = rnd.base();
    base.w_t_0_t_rad_s = ref.w_t_0_t;
    const GimbalState s{j.psi_m_rad, j.theta_m_rad, jd.psi_m_rad_s, jd.theta_m_rad_s};
    const GimbalKinematics k = dyn.kinematics(s, base);
    expect_near(k.w_a_0_a_rad_s, ref.w_a_0_a, 1e-14, trial);
    expect_near(k.w_m_0_m_rad_s, ref.w_m_0_m, 1e-14, trial);
  }
}

// alpha_m_0_m (in m) is the derivative of the components of w_m_0_m (w x w = 0), so it is
// checked by differencing w_m_0_m along q(t) = q + qd t + qdd t^2/2, w_t(t) = w_t + alpha_t t.
TEST(GimbalKinematics, AngularAccelerationIsTheDerivativeOfTheRate) {
  const GimbalDynamics dyn(test::default_params());
  test::RandomPlantInputs rnd(18);
  for (int trial = 0; trial < 200; ++trial) {
    const GimbalState s = rnd.state();
    const JointAccelerations qdd{rnd.uniform(-20.0, 20.0), rnd.uniform(-20.0, 20.0)};
    const BaseMotion base = rnd.base();
    auto w_m_at = [&](double t) {
      const GimbalState st{
          s.psi_m_rad + s.psi_m_rate_rad_s * t + 0.5 * qdd.psi_m_rad_s2 * t * t,
          s.theta_m_rad + s.theta_m_rate_rad_s * t + 0.5 * qdd.theta_m_rad_s2 * t * t,
          s.psi_m_rate_rad_s + qdd.psi_m_rad_s2 * t, s.theta_m_rate_rad_s + qdd.theta_m_rad_s2 * t};
      BaseMotion b = base;
      b.w_t_0_t_rad_s = base.w_t_0_t_rad_s + base.alpha_t_0_t_rad_s2 * t;
      return Vec3(dyn.kinematics(st, b).w_m_0_m_rad_s);
    };
    constexpr double h = 1e-4;
    const Vec3 numeric =
        (-w_m_at(2 * h) + 8.0 * w_m_at(h) - 8.0 * w_m_at(-h) + w_m_at(-2 * h)) / (12.0 * h);
    expect_near(dyn.kinematics(s, base, qdd).alpha_m_0_m_rad_s2, numeric, 1e-8, trial);
  }
}

TEST(GimbalKinematics, TorqueOverloadUsesTheForwardDynamics) {
  const GimbalDynamics dyn(test::default_params());
  test::RandomPlantInputs rnd(19);
  for (int trial = 0; trial < 50; ++trial) {
    const GimbalState s = rnd.state();
    const BaseMotion base = rnd.base();
    const JointTorques u = rnd.torques();
    const GimbalKinematics with_u = dyn.kinematics(s, base, u);
    const GimbalKinematics with_qdd = dyn.kinematics(s, base, dyn.accelerations(s, base, u));
    expect_near(with_u.alpha_m_0_m_rad_s2, with_qdd.alpha_m_0_m_rad_s2, 1e-15, trial);
    // The two-argument form leaves the joint accelerations out of alpha_m.
    const GimbalKinematics rates_only = dyn.kinematics(s, base);
    const GimbalKinematics zero_qdd = dyn.kinematics(s, base, JointAccelerations{});
    expect_near(rates_only.alpha_m_0_m_rad_s2, zero_qdd.alpha_m_0_m_rad_s2, 1e-15, trial);
  }
}

}  // namespace
}  // namespace gimbal::sim::plant
