// EstimatorStep: the increment bookkeeping (sums, outage and stall noise, clearing) and the
// step (ALIGN on the newest fix, propagate and fuse every fix in order, the health monitor's
// divergence rule, request_align(), align_now()).
#include "gimbal/firmware/estimation/estimator_step.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "../estimation/fusion_test_sim.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"

namespace gimbal::fw {
namespace {

using testing::kPeriod_ns;
using testing::Sim;

constexpr std::uint64_t kTick_ns = 500'000;  // 2 kHz inner ticks
constexpr double kOutagePsd = 2e-6;

EstimatorStepConfig step_config() {
  EstimatorStepConfig c;
  c.ekf = testing::ekf_config();
  c.fusion.step_period_ns = kPeriod_ns;
  c.ins_outage_roll_rate_psd_rad2_s = kOutagePsd;
  return c;
}

double attitude_diff(const est::AttitudeBiasEkf& a, const est::AttitudeBiasEkf& b) {
  return est::log_so3(a.C_n_m() * b.C_n_m().transpose()).norm();
}

void expect_identical(const est::AttitudeBiasEkf& a, const est::AttitudeBiasEkf& b) {
  EXPECT_EQ(a.C_n_m(), b.C_n_m());
  EXPECT_EQ(a.bias_rad_s(), b.bias_rad_s());
  EXPECT_EQ(a.covariance(), b.covariance());
}

InsAttitude far_off(const InsAttitude& a) {
  return {a.roll_rad + 0.3, a.pitch_rad - 0.2, a.heading_rad + 0.4};
}

class EstimatorStepTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(step.configure(step_config())); }

  /// ALIGN at t = 0 on the sim's first INS attitude.
  void align_at_zero() {
    const std::array fixes{InsFix{sim.ins_at_step(0), 0, 1'000'000}};
    const EstimatorStepResult r = step.step(0, {}, {.encoders = sim.enc()}, fixes, nullptr);
    ASSERT_TRUE(r.aligned);
    ASSERT_TRUE(step.aligned());
  }

  Sim sim{11};
  EstimatorStep step;
};

// ---- the increment ----

TEST_F(EstimatorStepTest, IntegrateSumsRawTimesDtAndDtInNsExactly) {
  const est::Vec3 raw(0.01, -0.02, 0.03);
  for (int i = 0; i < 10; ++i) {
    step.integrate(raw, kTick_ns, true);
  }
  EXPECT_EQ(step.increment_dt_ns(), 5'000'000U);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(step.increment_rad()(i), raw(i) * 0.005);
  }
  const est::RateIncrement inc = step.take_increment(0.4);
  EXPECT_EQ(inc.dt_s, 0.005);  // from the integer ns: exact, unlike ten sums of 0.0005
  EXPECT_EQ(inc.theta_m_rad, 0.4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(inc.dtheta_m_rad(i), raw(i) * 0.005);
  }
  EXPECT_EQ(inc.extra_rate_psd_rad2_s, est::Vec3::Zero());  // every tick had INS rates
}

TEST_F(EstimatorStepTest, IntegrateWeightsEachTickByItsOwnDt) {
  step.integrate(est::Vec3(1.0, 2.0, 3.0), kTick_ns, true);
  step.integrate(est::Vec3(-1.0, 0.5, 0.0), 3 * kTick_ns, true);  // a tick after two misses
  EXPECT_EQ(step.increment_dt_ns(), 4 * kTick_ns);
  EXPECT_DOUBLE_EQ(step.increment_rad().x(), 1.0 * 0.0005 - 1.0 * 0.0015);
  EXPECT_DOUBLE_EQ(step.increment_rad().y(), 2.0 * 0.0005 + 0.5 * 0.0015);
  EXPECT_DOUBLE_EQ(step.increment_rad().z(), 3.0 * 0.0005);
}

