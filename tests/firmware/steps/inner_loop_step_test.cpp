// InnerLoopStep: eq. (4) with the INS p, q only while they are valid, raw * dt into the
// estimator's increment, the bias correction only when allowed and aligned, torque off (zero
// torque, integrators reset), STABILIZE with no rate error, configure's refusals.
#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "../estimation/fusion_test_sim.hpp"
#include "gimbal/control/gimbal_params.hpp"
#include "gimbal/control/linear_model.hpp"

namespace gimbal::fw {
namespace {

using testing::kPeriod_ns;
using testing::Sim;

constexpr std::uint64_t kInnerTick_ns = 500'000;  // 2 kHz

/// A balanced sight (no mass imbalance): no gravity stiffness and no trim torque, so zero rate
/// error with the joints at rest asks for zero torque.
ctl::LinearModel balanced_model() {
  ctl::GimbalParams p;
  p.r_Ga_a_a_m.setZero();
  p.r_Gm_m_m_m.setZero();
  return ctl::linearize_at_paper_point(p);
}

InnerLoopConfig loop_config() {
  InnerLoopConfig c;
  c.model = balanced_model();
  c.guidance.earth_rate_rad_s = 0.0;
  return c;
}

EstimatorStepConfig estimator_config() {
  EstimatorStepConfig c;
  c.ekf = testing::ekf_config();
  c.fusion.step_period_ns = kPeriod_ns;
  c.ins_outage_roll_rate_psd_rad2_s = 1e-6;
  return c;
}

InsNow ins_with_rates(double p, double q, double r) {
  InsNow n;
  n.fresh = true;
  n.rates_valid = true;
  n.p_rad_s = p;
  n.q_rad_s = q;
  n.r_rad_s = r;
  n.attitude_valid = true;
  return n;
}

class InnerLoopStepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(loop.configure(loop_config()).has_value());
    ASSERT_TRUE(estimator.configure(estimator_config()));
  }

  InnerLoopInput input() const {
    InnerLoopInput in;
    in.dt_ns = kInnerTick_ns;
    in.time_s = 1.0;
    in.joints = joints;
    in.mode = GuidanceMode::kStabilize;
    return in;
  }

  /// Aligns the estimator and runs it until its bias estimate is not zero.
  void align_with_a_bias() {
    Sim sim(5);
    const std::array fix0{InsFix{sim.ins_at_step(0), 0, 0}};
    ASSERT_TRUE(estimator.step(0, {}, {.encoders = sim.enc()}, fix0, nullptr).aligned);
    for (int k = 1; k <= 20; ++k) {
      const testing::StepInput s = sim.step();
      const std::array fix{InsFix{s.ins, s.t_ns, s.t_ns}};
      ASSERT_EQ(estimator.step(s.t_ns, s.inc, {.encoders = s.enc}, fix, nullptr).fused, 1U);
    }
    ASSERT_TRUE(estimator.aligned());
    ASSERT_GT(estimator.ekf().bias_rad_s().norm(), 0.0);
    (void)estimator.take_increment(0.0);
  }

  est::JointAngles joints{0.3, -0.2, 0.4};
  InnerLoopStep loop;
  EstimatorStep estimator;
};

TEST_F(InnerLoopStepTest, RollRateFollowsEquationFourWithValidInsRates) {
  InnerLoopInput in = input();
  in.ins = ins_with_rates(0.02, -0.01, 0.005);
  in.dtg_q_rad_s = 0.04;
  in.dtg_r_rad_s = 0.05;
  const InnerLoopOutput out = loop.step(in, estimator);
  EXPECT_EQ(out.raw_w_m_0_m_rad_s.x(), est::roll_rate_from_kinematics(0.02, -0.01, 0.05, joints));
  EXPECT_EQ(out.raw_w_m_0_m_rad_s.y(), 0.04);
  EXPECT_EQ(out.raw_w_m_0_m_rad_s.z(), 0.05);
  // Not aligned: what the PI uses is the raw rate.
  EXPECT_EQ(out.loop_w_m_0_m_rad_s, out.raw_w_m_0_m_rad_s);
}

