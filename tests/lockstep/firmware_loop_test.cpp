// The paper scenario through the firmware itself: firmware/app on the
// simulated board (plant, byte-level DTG, encoder edges, INS on a simulated CAN wire), in
// lock-step, reaches the accuracy figures of the closed-loop issue on 8 fixed seeds, counts no
// fault on a clean run, absorbs injected ones, and is deterministic. This is the one run of the
// scenario through the real drivers (the separate driver loop it replaced ran its own copy of
// the inner loop and the estimator step).
//
// Under the sanitizer preset (GIMBAL_TEST_REDUCED=1) the runs are 2 seeds of 30 s and the 120-s
// figures skip, saying so; the clean-run counts and the short-run tests still run there.
#include "gimbal/lockstep/firmware_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <vector>

#include "gimbal/estimator/ekf_config.hpp"
#include "lockstep_test_support.hpp"

namespace gimbal::sim::lockstep {
namespace {

using test::median;
using test::paper;
using test::reduced;

std::vector<std::uint64_t> seeds() {
  return reduced() ? std::vector<std::uint64_t>{1, 2}
                   : std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8};
}

/// Every seed through the firmware, two at a time.
std::vector<FirmwareRunOutput> run(bool bias_estimation) {
  const double duration_s = reduced() ? 30.0 : 120.0;
  std::vector<FirmwareRunOutput> out;
  const std::vector<std::uint64_t> s = seeds();
  for (std::size_t i = 0; i < s.size(); i += 2) {
    std::vector<std::future<std::expected<FirmwareRunOutput, std::string>>> jobs;
    for (std::size_t j = i; j < std::min(i + 2, s.size()); ++j) {
      jobs.push_back(std::async(std::launch::async, [&, j] {
        return run_closed_loop_through_firmware(paper(s[j], duration_s, bias_estimation));
      }));
    }
    for (auto& f : jobs) {
      auto r = f.get();
      EXPECT_TRUE(r.has_value()) << r.error();
      if (r) {
        out.push_back(std::move(*r));
      }
    }
  }
  return out;
}

struct Runs {
  std::vector<FirmwareRunOutput> off;  ///< bias correction off
  std::vector<FirmwareRunOutput> on;
};
const Runs& runs() {
  static const Runs r{run(false), run(true)};
  return r;
}

std::vector<double> figure(const std::vector<FirmwareRunOutput>& runs,
                           double sim::closed_loop::RunSummary::*member) {
  std::vector<double> v;
  for (const FirmwareRunOutput& r : runs) {
    v.push_back(std::abs(r.run.summary.*member));
  }
  return v;
}

TEST(FirmwareLoop, PaperScenarioReachesTheClosedLoopFigures) {
  if (reduced()) {
    GTEST_SKIP() << "120-s figures over 8 seeds: release preset only (GIMBAL_TEST_REDUCED set)";
  }
  const std::vector<FirmwareRunOutput>& on = runs().on;
  ASSERT_EQ(on.size(), seeds().size());
  for (const FirmwareRunOutput& r : on) {
    const sim::closed_loop::RunSummary& s = r.run.summary;
    EXPECT_EQ(r.final_mode, fw::Mode::kStabilize) << "seed " << s.seed;
    EXPECT_LT(s.los_drift_total_deg, 0.25) << "seed " << s.seed;
    EXPECT_EQ(r.fusion.gated, 0U) << "seed " << s.seed;
    EXPECT_EQ(r.scheduler.overruns, 0U) << "seed " << s.seed;
  }
  const double drift = median(figure(on, &sim::closed_loop::RunSummary::los_drift_total_deg));
  const double bias_y = median(figure(on, &sim::closed_loop::RunSummary::bias_error_rms_y_deg_h));
  const double bias_z = median(figure(on, &sim::closed_loop::RunSummary::bias_error_rms_z_deg_h));
  const double conv_y = median(figure(on, &sim::closed_loop::RunSummary::bias_convergence_y_s));
  const double conv_z = median(figure(on, &sim::closed_loop::RunSummary::bias_convergence_z_s));
  // The closed-loop issue's figures (docs/results.md): median drift <= 0.1 deg, bias error
  // RMS over the last 60 s <= 10 (y) and 12 (z) deg/h, convergence to 10 deg/h < 10 s.
  std::printf(
      "through the firmware, 8 seeds, 120 s: median drift %.4f deg, bias RMS y %.2f z %.2f "
      "deg/h, convergence y %.2f z %.2f s\n",
      drift, bias_y, bias_z, conv_y, conv_z);
  EXPECT_LE(drift, 0.1);
  EXPECT_LE(bias_y, 10.0);
  EXPECT_LE(bias_z, 12.0);
  EXPECT_LT(conv_y, 10.0);
  EXPECT_LT(conv_z, 10.0);
}

TEST(FirmwareLoop, WithoutBiasCorrectionTheSightDrifts2p5To4p5DegIn120s) {
  if (reduced()) {
    GTEST_SKIP() << "120-s runs: release preset only (GIMBAL_TEST_REDUCED set)";
  }
  const std::vector<FirmwareRunOutput>& off = runs().off;
  ASSERT_EQ(off.size(), seeds().size());
  // 100 deg/h of DTG bias for 120 s: the closed-loop issue's 2.5-4.5 deg per axis, for the
  // median over the seeds and for seed 1 (Fig. 4's run).
  const double az = median(figure(off, &sim::closed_loop::RunSummary::los_drift_az_deg));
  const double el = median(figure(off, &sim::closed_loop::RunSummary::los_drift_el_deg));
  std::printf(
      "through the firmware without bias correction, 8 seeds, 120 s: median drift az "
      "%.2f el %.2f deg\n",
      az, el);
  EXPECT_GE(az, 2.5);
  EXPECT_LE(az, 4.5);
  EXPECT_GE(el, 2.5);
  EXPECT_LE(el, 4.5);
  const sim::closed_loop::RunSummary& s = off.front().run.summary;
  ASSERT_EQ(s.seed, 1U);
  EXPECT_GT(std::abs(s.los_drift_az_deg), 2.5);
  EXPECT_GT(std::abs(s.los_drift_el_deg), 2.5);
  EXPECT_LT(std::abs(s.los_drift_az_deg), 4.5);
  EXPECT_LT(std::abs(s.los_drift_el_deg), 4.5);
}

TEST(FirmwareLoop, CleanRunsCountNoFaultAndFuseEveryInsSample) {
  for (const auto* set : {&runs().off, &runs().on}) {
    ASSERT_EQ(set->size(), seeds().size());
    for (const FirmwareRunOutput& r : *set) {
      const std::uint64_t seed = r.run.summary.seed;
      EXPECT_EQ(r.health.dtg_fault_events, 0U) << "seed " << seed;
      EXPECT_EQ(r.health.encoder_fault_events, 0U) << "seed " << seed;
      // The DTG gives no sample only during BOOT (its start-up, before scenario t = 0).
      EXPECT_LE(r.counters.dtg_held_ticks, r.boot_ticks) << "seed " << seed;
      EXPECT_EQ(r.counters.encoder_held_ticks, 0U) << "seed " << seed;
      EXPECT_EQ(r.counters.torque_failures, 0U) << "seed " << seed;
      EXPECT_EQ(r.counters.tx_failures, 0U) << "seed " << seed;
      EXPECT_EQ(r.can_rx.rejected(), 0U) << "seed " << seed;
      EXPECT_EQ(r.can_rx.frames_lost, 0U) << "seed " << seed;
      EXPECT_EQ(r.counters.aligns, 1U) << "seed " << seed;
      // Every INS sample sent was assembled, and aligned on or fused; all but the last, which
      // may still wait for its estimator step when the run ends.
      EXPECT_EQ(r.counters.ins_samples, r.ins_samples_sent) << "seed " << seed;
      EXPECT_EQ(r.counters.ins_unusable, 0U) << "seed " << seed;
      EXPECT_LE(r.fusion.fused + r.counters.aligns, r.counters.ins_samples) << "seed " << seed;
      EXPECT_GE(r.fusion.fused + r.counters.aligns + 1, r.counters.ins_samples) << "seed " << seed;
    }
  }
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
  // The drift figure holds through the faults (the median's bound, for one run).
  EXPECT_LE(r->run.summary.los_drift_total_deg, 0.1);
}

}  // namespace
}  // namespace gimbal::sim::lockstep