TEST_F(EstimatorStepTest, TakeIncrementAddsTheOutageShareAndTheMissedVarianceAndClears) {
  const double missed_var = 4e-9;
  for (int i = 0; i < 10; ++i) {
    const bool ins_rates = i >= 3;  // 3 of 10 ticks without INS p, q
    step.integrate(est::Vec3(0.1, 0.2, 0.3), kTick_ns, ins_rates, i == 5 ? missed_var : 0.0);
  }
  const est::RateIncrement inc = step.take_increment(0.0);
  const double stall_psd = missed_var / 0.005;  // variance = psd dt
  EXPECT_DOUBLE_EQ(inc.extra_rate_psd_rad2_s.x(), kOutagePsd * 3.0 / 10.0 + stall_psd);
  EXPECT_DOUBLE_EQ(inc.extra_rate_psd_rad2_s.y(), stall_psd);
  EXPECT_DOUBLE_EQ(inc.extra_rate_psd_rad2_s.z(), stall_psd);

  // Cleared: the next take is empty, with no noise left over.
  EXPECT_EQ(step.increment_rad(), est::Vec3::Zero());
  EXPECT_EQ(step.increment_dt_ns(), 0U);
  const est::RateIncrement next = step.take_increment(0.0);
  EXPECT_EQ(next.dt_s, 0.0);
  EXPECT_EQ(next.dtheta_m_rad, est::Vec3::Zero());
  EXPECT_EQ(next.extra_rate_psd_rad2_s, est::Vec3::Zero());

  // And the tick counts restarted: 1 tick of 4 without rates now.
  for (int i = 0; i < 4; ++i) {
    step.integrate(est::Vec3::Zero(), kTick_ns, i != 0);
  }
  EXPECT_DOUBLE_EQ(step.take_increment(0.0).extra_rate_psd_rad2_s.x(), kOutagePsd / 4.0);
}

// ---- ALIGN ----

TEST_F(EstimatorStepTest, AlignsOnTheNewestFixWhenNotAligned) {
  const InsAttitude older = far_off(sim.ins_at_step(0));
  const InsAttitude newest = sim.ins_at_step(0);
  const std::array fixes{InsFix{older, 1'000'000, 2'000'000}, InsFix{newest, 4'000'000, 6'000'000}};
  EXPECT_FALSE(step.aligned());
  const EstimatorStepResult r = step.step(kPeriod_ns, {}, {.encoders = sim.enc()}, fixes, nullptr);
  EXPECT_TRUE(r.aligned);
  EXPECT_FALSE(r.propagated);
  EXPECT_EQ(r.tried, 0U);
  EXPECT_EQ(r.fix_validity_ns, 4'000'000U);
  EXPECT_EQ(r.fix_rx_ns, 6'000'000U);
  EXPECT_TRUE(step.aligned());
  EXPECT_FALSE(step.align_requested());
  EXPECT_EQ(step.aligns(), 1U);

  FusionEstimator on_newest = testing::make(true);
  ASSERT_EQ(on_newest.align(kPeriod_ns, newest, sim.enc()), est::EkfStatus::kOk);
  FusionEstimator on_older = testing::make(true);
  ASSERT_EQ(on_older.align(kPeriod_ns, older, sim.enc()), est::EkfStatus::kOk);
  expect_identical(step.ekf(), on_newest.ekf());
  EXPECT_GT(attitude_diff(step.ekf(), on_older.ekf()), 0.1);
}

TEST_F(EstimatorStepTest, RefusesToAlignWhenMayAlignIsFalseOrWithoutAFix) {
  const std::array fixes{InsFix{sim.ins_at_step(0), 0, 0}};
  EstimatorStepResult r =
      step.step(0, {}, {.encoders = sim.enc(), .may_align = false}, fixes, nullptr);
  EXPECT_FALSE(r.aligned);
  EXPECT_FALSE(r.propagated);
  EXPECT_EQ(r.fix_validity_ns, 0U);
  EXPECT_FALSE(step.aligned());
  EXPECT_FALSE(step.fusion().aligned());
  EXPECT_TRUE(step.align_requested());
  EXPECT_EQ(step.aligns(), 0U);

  r = step.step(kPeriod_ns, {}, {.encoders = sim.enc()}, {}, nullptr);  // no fix
  EXPECT_FALSE(r.aligned);
  EXPECT_FALSE(step.aligned());

  r = step.step(2 * kPeriod_ns, {}, {.encoders = sim.enc()}, fixes, nullptr);  // now it may
  EXPECT_TRUE(r.aligned);
  EXPECT_TRUE(step.aligned());
  EXPECT_EQ(step.aligns(), 1U);
}

// ---- propagate and fuse ----

