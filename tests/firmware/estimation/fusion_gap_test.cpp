// The INS-gap rule: through a silence the estimator coasts with the bias
// estimate frozen; the first fusion after it re-anchors the attitude only; bias estimation
// resumes with the next ones and converges again.
//
// Bounds, per axis, for silences of 1, 10 and 60 s after 60 s of convergence (3 seeds):
// - the first fusion after the gap changes the bias by exactly 0 (the bias rows of its gain
//   are zero);
// - over the first 2 s after it (400 fusions) the bias moves by less than 2 sigma of the bias
//   uncertainty the filter reports on return, and no single fusion moves it by more than
//   0.5 sigma. That sigma has grown during the silence (the model's 30 deg/h in-run drift:
//   10 deg/h before the gap, about 11 / 17 / 34 deg/h after 1 / 10 / 60 s): the bias may
//   really have drifted that much, and the moves are the filter learning it back at its own
//   pace, not a step (measured: at most 1.44 sigma in total, 0.36 sigma in one fusion);
// - 30 s later the bias error is within 3 sigma and sigma is back within 10 % of its value
//   before the gap.
#include <gtest/gtest.h>

#include "fusion_test_sim.hpp"

namespace gimbal::fw {
namespace {

using testing::Sim;

struct GapRun {
  est::Vec3 bias_before_gap;
  est::Vec3 sigma_before_gap;
  est::Vec3 bias_change_first_fusion;
  est::Vec3 max_bias_change_2s;
  est::Vec3 sigma_at_return;
  est::Vec3 max_step_change_before;  ///< largest one-fusion bias change, last 2 s before the gap
  est::Vec3 max_step_change_after;   ///< the same over the first 2 s after it
  est::Vec3 bias_error_after_30s;
  est::Vec3 sigma_after_30s;
  bool first_after_gap = false;
  std::uint64_t after_gap_count = 0;
  double max_nis_2s = 0.0;
};

GapRun run_gap(double gap_s, std::uint64_t seed) {
  Sim sim(seed);
  FusionEstimator f = testing::make(true);
  testing::align(sim, f);
  GapRun out;
  auto fused_step = [&] {
    const testing::StepInput in = sim.step();
    EXPECT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    return f.fuse(in.t_ns, in.ins);
  };
  out.max_step_change_before.setZero();
  for (int k = 0; k < 200 * 60; ++k) {
    const est::Vec3 b = f.ekf().bias_rad_s();
    static_cast<void>(fused_step());
    if (k >= 200 * 58) {
      out.max_step_change_before =
          out.max_step_change_before.cwiseMax((f.ekf().bias_rad_s() - b).cwiseAbs());
    }
  }
  out.bias_before_gap = f.ekf().bias_rad_s();
  out.sigma_before_gap = f.ekf().bias_sigma_rad_s();
  const int gap_steps = static_cast<int>(gap_s * 200.0);
  for (int k = 0; k < gap_steps; ++k) {
    const testing::StepInput in = sim.step();
    EXPECT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
  }
  // Coasting: the bias estimate is frozen.
  EXPECT_EQ(f.ekf().bias_rad_s(), out.bias_before_gap);
  out.sigma_at_return = f.ekf().bias_sigma_rad_s();
  const FuseOutcome first = fused_step();
  EXPECT_EQ(first.verdict, FuseVerdict::kFused);
  out.first_after_gap = first.after_gap;
  out.bias_change_first_fusion = f.ekf().bias_rad_s() - out.bias_before_gap;
  out.max_bias_change_2s.setZero();
  out.max_step_change_after.setZero();
  for (int k = 0; k < 400; ++k) {
    const est::Vec3 b = f.ekf().bias_rad_s();
    const FuseOutcome o = fused_step();
    out.max_step_change_after =
        out.max_step_change_after.cwiseMax((f.ekf().bias_rad_s() - b).cwiseAbs());
    out.max_nis_2s = std::max(out.max_nis_2s, o.update.nis);
    out.max_bias_change_2s =
        out.max_bias_change_2s.cwiseMax((f.ekf().bias_rad_s() - out.bias_before_gap).cwiseAbs());
  }
  for (int k = 0; k < 200 * 30; ++k) {
    static_cast<void>(fused_step());
  }
  out.bias_error_after_30s = sim.bias() - f.ekf().bias_rad_s();
  out.sigma_after_30s = f.ekf().bias_sigma_rad_s();
  out.after_gap_count = f.counters().after_gap;
  return out;
}

class FusionGap : public ::testing::TestWithParam<double> {};

TEST_P(FusionGap, FirstFusionDoesNotMoveTheBiasAndTheEstimateConvergesAgain) {
  for (std::uint64_t seed : {21U, 22U, 23U}) {
    const GapRun r = run_gap(GetParam(), seed);
    SCOPED_TRACE(::testing::Message() << "gap " << GetParam() << " s, seed " << seed);
    EXPECT_TRUE(r.first_after_gap);
    EXPECT_EQ(r.after_gap_count, 1U);  // only the first one
    EXPECT_EQ(r.bias_change_first_fusion, est::Vec3::Zero());
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(r.max_bias_change_2s(i), 2.0 * r.sigma_at_return(i)) << "axis " << i;
      EXPECT_LT(r.max_step_change_after(i), 0.5 * r.sigma_at_return(i)) << "axis " << i;
      EXPECT_LT(std::abs(r.bias_error_after_30s(i)), 3.0 * r.sigma_after_30s(i)) << "axis " << i;
      EXPECT_LT(r.sigma_after_30s(i), 1.1 * r.sigma_before_gap(i)) << "axis " << i;
    }
    EXPECT_LT(r.max_nis_2s, 30.0);  // nothing gated on the way back
  }
}

INSTANTIATE_TEST_SUITE_P(Silences, FusionGap, ::testing::Values(1.0, 10.0, 60.0));

TEST(FusionGapRule, ASilenceShorterThanTheGapIsNotAGap) {
  Sim sim(30);
  FusionEstimator f = testing::make(true);
  testing::align(sim, f);
  for (int k = 0; k < 200; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    // 0.5 s of silence exactly (gap_ns) between the messages at steps 50 and 150.
    if (k < 50 || k >= 149) {
      const FuseOutcome o = f.fuse(in.t_ns, in.ins);
      EXPECT_FALSE(o.after_gap) << k;
    }
  }
  EXPECT_EQ(f.counters().after_gap, 0U);
}

// Measurements that keep arriving but are all refused are a silence too: the gap counts from
// the last fused measurement.
TEST(FusionGapRule, TheGapCountsFromTheLastFusedMeasurement) {
  Sim sim(31);
  FusionEstimator f = testing::make(true);
  testing::align(sim, f);
  for (int k = 0; k < 200 * 5; ++k) {
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    static_cast<void>(f.fuse(in.t_ns, in.ins));
  }
  for (int k = 0; k < 200; ++k) {  // 1 s of garbage: gated
    const testing::StepInput in = sim.step();
    ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
    InsAttitude bad = in.ins;
    bad.heading_rad += 0.2;
    EXPECT_EQ(f.fuse(in.t_ns, bad).verdict, FuseVerdict::kGated);
  }
  const testing::StepInput in = sim.step();
  ASSERT_EQ(f.propagate(in.t_ns, in.inc, in.enc), est::EkfStatus::kOk);
  const est::Vec3 b = f.ekf().bias_rad_s();
  const FuseOutcome o = f.fuse(in.t_ns, in.ins);
  EXPECT_EQ(o.verdict, FuseVerdict::kFused);
  EXPECT_TRUE(o.after_gap);
  EXPECT_EQ(f.ekf().bias_rad_s(), b);
}

}  // namespace
}  // namespace gimbal::fw