TEST_F(InnerLoopStepTest, RollRateIgnoresInsRatesThatAreNotValid) {
  // The INS p, q are held in InsNow, but its rates are flagged invalid (e.g. the INS said so):
  // eq. (4) then has no INS p, q.
  InnerLoopInput in = input();
  in.ins = ins_with_rates(0.02, -0.01, 0.005);
  in.ins.rates_valid = false;
  in.dtg_r_rad_s = 0.05;
  const InnerLoopOutput out = loop.step(in, estimator);
  EXPECT_EQ(out.raw_w_m_0_m_rad_s.x(), est::roll_rate_from_kinematics(0.0, 0.0, 0.05, joints));
}

TEST_F(InnerLoopStepTest, RollRateWithoutInsRatesFromInsInput) {
  // What InsInput::at() gives without a sample: no rates, p = q = 0.
  InsInput ins;
  ins.reset(100'000'000);
  InnerLoopInput in = input();
  in.ins = ins.at(1'000'000);
  ASSERT_FALSE(in.ins.rates_valid);
  in.dtg_r_rad_s = 0.05;
  const InnerLoopOutput out = loop.step(in, estimator);
  EXPECT_EQ(out.raw_w_m_0_m_rad_s.x(), est::roll_rate_from_kinematics(0.0, 0.0, 0.05, joints));
  EXPECT_NE(out.raw_w_m_0_m_rad_s.x(), 0.0);  // the -r_m tan(theta_m) term remains
}

TEST_F(InnerLoopStepTest, RawTimesDtLandsInTheEstimatorsIncrement) {
  est::Vec3 expected = est::Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    InnerLoopInput in = input();
    in.ins = ins_with_rates(0.01 * i, 0.02, 0.0);
    in.ins.rates_valid = i != 2;  // one tick of four without INS p, q
    if (i == 2) {
      in.ins.p_rad_s = in.ins.q_rad_s = 0.0;  // as InsInput::at() gives it
    }
    in.dtg_q_rad_s = 0.1 + 0.01 * i;
    in.dtg_r_rad_s = -0.2;
    in.dt_ns = i == 3 ? 2 * kInnerTick_ns : kInnerTick_ns;  // the last tick stands for a missed one
    in.missed_var_rad2 = i == 3 ? 1e-9 : 0.0;
    const InnerLoopOutput out = loop.step(in, estimator);
    expected += out.raw_w_m_0_m_rad_s * (static_cast<double>(in.dt_ns) * 1e-9);
  }
  EXPECT_EQ(estimator.increment_dt_ns(), 5 * kInnerTick_ns);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(estimator.increment_rad()(i), expected(i)) << i;
  }
  const est::RateIncrement inc = estimator.take_increment(joints.theta_m_rad);
  const double stall_psd = 1e-9 / 0.0025;
  EXPECT_DOUBLE_EQ(inc.extra_rate_psd_rad2_s.x(), 1e-6 / 4.0 + stall_psd);
  EXPECT_DOUBLE_EQ(inc.extra_rate_psd_rad2_s.y(), stall_psd);
}

TEST_F(InnerLoopStepTest, BiasCorrectionOnlyWhenAllowedAndAligned) {
  InnerLoopInput in = input();
  in.ins = ins_with_rates(0.01, 0.0, 0.0);
  in.dtg_q_rad_s = 0.02;
  in.dtg_r_rad_s = -0.01;

  const InnerLoopOutput before = loop.step(in, estimator);  // not aligned
  EXPECT_EQ(before.loop_w_m_0_m_rad_s, before.raw_w_m_0_m_rad_s);

  align_with_a_bias();
  const InnerLoopOutput corrected = loop.step(in, estimator);
  EXPECT_EQ(corrected.loop_w_m_0_m_rad_s,
            estimator.ekf().corrected_rate(corrected.raw_w_m_0_m_rad_s, joints.theta_m_rad));
  EXPECT_NE(corrected.loop_w_m_0_m_rad_s, corrected.raw_w_m_0_m_rad_s);

  in.bias_correction = false;
  const InnerLoopOutput off = loop.step(in, estimator);
  EXPECT_EQ(off.loop_w_m_0_m_rad_s, off.raw_w_m_0_m_rad_s);
}

