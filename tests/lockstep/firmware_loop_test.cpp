// The paper scenario through the firmware itself: firmware/app on the
// simulated board (plant, byte-level DTG, encoder edges, INS on a simulated CAN wire), in
// lock-step, reaches the accuracy figures of the closed-loop issue on 8 fixed seeds, and is
// deterministic.
//
// Under the sanitizer preset (GIMBAL_TEST_REDUCED=1) the 120-s figures skip, saying so; the
// short-run tests still run there.
#include "gimbal/lockstep/firmware_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "gimbal/estimator/ekf_config.hpp"
#include "lockstep_test_support.hpp"

namespace gimbal::lockstep {
namespace {

using test::median;
using test::paper;
using test::reduced;

TEST(FirmwareLoop, PaperScenarioReachesTheClosedLoopFigures) {
  if (reduced()) {
    GTEST_SKIP() << "120-s figures over 8 seeds: release preset only (GIMBAL_TEST_REDUCED set)";
  }
  std::vector<double> drift, bias_y, bias_z, conv_y, conv_z;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    auto r = run_closed_loop_through_firmware(paper(seed, 120.0));
    ASSERT_TRUE(r.has_value()) << r.error();
    const loop::RunSummary& s = r->run.summary;
    drift.push_back(s.los_drift_total_deg);
    bias_y.push_back(s.bias_error_rms_y_deg_h);
    bias_z.push_back(s.bias_error_rms_z_deg_h);
    conv_y.push_back(s.bias_convergence_y_s);
    conv_z.push_back(s.bias_convergence_z_s);
    EXPECT_EQ(r->final_mode, fw::Mode::kStabilize) << "seed " << seed;
    EXPECT_LT(s.los_drift_total_deg, 0.25) << "seed " << seed;
    EXPECT_EQ(r->fusion.gated, 0U) << "seed " << seed;
    EXPECT_EQ(r->scheduler.overruns, 0U) << "seed " << seed;
  }
  // The closed-loop issue's figures (docs/results.md): median drift <= 0.1 deg, bias error
  // RMS over the last 60 s <= 10 (y) and 12 (z) deg/h, convergence to 10 deg/h < 10 s.
  std::printf(
      "through the firmware, 8 seeds, 120 s: median drift %.4f deg, bias RMS y %.2f z %.2f "
      "deg/h, convergence y %.2f z %.2f s\n",
      median(drift), median(bias_y), median(bias_z), median(conv_y), median(conv_z));
  EXPECT_LE(median(drift), 0.1);
  EXPECT_LE(median(bias_y), 10.0);
  EXPECT_LE(median(bias_z), 12.0);
  EXPECT_LT(median(conv_y), 10.0);
  EXPECT_LT(median(conv_z), 10.0);
}

TEST(FirmwareLoop, WithoutBiasCorrectionTheSightDriftsAsInFig4) {
  if (reduced()) {
    GTEST_SKIP() << "120-s run: release preset only (GIMBAL_TEST_REDUCED set)";
  }
  auto r = run_closed_loop_through_firmware(paper(1, 120.0, false));
  ASSERT_TRUE(r.has_value()) << r.error();
  const loop::RunSummary& s = r->run.summary;
  // 100 deg/h of DTG bias for 120 s: the closed-loop issue's 2.5-4.5 deg per axis.
  EXPECT_GT(std::abs(s.los_drift_az_deg), 2.5);
  EXPECT_GT(std::abs(s.los_drift_el_deg), 2.5);
  EXPECT_LT(std::abs(s.los_drift_az_deg), 4.5);
  EXPECT_LT(std::abs(s.los_drift_el_deg), 4.5);
}

TEST(FirmwareLoop, BootsAlignsAndIsDeterministic) {
  const double d = reduced() ? 2.0 : 10.0;
  auto a = run_closed_loop_through_firmware(paper(3, d));
  auto b = run_closed_loop_through_firmware(paper(3, d));
  ASSERT_TRUE(a.has_value()) << a.error();
  ASSERT_TRUE(b.has_value()) << b.error();
  // The DTG's start-up takes tens of ms with the world held; the first INS sample aligns.
  EXPECT_GT(a->boot_ticks, 0U);
  EXPECT_LT(a->boot_ticks, 200U);
  EXPECT_GE(a->aligned_at_s, 0.0);
  EXPECT_LT(a->aligned_at_s, 0.02);
  EXPECT_EQ(a->run.summary.los_drift_total_deg, b->run.summary.los_drift_total_deg);
  EXPECT_EQ(a->run.summary.bias_error_rms_y_deg_h, b->run.summary.bias_error_rms_y_deg_h);
  EXPECT_EQ(a->run.summary.los_jitter_rms_urad, b->run.summary.los_jitter_rms_urad);
  EXPECT_EQ(a->counters.tx_frames, b->counters.tx_frames);
}

TEST(FirmwareLoop, DtgFramesWithBadCrcAndLostInsFramesAreAbsorbed) {
  const double d = reduced() ? 3.0 : 20.0;
  FirmwareFaultPlan faults;
  faults.dtg_crc_error_s = {0.5, 1.0, 1.5, 2.0};
  faults.ins_frame_drop_s = {0.7, 1.3, 2.1};
  auto r = run_closed_loop_through_firmware(paper(2, d), {}, faults);
  ASSERT_TRUE(r.has_value()) << r.error();
  EXPECT_EQ(r->final_mode, fw::Mode::kStabilize);
  EXPECT_EQ(r->health.dtg_fatal_events, 0U);
  EXPECT_GE(r->counters.dtg_held_ticks, 4U);
  EXPECT_GE(r->can_rx.frames_lost, 3U);
  EXPECT_EQ(r->counters.aligns, 1U);
}

}  // namespace
}  // namespace gimbal::lockstep
