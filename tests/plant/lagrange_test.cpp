// The Newton-Euler plant against an independent Euler-Lagrange formulation written in the
// inertial frame, on a base that translates and rotates arbitrarily (every term of eqs. 2-3,
// 7-11 and 27 contributes), and the inverse dynamics against the forward dynamics.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"

namespace gimbal::sim::plant {
namespace {

using test::Mat3;
using test::Vec3;

// Base trajectory: Euler angles (roll, pitch, yaw) and the position of point t in n, both
// quadratic in time. C_n_t = R3(yaw) R2(pitch) R1(roll); w_t_0_t = E(roll, pitch) euler_dot.
struct BaseTrajectory {
  Vec3 euler0, euler_rate, euler_acc;
  Vec3 p0_n, v0_n, a0_n;

  Vec3 euler(double t) const { return euler0 + euler_rate * t + 0.5 * euler_acc * t * t; }
  Mat3 C_n_t(double t) const {
    const Vec3 e = euler(t);
    return est::C_n_b_from_euler(e.x(), e.y(), e.z());
  }
  Vec3 w_t_0_t(double t) const {
    const Vec3 e = euler(t);
    return est::euler_rate_matrix(e.x(), e.y()) * (euler_rate + euler_acc * t);
  }
  Vec3 p_n(double t) const { return p0_n + v0_n * t + 0.5 * a0_n * t * t; }
  Vec3 v_n(double t) const { return v0_n + a0_n * t; }