TEST_F(EstimatorStepTest, OnceAlignedPropagatesAndFusesEveryFixInOrder) {
  align_at_zero();
  FusionEstimator ref = testing::make(true);
  ASSERT_EQ(ref.align(0, sim.ins_at_step(0), sim.enc()), est::EkfStatus::kOk);

  // Step 1: propagation only (no fix).
  const testing::StepInput s1 = sim.step();
  EstimatorStepResult r = step.step(s1.t_ns, s1.inc, {.encoders = s1.enc}, {}, nullptr);
  EXPECT_TRUE(r.propagated);
  EXPECT_EQ(r.propagate_status, est::EkfStatus::kOk);
  EXPECT_EQ(r.tried, 0U);
  ASSERT_EQ(ref.propagate(s1.t_ns, s1.inc, s1.enc), est::EkfStatus::kOk);

  // Step 2: step 1's attitude (late), one far off (gated), step 2's attitude.
  const testing::StepInput s2 = sim.step();
  const std::array fixes{InsFix{s1.ins, s1.t_ns, s1.t_ns + 3'000'000},
                         InsFix{far_off(s2.ins), s2.t_ns, s2.t_ns + 1'000'000},
                         InsFix{s2.ins, s2.t_ns, s2.t_ns + 2'000'000}};
  r = step.step(s2.t_ns, s2.inc, {.encoders = s2.enc}, fixes, nullptr);
  ASSERT_EQ(ref.propagate(s2.t_ns, s2.inc, s2.enc), est::EkfStatus::kOk);
  const FuseOutcome o1 = ref.fuse(s1.t_ns, s1.ins);
  const FuseOutcome o2 = ref.fuse(s2.t_ns, far_off(s2.ins));
  const FuseOutcome o3 = ref.fuse(s2.t_ns, s2.ins);
  ASSERT_EQ(o1.verdict, FuseVerdict::kFused);
  ASSERT_EQ(o2.verdict, FuseVerdict::kGated);
  ASSERT_EQ(o3.verdict, FuseVerdict::kFused);

  EXPECT_FALSE(r.aligned);
  EXPECT_TRUE(r.propagated);
  EXPECT_EQ(r.tried, 3U);
  EXPECT_EQ(r.fused, 2U);
  EXPECT_EQ(r.gated, 1U);
  EXPECT_EQ(r.fix_validity_ns, s2.t_ns);
  EXPECT_EQ(r.fix_rx_ns, s2.t_ns + 2'000'000);
  EXPECT_EQ(r.nis_last_tried, o3.update.nis);
  EXPECT_EQ(r.nis_last_decided, o3.update.nis);
  EXPECT_FALSE(r.divergence_realign);
  expect_identical(step.ekf(), ref.ekf());
  EXPECT_EQ(step.fusion().counters().fused, 2U);
  EXPECT_EQ(step.fusion().counters().gated, 1U);
  EXPECT_TRUE(step.aligned());
}

TEST_F(EstimatorStepTest, MayFuseFalseFusesNothingButStillPropagates) {
  align_at_zero();
  FusionEstimator ref = testing::make(true);
  ASSERT_EQ(ref.align(0, sim.ins_at_step(0), sim.enc()), est::EkfStatus::kOk);
  const testing::StepInput s1 = sim.step();
  const std::array fixes{InsFix{s1.ins, s1.t_ns, s1.t_ns}};
  const EstimatorStepResult r =
      step.step(s1.t_ns, s1.inc, {.encoders = s1.enc, .may_fuse = false}, fixes, nullptr);
  EXPECT_TRUE(r.propagated);
  EXPECT_EQ(r.tried, 0U);
  EXPECT_EQ(r.fused, 0U);
  EXPECT_EQ(r.fix_validity_ns, 0U);
  EXPECT_EQ(step.fusion().counters().fused, 0U);
  ASSERT_EQ(ref.propagate(s1.t_ns, s1.inc, s1.enc), est::EkfStatus::kOk);
  expect_identical(step.ekf(), ref.ekf());
}

TEST_F(EstimatorStepTest, DivergenceRuleRequestsAlignAndEndsTheFusions) {
  HealthMonitor health;
  HealthConfig hc;
  hc.divergence_consecutive = 3;
  ASSERT_TRUE(health.configure(hc));
  align_at_zero();

  const testing::StepInput s1 = sim.step();
  std::array<InsFix, 5> fixes{};
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    fixes[i] = {far_off(s1.ins), s1.t_ns, s1.t_ns + 1000 * (i + 1)};
  }
  const EstimatorStepResult r = step.step(s1.t_ns, s1.inc, {.encoders = s1.enc}, fixes, &health);
  EXPECT_TRUE(r.propagated);
  EXPECT_TRUE(r.divergence_realign);
  EXPECT_EQ(r.tried, 3U);  // the third gated fusion fires the rule: the other two are not tried
  EXPECT_EQ(r.gated, 3U);
  EXPECT_EQ(r.fused, 0U);
  EXPECT_EQ(r.fix_rx_ns, s1.t_ns + 3000);
  EXPECT_GT(r.nis_last_decided, hc.divergence_nis);
  EXPECT_EQ(health.counters().divergence_events, 1U);
  EXPECT_EQ(step.fusion().counters().gated, 3U);
  EXPECT_FALSE(step.aligned());
  EXPECT_TRUE(step.align_requested());

  // The next step aligns again on its newest fix.
  const testing::StepInput s2 = sim.step();
  const std::array good{InsFix{s2.ins, s2.t_ns, s2.t_ns}};
  const EstimatorStepResult r2 = step.step(s2.t_ns, s2.inc, {.encoders = s2.enc}, good, &health);
  EXPECT_TRUE(r2.aligned);
  EXPECT_FALSE(r2.propagated);
  EXPECT_TRUE(step.aligned());
  EXPECT_EQ(step.aligns(), 2U);
}

