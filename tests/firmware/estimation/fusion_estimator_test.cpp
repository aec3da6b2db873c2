// FusionEstimator: a late INS attitude fused by rollback-replay gives the state a direct fusion
// at its validity time would have given; compensation off is the plain EKF sequence; the
// history bounds, too-old, ahead-of-the-step and bad input cases. The gap rule is in
// fusion_gap_test.cpp.
#include <gtest/gtest.h>

#include <limits>

#include "fusion_test_sim.hpp"

namespace gimbal::fw {
namespace {

using testing::kPeriod_ns;
using testing::Sim;

constexpr double kTight = 1e-12;

double attitude_diff(const est::AttitudeBiasEkf& a, const est::AttitudeBiasEkf& b) {
  return est::log_so3(a.C_n_m() * b.C_n_m().transpose()).norm();
}

void expect_same(const est::AttitudeBiasEkf& a, const est::AttitudeBiasEkf& b, double tol) {
  EXPECT_LE(attitude_diff(a, b), tol);
  EXPECT_LE((a.bias_rad_s() - b.bias_rad_s()).norm(), tol);
  EXPECT_LE((a.covariance() - b.covariance()).norm(), tol * (1.0 + b.covariance().norm()));
}

// Reference: the plain EKF driven step by step, with the measurement of validity time v fused
// when the propagation reaches v (v on a step boundary), then the rest of the steps.
TEST(FusionEstimator, LateMeasurementOnAStepBoundaryEqualsTheDirectFusionAtItsTime) {
  Sim sim(3);
  FusionEstimator f = testing::make(true);
  est::AttitudeBiasEkf ref = testing::make_ekf();
  testing::align_both(sim, f, ref);
  // 10 steps; the measurement valid at the end of step 6 arrives after step 10.
  InsAttitude late{};
  std::uint64_t late_ns = 0;
  for (int k = 1; k <= 10; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    ASSERT_EQ(ref.propagate(in.inc), est::EkfStatus::kOk);
    if (k == 6) {
      late = in.ins;
      late_ns = in.t_ns;
      ASSERT_TRUE(ref.update({late.roll_rad, late.pitch_rad, late.heading_rad, in.enc}).accepted);
    }
  }
  const FuseOutcome out = f.fuse(late_ns, late);
  EXPECT_EQ(out.verdict, FuseVerdict::kFused);
  EXPECT_EQ(out.delay_ns, 4 * kPeriod_ns);
  EXPECT_EQ(f.counters().replayed_steps, 5U);  // step 6 (split) and steps 7-10
  expect_same(f.ekf(), ref, kTight);
}

TEST(FusionEstimator, LateMeasurementInsideAStepSplitsItAndInterpolatesTheEncoders) {
  Sim sim(4);
  FusionEstimator f = testing::make(true);
  est::AttitudeBiasEkf ref = testing::make_ekf();
  testing::align_both(sim, f, ref);
  const double frac = 0.3;
  InsAttitude late{};
  std::uint64_t late_ns = 0;
  est::JointAngles enc_prev = sim.enc();
  for (int k = 1; k <= 8; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    if (k == 5) {
      // The reference propagates 30 % of the step, fuses with the encoders 30 % of the way,
      // then propagates the other 70 %.
      est::RateIncrement a = in.inc;
      a.dtheta_m_rad *= frac;
      a.dt_s *= frac;
      est::RateIncrement b = in.inc;
      b.dtheta_m_rad *= 1.0 - frac;
      b.dt_s *= 1.0 - frac;
      ASSERT_EQ(ref.propagate(a), est::EkfStatus::kOk);
      est::JointAngles e;
      e.psi_t_rad = enc_prev.psi_t_rad + frac * (in.enc.psi_t_rad - enc_prev.psi_t_rad);
      e.psi_m_rad = enc_prev.psi_m_rad + frac * (in.enc.psi_m_rad - enc_prev.psi_m_rad);
      e.theta_m_rad = enc_prev.theta_m_rad + frac * (in.enc.theta_m_rad - enc_prev.theta_m_rad);
      late = in.ins;  // any attitude near the truth
      late_ns = in.t_ns - static_cast<std::uint64_t>((1.0 - frac) * kPeriod_ns);
      ASSERT_TRUE(ref.update({late.roll_rad, late.pitch_rad, late.heading_rad, e}).accepted);
      ASSERT_EQ(ref.propagate(b), est::EkfStatus::kOk);
    } else {
      ASSERT_EQ(ref.propagate(in.inc), est::EkfStatus::kOk);
    }
    enc_prev = in.enc;
  }
  EXPECT_EQ(f.fuse(late_ns, late).verdict, FuseVerdict::kFused);
  expect_same(f.ekf(), ref, 1e-10);
}

TEST(FusionEstimator, OutOfOrderArrivalsEqualTheInOrderFusion) {
  Sim sim_a(5);
  Sim sim_b(5);
  FusionEstimator in_order = testing::make(true);
  FusionEstimator swapped = testing::make(true);
  testing::align(sim_a, in_order);
  testing::align(sim_b, swapped);
  std::array<testing::StepInput, 8> steps{};
  for (auto& s : steps) {
    s = sim_a.step();
    static_cast<void>(sim_b.step());
    ASSERT_EQ(in_order.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
    ASSERT_EQ(swapped.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
  }
  EXPECT_EQ(in_order.fuse(steps[2].t_ns, steps[2].ins).verdict, FuseVerdict::kFused);
  EXPECT_EQ(in_order.fuse(steps[4].t_ns, steps[4].ins).verdict, FuseVerdict::kFused);
  EXPECT_EQ(swapped.fuse(steps[4].t_ns, steps[4].ins).verdict, FuseVerdict::kFused);
  EXPECT_EQ(swapped.fuse(steps[2].t_ns, steps[2].ins).verdict, FuseVerdict::kFused);
  expect_same(swapped.ekf(), in_order.ekf(), 1e-10);
}

TEST(FusionEstimator, CompensationOffIsThePlainEkfSequenceBitForBit) {
  Sim sim(6);
  FusionEstimator f = testing::make(false);
  est::AttitudeBiasEkf ref = testing::make_ekf();
  testing::align_both(sim, f, ref);
  for (int k = 1; k <= 200; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    ASSERT_EQ(ref.propagate(in.inc), est::EkfStatus::kOk);
    // Fused at the last step with the last encoders, whatever the validity time says (here
    // 4 steps old, as a 20-ms latency would make it).
    if (k > 4) {
      const InsAttitude old = sim.ins_at_step(k - 4);
      const FuseOutcome out = f.fuse(sim.t_ns(k - 4), old);
      const est::UpdateResult r =
          ref.update({old.roll_rad, old.pitch_rad, old.heading_rad, in.enc});
      EXPECT_EQ(out.update.accepted, r.accepted);
      EXPECT_EQ(out.delay_ns, 4 * kPeriod_ns);
    }
  }
  EXPECT_EQ(f.ekf().C_n_m(), ref.C_n_m());
  EXPECT_EQ(f.ekf().bias_rad_s(), ref.bias_rad_s());
  EXPECT_EQ(f.ekf().covariance(), ref.covariance());
  EXPECT_EQ(f.counters().replayed_steps, 0U);
}

TEST(FusionEstimator, CompensationOnWithoutLatencyIsThePlainEkfSequenceBitForBit) {
  Sim sim(7);
  FusionEstimator f = testing::make(true);
  est::AttitudeBiasEkf ref = testing::make_ekf();
  testing::align_both(sim, f, ref);
  for (int k = 1; k <= 200; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    ASSERT_EQ(ref.propagate(in.inc), est::EkfStatus::kOk);
    const FuseOutcome out = f.fuse(in.t_ns, in.ins);
    const est::UpdateResult r =
        ref.update({in.ins.roll_rad, in.ins.pitch_rad, in.ins.heading_rad, in.enc});
    EXPECT_EQ(out.update.nis, r.nis);
    EXPECT_EQ(out.delay_ns, 0U);
  }
  EXPECT_EQ(f.ekf().C_n_m(), ref.C_n_m());
  EXPECT_EQ(f.ekf().covariance(), ref.covariance());
  EXPECT_EQ(f.counters().replayed_steps, 0U);
  EXPECT_EQ(f.counters().fused, 200U);
}

TEST(FusionEstimator, HistoryHoldsHistoryStepsAndOlderIsTooOldAndChangesNothing) {
  Sim sim(8);
  FusionEstimator f = testing::make(true, 16);
  testing::align(sim, f);
  std::array<testing::StepInput, 40> steps{};
  for (auto& s : steps) {
    s = sim.step();
    ASSERT_EQ(f.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
  }
  EXPECT_EQ(f.history_size(), 16U);
  // The oldest fusable time: just after the start of the oldest stored step (step 25's end).
  EXPECT_EQ(f.horizon_ns(), steps[23].t_ns + 1);
  const est::AttitudeBiasEkf before = f.ekf();
  const FuseOutcome old = f.fuse(steps[23].t_ns, steps[23].ins);
  EXPECT_EQ(old.verdict, FuseVerdict::kTooOld);
  EXPECT_EQ(f.counters().too_old, 1U);
  EXPECT_EQ(f.ekf().C_n_m(), before.C_n_m());
  EXPECT_EQ(f.ekf().covariance(), before.covariance());
  const FuseOutcome oldest_ok = f.fuse(steps[24].t_ns, steps[24].ins);
  EXPECT_EQ(oldest_ok.verdict, FuseVerdict::kFused);
  EXPECT_EQ(f.counters().replayed_steps, 16U);
}

TEST(FusionEstimator, AMeasurementJustAheadOfTheStepIsFusedAtItsTimeInTheNextPropagate) {
  Sim sim_a(9);
  Sim sim_b(9);
  FusionEstimator ahead = testing::make(true);
  FusionEstimator late = testing::make(true);
  testing::align(sim_a, ahead);
  testing::align(sim_b, late);
  for (int k = 1; k <= 5; ++k) {
    const testing::StepInput s = sim_a.step();
    static_cast<void>(sim_b.step());
    ASSERT_EQ(ahead.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
    ASSERT_EQ(late.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
  }
  const testing::StepInput next = sim_a.step();
  static_cast<void>(sim_b.step());
  const std::uint64_t v = next.t_ns - kPeriod_ns / 2;  // half-way through the next period
  EXPECT_EQ(ahead.fuse(v, next.ins).verdict, FuseVerdict::kDeferred);
  EXPECT_EQ(ahead.counters().deferred, 1U);
  ASSERT_EQ(ahead.propagate(next.t_ns, next.inc, next.enc), est::EkfStatus::kOk);
  EXPECT_EQ(ahead.last_deferred_outcome().verdict, FuseVerdict::kFused);
  // The same as the measurement arriving after the step.
  ASSERT_EQ(late.propagate(next.t_ns, next.inc, next.enc), est::EkfStatus::kOk);
  EXPECT_EQ(late.fuse(v, next.ins).verdict, FuseVerdict::kFused);
  expect_same(ahead.ekf(), late.ekf(), kTight);
  // More than one period ahead: the time bases disagree.
  EXPECT_EQ(ahead.fuse(next.t_ns + kPeriod_ns + 1, next.ins).verdict, FuseVerdict::kBadInput);
}

TEST(FusionEstimator, RefusesBadInputAndBadConfigAndWorksOnlyWhenAligned) {
  FusionEstimator f;
  const est::EkfConfig ekf;
  FusionConfig c;
  c.history_steps = 0;
  EXPECT_EQ(f.configure(ekf, c).error(), FusionError::kBadHistory);
  c.history_steps = kMaxHistorySteps + 1;
  EXPECT_EQ(f.configure(ekf, c).error(), FusionError::kBadHistory);
  c = FusionConfig{};
  c.step_period_ns = 0;
  EXPECT_EQ(f.configure(ekf, c).error(), FusionError::kBadPeriod);
  c = FusionConfig{};
  c.gap_ns = c.step_period_ns - 1;
  EXPECT_EQ(f.configure(ekf, c).error(), FusionError::kBadGap);
  est::EkfConfig bad_ekf;
  bad_ekf.rate_hz = 0.0;
  EXPECT_EQ(f.configure(bad_ekf, FusionConfig{}).error(), FusionError::kBadEkfConfig);
  ASSERT_TRUE(f.configure(ekf, FusionConfig{}).has_value());
  EXPECT_EQ(f.fuse(0, {}).verdict, FuseVerdict::kNotAligned);
  EXPECT_EQ(f.propagate(1, {}, {}), est::EkfStatus::kNotInitialized);

  Sim sim(10);
  testing::align(sim, f);
  const testing::StepInput s = sim.step();
  ASSERT_EQ(f.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kOk);
  const est::AttitudeBiasEkf before = f.ekf();
  InsAttitude nan_ins = s.ins;
  nan_ins.pitch_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.fuse(s.t_ns, nan_ins).verdict, FuseVerdict::kBadInput);
  EXPECT_EQ(f.counters().bad_input, 1U);
  EXPECT_EQ(f.propagate(s.t_ns, s.inc, s.enc), est::EkfStatus::kBadInput);  // not after
  est::RateIncrement bad = s.inc;
  bad.dt_s = -1.0;
  EXPECT_EQ(f.propagate(s.t_ns + kPeriod_ns, bad, s.enc), est::EkfStatus::kBadInput);
  EXPECT_EQ(f.ekf().C_n_m(), before.C_n_m());
  EXPECT_EQ(f.ekf().covariance(), before.covariance());
  EXPECT_EQ(f.history_size(), 1U);
}

}  // namespace
}  // namespace gimbal::fw
