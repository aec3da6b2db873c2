// Stabilizer: gains, the task-to-joint error (32), the trim feedforward and configure()'s
// validation.
#include "gimbal/control/stabilizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "gimbal/control/pole_matching.hpp"

namespace gimbal::ctl {
namespace {

constexpr double kPi = std::numbers::pi;

LinearModel default_model() { return linearize_at_paper_point(GimbalParams{}); }

TEST(Stabilizer, ContinuousGainsAreTwoXiWnAndWnSquared) {
  Stabilizer s;
  StabilizerConfig c;
  c.wn_hz = 100.0;
  c.xi = 0.8;
  ASSERT_EQ(s.configure(c, default_model()), StabilizerStatus::kOk);
  const double wn = 2.0 * kPi * 100.0;
  EXPECT_DOUBLE_EQ(s.kp(), 2.0 * 0.8 * wn);
  EXPECT_DOUBLE_EQ(s.ki(), wn * wn);
  const DiscretePiGains g = pole_matched_pi_gains(wn, 0.8, 1.0 / 2000.0);
  EXPECT_DOUBLE_EQ(s.kp_discrete(), g.kp_1_s);
  EXPECT_DOUBLE_EQ(s.ki_discrete(), g.ki_1_s2);
}

TEST(Stabilizer, AzimuthErrorAtThirtyDegreesElevationIsMinusRmOverCos30) {
  StabilizerInput in;
  in.theta_m_rad = 30.0 * kPi / 180.0;
  in.r_m_rad_s = 2e-3;
  in.q_m_rad_s = 1e-3;
  const Eigen::Vector2d e = joint_rate_error(in, 1.3);
  EXPECT_NEAR(e(0), -2e-3 / std::cos(30.0 * kPi / 180.0), 1e-17);
  EXPECT_NEAR(e(1), -1e-3, 1e-17);

  // step() integrates that same error (unsaturated here): I = T e after one period.
  Stabilizer s;
  ASSERT_EQ(s.configure(StabilizerConfig{}, default_model()), StabilizerStatus::kOk);
  const StabilizerOutput out = s.step(in);
  ASSERT_EQ(out.status, StabilizerStatus::kOk);
  ASSERT_FALSE(out.saturated_a || out.saturated_e);
  EXPECT_NEAR(s.integral()(0), e(0) / 2000.0, 1e-18);
  EXPECT_NEAR(s.integral()(1), e(1) / 2000.0, 1e-18);
}

TEST(Stabilizer, SecantIsClampedBeyondMaxElevation) {
  StabilizerInput in;
  in.theta_m_rad = 1.55;
  in.r_m_rad_s = 0.1;
  EXPECT_NEAR(joint_rate_error(in, 1.3)(0), -0.1 / std::cos(1.3), 1e-15);
}

TEST(Stabilizer, AtRestTorqueIsTrimAndIntegralsStayZero) {
  const LinearModel m = default_model();
  Stabilizer s;
  ASSERT_EQ(s.configure(StabilizerConfig{}, m), StabilizerStatus::kOk);
  ASSERT_GT(m.tau_trim_N_m(1), 0.0);
  for (int k = 0; k < 10; ++k) {
    const StabilizerOutput out = s.step(StabilizerInput{});
    EXPECT_DOUBLE_EQ(out.tau_a_N_m, m.tau_trim_N_m(0));
    EXPECT_DOUBLE_EQ(out.tau_e_N_m, m.tau_trim_N_m(1));
  }
  EXPECT_TRUE(s.integral().isZero(0.0));
}

TEST(Stabilizer, TorqueIsDynamicInversionOfPiCommand) {
  const LinearModel m = default_model();
  Stabilizer s;
  ASSERT_EQ(s.configure(StabilizerConfig{}, m), StabilizerStatus::kOk);
  StabilizerInput in;
  in.r_m_rad_s = 1e-3;
  in.q_m_rad_s = -2e-3;
  in.theta_m_rad = 0.1;
  in.psi_m_rate_rad_s = 0.01;
  in.theta_m_rate_rad_s = -0.02;
  const StabilizerOutput out = s.step(in);
  const Eigen::Vector2d e = joint_rate_error(in, 1.3);
  const Eigen::Vector2d ydd = s.kp_discrete() * e + s.ki_discrete() * s.integral();
  const Eigen::Vector4d x(0.0, 0.1, 0.01, -0.02);
  // (B')^-1 = M0 and -A' x = M0^-1 (K_g q + B_f qd).
  const Eigen::Vector2d tau = m.M0_kg_m2 * (ydd - m.C_l * m.A_l * x) + m.tau_trim_N_m;
  EXPECT_NEAR(out.tau_a_N_m, tau(0), 1e-12);
  EXPECT_NEAR(out.tau_e_N_m, tau(1), 1e-12);
}

TEST(Stabilizer, ConfigureRefusesZeroRate) {
  Stabilizer s;
  StabilizerConfig c;
  c.rate_hz = 0.0;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadRate);
  c.rate_hz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadRate);
}

TEST(Stabilizer, ConfigureRefusesNegativeXi) {
  Stabilizer s;
  StabilizerConfig c;
  c.xi = -0.1;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadGains);
  c.xi = 0.0;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadGains);
}

TEST(Stabilizer, ConfigureRefusesNonFiniteWn) {
  Stabilizer s;
  StabilizerConfig c;
  c.wn_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadGains);
  c.wn_hz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadGains);
}

TEST(Stabilizer, ConfigureRefusesWnAboveSamplingBound) {
  Stabilizer s;
  StabilizerConfig c;
  c.wn_hz = 2000.0 / (2.0 * kPi) * 1.01;  // wn T = 1.01
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadGains);
  c.wn_hz = 2000.0 / (2.0 * kPi) * 0.99;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kOk);
}