TEST_F(EstimatorStepTest, TwoGatedFusionsBelowTheDivergenceCountKeepTheAlignment) {
  HealthMonitor health;
  HealthConfig hc;
  hc.divergence_consecutive = 3;
  ASSERT_TRUE(health.configure(hc));
  align_at_zero();
  const testing::StepInput s1 = sim.step();
  const std::array fixes{InsFix{far_off(s1.ins), s1.t_ns, s1.t_ns},
                         InsFix{far_off(s1.ins), s1.t_ns, s1.t_ns}};
  const EstimatorStepResult r = step.step(s1.t_ns, s1.inc, {.encoders = s1.enc}, fixes, &health);
  EXPECT_EQ(r.tried, 2U);
  EXPECT_EQ(r.gated, 2U);
  EXPECT_FALSE(r.divergence_realign);
  EXPECT_TRUE(step.aligned());
  EXPECT_EQ(health.counters().divergence_events, 0U);
}

TEST_F(EstimatorStepTest, RequestAlignMakesTheNextStepAlign) {
  align_at_zero();
  const testing::StepInput s1 = sim.step();
  (void)step.step(s1.t_ns, s1.inc, {.encoders = s1.enc}, {}, nullptr);
  ASSERT_TRUE(step.aligned());

  step.request_align();
  EXPECT_TRUE(step.align_requested());
  EXPECT_FALSE(step.aligned());
  EXPECT_TRUE(step.fusion().aligned());  // the filter is still there, but not trusted

  const testing::StepInput s2 = sim.step();
  const std::array fixes{InsFix{s2.ins, s2.t_ns, s2.t_ns + 500}};
  const EstimatorStepResult r = step.step(s2.t_ns, s2.inc, {.encoders = s2.enc}, fixes, nullptr);
  EXPECT_TRUE(r.aligned);
  EXPECT_FALSE(r.propagated);
  EXPECT_EQ(r.tried, 0U);
  EXPECT_EQ(r.fix_rx_ns, s2.t_ns + 500);
  EXPECT_TRUE(step.aligned());
  EXPECT_EQ(step.aligns(), 2U);

  FusionEstimator ref = testing::make(true);
  ASSERT_EQ(ref.align(s2.t_ns, s2.ins, s2.enc), est::EkfStatus::kOk);
  expect_identical(step.ekf(), ref.ekf());
}

TEST_F(EstimatorStepTest, AlignNowAlignsAndClearsTheIncrement) {
  for (int i = 0; i < 4; ++i) {
    step.integrate(est::Vec3(0.1, 0.2, 0.3), kTick_ns, false, 1e-8);
  }
  ASSERT_EQ(step.increment_dt_ns(), 4 * kTick_ns);
  const InsFix fix{sim.ins_at_step(0), 1'000'000, 3'000'000};
  EXPECT_EQ(step.align_now(2'000'000, fix, sim.enc()), est::EkfStatus::kOk);
  EXPECT_TRUE(step.aligned());
  EXPECT_EQ(step.aligns(), 1U);
  EXPECT_EQ(step.increment_rad(), est::Vec3::Zero());
  EXPECT_EQ(step.increment_dt_ns(), 0U);
  const est::RateIncrement inc = step.take_increment(0.0);
  EXPECT_EQ(inc.dt_s, 0.0);
  EXPECT_EQ(inc.extra_rate_psd_rad2_s, est::Vec3::Zero());  // the outage ticks went too

  FusionEstimator ref = testing::make(true);
  ASSERT_EQ(ref.align(2'000'000, fix.attitude, sim.enc()), est::EkfStatus::kOk);
  expect_identical(step.ekf(), ref.ekf());
}

TEST_F(EstimatorStepTest, ConfigureRefusesABadFusionConfig) {
  EstimatorStep other;
  EstimatorStepConfig c = step_config();
  c.fusion.history_steps = 0;
  EXPECT_FALSE(other.configure(c));
  c = step_config();
  c.fusion.step_period_ns = 0;
  EXPECT_FALSE(other.configure(c));
  EXPECT_TRUE(other.configure(step_config()));
}

}  // namespace
}  // namespace gimbal::fw
