// Estimator steps lost from a capture (their four GMB_Est* frames missing: a counter gap): the
// replay propagates over the time that passed, not over the next step's StepDt.
// Measured against the gimbal's own estimate (GMB_TlmBias, made with every step) on
// paper_seed1_10s.log with one step in ten lost after the first 1.5 s: RMS x / y / z 70.2 /
// 1.57 / 9.00 deg/h over StepDt (the lost roll rotation of eq. 4 and the lost time never
// propagated), 5.24 / 7.52 / 3.18 with the elapsed time but no increment for the lost steps
// (the bias correction of steps whose rotation never came in), 5.25 / 1.40 / 0.88 with the
// elapsed time and the lost steps' DTG increments taken as the bias the loop held (the
// replay's way); 4.04 / 0.90 / 0.44 with no step lost.
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

bool is_est_input(std::uint32_t id) { return id >= can::EstDtg::kId && id <= can::EstIns::kId; }

/// Drops the GMB_Est* frames of every tenth step from step 300 on; returns the steps dropped.
std::uint64_t lose_one_step_in_ten(LoadedCapture& c) {
  std::int64_t step = -1;
  std::uint64_t lost = 0;
  std::erase_if(c.frames, [&](const LoadedCapture::Frame& f) {
    step += f.id == can::EstDtg::kId ? 1 : 0;
    const bool drop = is_est_input(f.id) && step > 300 && step % 10 == 5;
    lost += drop && f.id == can::EstDtg::kId ? 1U : 0U;
    return drop;
  });
  return lost;
}

TEST(LostSteps, TheReplayPropagatesOverTheTimeThatPassed) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const std::uint64_t dropped = lose_one_step_in_ten(c);
  ASSERT_GT(dropped, 150U);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->lost_steps, dropped);
  EXPECT_EQ(r->incomplete_steps, 0U);
  EXPECT_EQ(r->input.host_rx.accepted_after_gap, 4 * dropped);  // a counter gap of 1 each
  ASSERT_GT(r->vs_recorded_count, 400U);
  // Limits: the measured 5.25 / 1.40 / 0.88 (file comment) with some room.
  EXPECT_LT(r->vs_recorded_rms_deg_h[0], 6.0);
  EXPECT_LT(r->vs_recorded_rms_deg_h[1], 2.0);
  EXPECT_LT(r->vs_recorded_rms_deg_h[2], 1.2);
  EXPECT_TRUE(r->problems.empty());
}

}  // namespace
}  // namespace gimbal::replay