TEST_F(InnerLoopStepTest, TorqueOffGivesZeroTorqueAndResetsTheIntegrator) {
  InnerLoopInput in = input();
  in.dtg_q_rad_s = 0.05;  // a rate error, so the integrators wind
  in.dtg_r_rad_s = -0.03;
  for (int i = 0; i < 50; ++i) {
    (void)loop.step(in, estimator);
  }
  // Reference: the same history without the torque-off tick differs from a fresh step.
  InnerLoopStep wound;
  ASSERT_TRUE(wound.configure(loop_config()).has_value());
  EstimatorStep wound_est;
  for (int i = 0; i < 50; ++i) {
    (void)wound.step(in, wound_est);
  }
  InnerLoopStep fresh;
  ASSERT_TRUE(fresh.configure(loop_config()).has_value());
  EstimatorStep fresh_est;
  const InnerLoopOutput fresh_out = fresh.step(in, fresh_est);
  const InnerLoopOutput wound_out = wound.step(in, wound_est);
  ASSERT_EQ(fresh_out.torque.status, ctl::StabilizerStatus::kOk);
  ASSERT_GT(std::abs(wound_out.torque.tau_e_N_m - fresh_out.torque.tau_e_N_m), 1e-3);

  InnerLoopInput off = in;
  off.torque_enabled = false;
  const InnerLoopOutput o = loop.step(off, estimator);
  EXPECT_EQ(o.torque.tau_a_N_m, 0.0);
  EXPECT_EQ(o.torque.tau_e_N_m, 0.0);
  EXPECT_FALSE(o.torque.saturated_a || o.torque.saturated_e);
  EXPECT_EQ(o.setpoint.q_md_rad_s, 0.0);
  EXPECT_EQ(o.setpoint.r_md_rad_s, 0.0);
  EXPECT_EQ(o.raw_w_m_0_m_rad_s.y(), 0.05);  // the rates and the increment go on

  const InnerLoopOutput back = loop.step(in, estimator);
  EXPECT_EQ(back.torque.status, ctl::StabilizerStatus::kOk);
  EXPECT_DOUBLE_EQ(back.torque.tau_a_N_m, fresh_out.torque.tau_a_N_m);
  EXPECT_DOUBLE_EQ(back.torque.tau_e_N_m, fresh_out.torque.tau_e_N_m);
}

TEST_F(InnerLoopStepTest, StabilizeWithZeroRateErrorCommandsZeroTorque) {
  InnerLoopInput in = input();
  in.ins = ins_with_rates(0.01, -0.02, 0.03);  // base motion, sight still in inertial space
  for (int i = 0; i < 20; ++i) {
    const InnerLoopOutput out = loop.step(in, estimator);
    ASSERT_EQ(out.torque.status, ctl::StabilizerStatus::kOk);
    EXPECT_EQ(out.setpoint.q_md_rad_s, 0.0);
    EXPECT_EQ(out.setpoint.r_md_rad_s, 0.0);
    EXPECT_NEAR(out.torque.tau_a_N_m, 0.0, 1e-12);
    EXPECT_NEAR(out.torque.tau_e_N_m, 0.0, 1e-12);
  }
}

TEST_F(InnerLoopStepTest, StabilizeOpposesARateError) {
  InnerLoopInput in = input();
  in.dtg_q_rad_s = 0.01;  // pitching up: the elevation torque pushes back
  const InnerLoopOutput out = loop.step(in, estimator);
  ASSERT_EQ(out.torque.status, ctl::StabilizerStatus::kOk);
  EXPECT_LT(out.torque.tau_e_N_m, -1e-3);
}

TEST_F(InnerLoopStepTest, ConfigureRefusesAZeroOrNonFiniteCutoffOrSampleRate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {0.0, -1.0, nan, inf}) {
    InnerLoopConfig c = loop_config();
    c.joint_rate_cutoff_hz = bad;
    InnerLoopStep s;
    const auto r = s.configure(c);
    ASSERT_FALSE(r.has_value()) << "cutoff " << bad;
    EXPECT_EQ(r.error(), InnerLoopError::kJointRates);
    c = loop_config();
    c.sample_rate_hz = bad;
    const auto r2 = s.configure(c);
    ASSERT_FALSE(r2.has_value()) << "sample rate " << bad;
    EXPECT_EQ(r2.error(), InnerLoopError::kJointRates);
  }
}

TEST_F(InnerLoopStepTest, ConfigureReportsTheStabilizerAndGuidanceRefusals) {
  InnerLoopConfig c = loop_config();
  c.controller.wn_hz = 0.0;
  InnerLoopStep s;
  auto r = s.configure(c);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), InnerLoopError::kStabilizer);
  c = loop_config();
  c.guidance.slew_max_rate_rad_s = -1.0;
  r = s.configure(c);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), InnerLoopError::kGuidance);
}

}  // namespace
}  // namespace gimbal::fw