  /// What the plant is told at t = 0 (alpha by a central difference of the exact rate).
  BaseMotion motion_at_zero() const {
    constexpr double h = 1e-5;
    BaseMotion b;
    b.C_n_t = C_n_t(0.0);
    b.w_t_0_t_rad_s = w_t_0_t(0.0);
    b.alpha_t_0_t_rad_s2 = (w_t_0_t(h) - w_t_0_t(-h)) / (2.0 * h);
    b.a_t_0_t_m_s2 = b.C_n_t.transpose() * a0_n;
    return b;
  }
};

using Q = Eigen::Vector2d;

// L = T - V in inertial components, with nothing shared with the plant's recursion.
double lagrangian(const ctl::GimbalParams& p, const BaseTrajectory& base, const Q& q, const Q& qd,
                  double t) {
  const Mat3 C_n_t = base.C_n_t(t);
  const Mat3 C_n_a = C_n_t * est::R3(q(0));
  const Mat3 C_n_m = C_n_a * est::R2(q(1));
  const Vec3 w_t = C_n_t * base.w_t_0_t(t);
  const Vec3 w_a = w_t + qd(0) * C_n_a.col(2);
  const Vec3 w_m = w_a + qd(1) * C_n_m.col(1);
  const Vec3 r_a = C_n_t * p.r_a_t_t_m;
  const Vec3 r_Ga = C_n_a * p.r_Ga_a_a_m;
  const Vec3 r_m = C_n_a * p.r_m_a_a_m;
  const Vec3 r_Gm = C_n_m * p.r_Gm_m_m_m;
  const Vec3 v_a = base.v_n(t) + w_t.cross(r_a);
  const Vec3 v_Ga = v_a + w_a.cross(r_Ga);
  const Vec3 v_Gm = v_a + w_a.cross(r_m) + w_m.cross(r_Gm);
  const double kinetic = 0.5 * (p.m_a_kg * v_Ga.squaredNorm() + p.m_m_kg * v_Gm.squaredNorm() +
                                w_a.dot(C_n_a * p.J_Ga_a_kg_m2 * C_n_a.transpose() * w_a) +
                                w_m.dot(C_n_m * p.J_Gm_m_kg_m2 * C_n_m.transpose() * w_m));
  const Vec3 p_a = base.p_n(t) + r_a;
  const double potential =
      -p.g_m_s2 * (p.m_a_kg * (p_a + r_Ga).z() + p.m_m_kg * (p_a + r_m + r_Gm).z());
  return kinetic - potential;
}

// 4th-order central difference of f(x) at 0: (-f(2h) + 8 f(h) - 8 f(-h) + f(-2h)) / 12h.
template <typename F>
double derivative(F&& f, double h) {
  return (-f(2.0 * h) + 8.0 * f(h) - 8.0 * f(-h) + f(-2.0 * h)) / (12.0 * h);
}

// Generalized forces d/dt dL/dqd - dL/dq at t = 0 along q(t) = q + qd t + qdd t^2 / 2.
Q euler_lagrange_forces(const ctl::GimbalParams& p, const BaseTrajectory& base,
                        const GimbalState& s, const JointAccelerations& acc) {
  const Q q0(s.psi_m_rad, s.theta_m_rad);
  const Q qd0(s.psi_m_rate_rad_s, s.theta_m_rate_rad_s);
  const Q qdd(acc.psi_m_rad_s2, acc.theta_m_rad_s2);
  Q forces;
  for (int j = 0; j < 2; ++j) {
    const Q e = Q::Unit(j);
    // T is quadratic in qd, so this difference is exact up to rounding for any step.
    auto momentum = [&](double t) {
      const Q q = q0 + qd0 * t + 0.5 * qdd * t * t;
      const Q qd = qd0 + qdd * t;
      constexpr double d = 1e-2;
      return (lagrangian(p, base, q, qd + d * e, t) - lagrangian(p, base, q, qd - d * e, t)) /
             (2.0 * d);
    };
    auto lagrangian_along_q = [&](double dq) { return lagrangian(p, base, q0 + dq * e, qd0, 0.0); };
    forces(j) = derivative(momentum, 1e-3) - derivative(lagrangian_along_q, 1e-3);
  }
  return forces;
}

BaseTrajectory random_trajectory(test::RandomPlantInputs& rnd) {
  return {Vec3(rnd.uniform(-0.4, 0.4), rnd.uniform(-0.4, 0.4), rnd.uniform(-3.0, 3.0)),
          rnd.vec(1.0),
          rnd.vec(4.0),
          rnd.vec(1.0),
          rnd.vec(2.0),
          rnd.vec(4.0)};
}

TEST(GimbalLagrange, AccelerationsSatisfyEulerLagrangeOnAMovingBase) {
  const ctl::GimbalParams p = test::exaggerated_params();
  const GimbalDynamics dyn(p);
  test::RandomPlantInputs rnd(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const BaseTrajectory base = random_trajectory(rnd);
    const GimbalState s = rnd.state();
    const JointTorques u = rnd.torques();
    const JointAccelerations qdd = dyn.accelerations(s, base.motion_at_zero(), u);
    const Q el = euler_lagrange_forces(p, base, s, qdd);
    // Generalized forces are the motor torques minus the viscous friction.
    EXPECT_NEAR(el(0), u.tau_a_N_m - p.b_a_N_m_s_rad * s.psi_m_rate_rad_s, 1e-6) << trial;
    EXPECT_NEAR(el(1), u.tau_e_N_m - p.b_e_N_m_s_rad * s.theta_m_rate_rad_s, 1e-6) << trial;
  }
}

TEST(GimbalLagrange, DefaultParametersSatisfyEulerLagrangeToo) {
  const ctl::GimbalParams p = test::default_params();
  const GimbalDynamics dyn(p);
  test::RandomPlantInputs rnd(99);
  for (int trial = 0; trial < 20; ++trial) {
    const BaseTrajectory base = random_trajectory(rnd);
    const GimbalState s = rnd.state();
    const JointTorques u = rnd.torques();
    const Q el = euler_lagrange_forces(p, base, s, dyn.accelerations(s, base.motion_at_zero(), u));
    EXPECT_NEAR(el(0), u.tau_a_N_m - p.b_a_N_m_s_rad * s.psi_m_rate_rad_s, 1e-6) << trial;
    EXPECT_NEAR(el(1), u.tau_e_N_m - p.b_e_N_m_s_rad * s.theta_m_rate_rad_s, 1e-6) << trial;
  }
}

TEST(GimbalInverseDynamics, InverseDynamicsUndoesAccelerations) {
  const GimbalDynamics dyn(test::exaggerated_params());
  test::RandomPlantInputs rnd(5);
  for (int trial = 0; trial < 200; ++trial) {
    const GimbalState s = rnd.state();
    const BaseMotion base = rnd.base();
    const JointTorques u = rnd.torques();
    const JointTorques back = dyn.inverse_dynamics(s, dyn.accelerations(s, base, u), base);
    EXPECT_NEAR(back.tau_a_N_m, u.tau_a_N_m, 1e-11) << trial;
    EXPECT_NEAR(back.tau_e_N_m, u.tau_e_N_m, 1e-11) << trial;
  }
}

TEST(GimbalInverseDynamics, MassMatrixIsTheAccelerationPartOfTheInverseDynamics) {
  const GimbalDynamics dyn(test::exaggerated_params());
  test::RandomPlantInputs rnd(6);
  for (int trial = 0; trial < 100; ++trial) {
    const GimbalState s = rnd.state();
    const BaseMotion base = rnd.base();
    const JointTorques t0 = dyn.inverse_dynamics(s, {}, base);
    const JointTorques ta = dyn.inverse_dynamics(s, {1.0, 0.0}, base);
    const JointTorques te = dyn.inverse_dynamics(s, {0.0, 1.0}, base);
    const Eigen::Matrix2d m = dyn.mass_matrix_kg_m2(s.theta_m_rad);
    EXPECT_NEAR(ta.tau_a_N_m - t0.tau_a_N_m, m(0, 0), 1e-12);
    EXPECT_NEAR(ta.tau_e_N_m - t0.tau_e_N_m, m(1, 0), 1e-12);
    EXPECT_NEAR(te.tau_a_N_m - t0.tau_a_N_m, m(0, 1), 1e-12);
    EXPECT_NEAR(te.tau_e_N_m - t0.tau_e_N_m, m(1, 1), 1e-12);
    EXPECT_GT(m.determinant(), 0.0);
    EXPECT_GT(m(0, 0), 0.0);
  }
}

}  // namespace
}  // namespace gimbal::sim::plant