TEST(Stabilizer, ConfigureRefusesZeroTorqueLimits) {
  Stabilizer s;
  StabilizerConfig c;
  c.tau_max_a_N_m = 0.0;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadLimits);
  c = StabilizerConfig{};
  c.tau_max_e_N_m = 0.0;
  EXPECT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadLimits);
}

TEST(Stabilizer, ConfigureRefusesSingularModel) {
  Stabilizer s;
  LinearModel m = default_model();
  m.B_l.bottomRows<2>() << 1.0, 2.0, 2.0, 4.0;  // rank 1
  EXPECT_EQ(s.configure(StabilizerConfig{}, m), StabilizerStatus::kSingularModel);
}

TEST(Stabilizer, FailedConfigureOutputsZeroTorque) {
  Stabilizer s;
  ASSERT_EQ(s.configure(StabilizerConfig{}, default_model()), StabilizerStatus::kOk);
  StabilizerConfig c;
  c.rate_hz = -1.0;
  ASSERT_EQ(s.configure(c, default_model()), StabilizerStatus::kBadRate);
  StabilizerInput in;
  in.r_m_rad_s = 0.5;
  const StabilizerOutput out = s.step(in);
  EXPECT_EQ(out.status, StabilizerStatus::kNotConfigured);
  EXPECT_EQ(out.tau_a_N_m, 0.0);
  EXPECT_EQ(out.tau_e_N_m, 0.0);
}

TEST(Stabilizer, NonFiniteInputGivesZeroTorqueAndHoldsIntegrals) {
  Stabilizer s;
  ASSERT_EQ(s.configure(StabilizerConfig{}, default_model()), StabilizerStatus::kOk);
  StabilizerInput in;
  in.r_m_rad_s = 0.01;
  (void)s.step(in);
  const Eigen::Vector2d before = s.integral();
  in.q_m_rad_s = std::numeric_limits<double>::quiet_NaN();
  const StabilizerOutput out = s.step(in);
  EXPECT_EQ(out.status, StabilizerStatus::kBadInput);
  EXPECT_EQ(out.tau_a_N_m, 0.0);
  EXPECT_EQ(out.tau_e_N_m, 0.0);
  EXPECT_EQ(s.integral(), before);
}

}  // namespace
}  // namespace gimbal::ctl

namespace gimbal::ctl {
namespace {

/// A loop with a non-zero integral on both axes.
Stabilizer wound_up(const StabilizerConfig& c) {
  Stabilizer s;
  EXPECT_EQ(s.configure(c, linearize_at_paper_point(GimbalParams{})), StabilizerStatus::kOk);
  StabilizerInput in;
  in.r_m_rad_s = 3e-3;
  in.q_m_rad_s = -2e-3;
  for (int i = 0; i < 50; ++i) {
    static_cast<void>(s.step(in));
  }
  EXPECT_NE(s.integral()(0), 0.0);
  EXPECT_NE(s.integral()(1), 0.0);
  return s;
}

TEST(StabilizerRetune, NewGainsKeepTheIntegralsShareOfTheCommand) {
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig c;
  Stabilizer s = wound_up(c);
  const Eigen::Vector2d share_before =
      s.integral().cwiseProduct(Eigen::Vector2d(s.ki_discrete(0), s.ki_discrete(1)));
  c.wn_hz = 60.0;
  c.wn_e_hz = 40.0;
  c.xi = 0.9;
  c.tau_max_e_N_m = 12.0;
  ASSERT_EQ(s.retune(c, model), StabilizerStatus::kOk);
  EXPECT_DOUBLE_EQ(s.kp(1), 2.0 * 0.9 * 2.0 * kPi * 40.0);
  const Eigen::Vector2d share_after =
      s.integral().cwiseProduct(Eigen::Vector2d(s.ki_discrete(0), s.ki_discrete(1)));
  EXPECT_NEAR(share_after(0), share_before(0), 1e-12 * std::abs(share_before(0)));
  EXPECT_NEAR(share_after(1), share_before(1), 1e-12 * std::abs(share_before(1)));
  EXPECT_NE(s.integral()(0), 0.0);
}

TEST(StabilizerRetune, AnyOtherChangeClearsTheIntegrators) {
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig c;
  Stabilizer s = wound_up(c);
  c.max_elevation_rad = 1.0;
  ASSERT_EQ(s.retune(c, model), StabilizerStatus::kOk);
  EXPECT_EQ(s.integral(), Eigen::Vector2d::Zero());

  Stabilizer t = wound_up(StabilizerConfig{});
  GimbalParams heavier;
  heavier.m_m_kg *= 1.5;
  ASSERT_EQ(t.retune(StabilizerConfig{}, linearize_at_paper_point(heavier)), StabilizerStatus::kOk);
  EXPECT_EQ(t.integral(), Eigen::Vector2d::Zero());
}

TEST(StabilizerRetune, ARefusedChangeLeavesTheLoopAsItWas) {
  const LinearModel model = linearize_at_paper_point(GimbalParams{});
  StabilizerConfig c;
  Stabilizer s = wound_up(c);
  const Eigen::Vector2d integral = s.integral();
  const double kp = s.kp_discrete(0);
  c.wn_hz = 400.0;  // wn T >= 1 at 2 kHz
  EXPECT_EQ(s.retune(c, model), StabilizerStatus::kBadGains);
  EXPECT_EQ(s.integral(), integral);
  EXPECT_EQ(s.kp_discrete(0), kp);
  StabilizerInput in;
  EXPECT_EQ(s.step(in).status, StabilizerStatus::kOk);
}

}  // namespace
}  // namespace gimbal::ctl
