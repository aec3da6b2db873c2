// The three safety sequences of the fault campaign, through the whole firmware on the simulated
// board in lock-step, with the board's truth compared:
// - the joint angles after SAFE and an Align: the encoders keep their count through the
//   restart, so the firmware's angles stay within the encoder's resolution of the truth;
// - a stalled loop reaches SAFE within a bounded time, and the slow tasks still run when the
//   scheduler skips their slots;
// - the DTG's fatal threshold: one bad frame fewer than dtg_fatal_consecutive recovers, the
//   threshold itself goes to SAFE (docs/firmware/health.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "firmware_fixture.hpp"
#include "gimbal/drivers/can/command_messages.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using testing::FirmwareOnBoard;

constexpr std::uint64_t kInnerTicksPerS = 2000;
constexpr std::uint64_t kMsNs = 1'000'000;
/// One count of the simulated encoders (4 x 10000 lines per revolution).
constexpr double kCountRad = 2.0 * std::numbers::pi / (4.0 * sim::lockstep::kEncoderLines);

/// Ticks until the board's scenario time reaches t_s.
void run_to(FirmwareOnBoard& f, double t_s) {
  while (!f.board->started() || f.board->scenario_time_s() < t_s - 1e-9) {
    f.tick();
  }
}

/// The largest |firmware - truth| of the three joint angles, wrapped.
double joint_error_rad(const FirmwareOnBoard& f) {
  const est::JointAngles& e = f.firmware->inner().encoders;
  const est::JointAngles& t = f.board->joints_true();
  const double d[3] = {e.psi_t_rad - t.psi_t_rad, e.psi_m_rad - t.psi_m_rad,
                       e.theta_m_rad - t.theta_m_rad};
  double worst = 0.0;
  for (double x : d) {
    worst = std::max(worst, std::abs(std::remainder(x, 2.0 * std::numbers::pi)));
  }
  return worst;
}

void command_mode(FirmwareOnBoard& f, Mode m) {
  can::CmdMode cmd;
  cmd.mode_req = static_cast<std::uint32_t>(m);
  f.send_from_host(cmd);
}

// ---- the joint angles after SAFE ------------------------------------------------------------

TEST(FirmwareSafety, JointAnglesStayOnTheTruthThroughSafeAndAlign) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 5.0);
  ASSERT_LE(joint_error_rad(f), kCountRad);
  f.board->dtg_spi().set_stuck(true);
  run_to(f, 8.0);
  ASSERT_EQ(f.firmware->mode(), Mode::kSafe);
  EXPECT_FALSE(f.board->torque().enabled());
  // With the torques off the gimbal swings: the joints move far from where SAFE found them.
  f.board->dtg_spi().set_stuck(false);
  run_to(f, 9.0);
  command_mode(f, Mode::kAlign);
  // From the command on, whenever the firmware says aligned its joint angles are within one
  // count of the truth (the reading is the count cell's centre: half a count, plus the edges of
  // this tick's motion).
  std::uint64_t aligned_ticks = 0;
  double worst_rad = 0.0;
  while (f.board->scenario_time_s() < 12.0) {
    f.tick();
    if (f.firmware->aligned()) {
      ++aligned_ticks;
      worst_rad = std::max(worst_rad, joint_error_rad(f));
    }
  }
  EXPECT_GT(aligned_ticks, kInnerTicksPerS);  // realigned and stabilizing again within a second
  EXPECT_LE(worst_rad, kCountRad) << "worst joint error " << worst_rad / kCountRad << " counts";
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_GE(f.firmware->counters().driver_restarts, 1U);
}

TEST(FirmwareSafety, AnEncoderCountThatMayBeOffIsNeverAlignedOn) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 2.0);
  // The elevation encoder loses one edge while the joint moves: the next edge on that line
  // does not change its level (illegal), and the count may be off by a pair of edges. Without
  // an index nothing can tell how far: the firmware stops claiming aligned, and keeps
  // stabilizing on the gyro (ALIGN, torques on), flagged.
  f.board->encoder_edges().drop_edges(2, 1);
  bool unreferenced = false;
  for (int i = 0; i < 2 * static_cast<int>(kInnerTicksPerS) && !unreferenced; ++i) {
    f.tick();
    unreferenced = !f.firmware->inner().encoders_referenced;
  }
  ASSERT_TRUE(unreferenced) << "the dropped edge was never noticed";
  f.run_ticks(45);  // the next estimator step and a telemetry frame (50 Hz: 40 ticks)
  EXPECT_FALSE(f.firmware->aligned());
  EXPECT_EQ(f.firmware->mode(), Mode::kAlign);
  EXPECT_TRUE(f.board->torque().enabled());
  EXPECT_TRUE(f.firmware->health().flags().encoder_unreferenced);
  EXPECT_TRUE(f.host_rx.latest<can::TlmStatus>().value.health.encoder_unreferenced);
  EXPECT_FALSE(f.host_rx.latest<can::TlmStatus>().value.aligned);
  f.run_ticks(2 * kInnerTicksPerS);
  EXPECT_FALSE(f.firmware->aligned());  // and it stays so: no reference comes
  EXPECT_EQ(f.firmware->counters().aligns, 1U);
}

TEST(FirmwareSafety, AStormOnAnEncoderIsSafeAndStaysSoWithoutAReference) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 2.0);
  // 400 spurious pulses within one tick on the azimuth encoder's A line: far more edges than
  // its maximum speed allows, so its count is unknown.
  f.board->encoder_edges().inject_storm(1, sim::SimLine::kA, 400, 1000);
  f.run_ticks(2);
  EXPECT_EQ(f.firmware->mode(), Mode::kSafe);
  EXPECT_STREQ(f.firmware->health().reactions().fatal_reason, fw::kFatalEncoderReference);
  f.run_ticks(kInnerTicksPerS);
  command_mode(f, Mode::kAlign);  // the operator asks to leave SAFE: refused, the cause stays
  f.run_ticks(4);
  EXPECT_EQ(f.firmware->mode(), Mode::kSafe);
  EXPECT_EQ(f.firmware->last_command_result(), can::CmdResult::kRejectedTransition);
  EXPECT_FALSE(f.board->torque().enabled());
}

// ---- a stalled loop -------------------------------------------------------------------------

TEST(FirmwareSafety, ALoopStalledLongerThanTheLatenessLimitIsSafeAtItsNextTick) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 1.0);
  const std::uint64_t limit_ns = f.firmware->config().fatal_tick_lateness_ns;
  ASSERT_GT(limit_ns, 0U);
  // The CPU is away for longer than the limit before one tick: that tick wakes late by it.
  f.stall(limit_ns + 2 * kMsNs);
  f.tick();
  EXPECT_EQ(f.firmware->mode(), Mode::kSafe);
  EXPECT_TRUE(f.firmware->scheduler().fatal_overrun());
  f.tick();
  EXPECT_FALSE(f.board->torque().enabled());
}

TEST(FirmwareSafety, AHostTooSlowForTheLoopIsSafeAfterTheConsecutiveOverrunLimit) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 1.0);
  const std::uint32_t n = f.firmware->config().fatal_consecutive_overruns;
  ASSERT_GT(n, 1U);
  // Every tick the CPU is away for 2.3 periods (far below the lateness limit): every tick
  // overruns and the scheduler skips deadlines, the health task's slots among them.
  std::uint64_t ticks = 0;
  while (f.firmware->mode() != Mode::kSafe && ticks < 10U * n) {
    f.stall(1'150'000);
    f.tick();
    ++ticks;
  }
  EXPECT_EQ(f.firmware->mode(), Mode::kSafe);
  // The verdict latches at the n-th overrun; the inner task acts on it at the next tick.
  EXPECT_LE(ticks, static_cast<std::uint64_t>(n) + 1U);
  EXPECT_EQ(f.firmware->modes().last_reason(), TransitionReason::kFatalFault);
}

TEST(FirmwareSafety, SlowTasksStillRunWhenTheirSlotsAreSkipped) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 1.0);
  // 30 times: a stall of 67 periods (33.5 ms, below the lateness limit) before a tick, then an
  // on-time tick (so the overruns are never consecutive). The tick indices jump by 68 and
  // almost never land on a slot of the health task (every 200th index) or the telemetry task
  // (every 40th); a task whose slot was skipped must run at the next tick, once.
  const std::uint64_t first_index = f.firmware->scheduler().next_index();
  const std::uint64_t health_runs = f.firmware->counters().health_runs;
  const std::uint64_t telemetry_runs = f.firmware->counters().telemetry_runs;
  const std::uint64_t estimator_runs = f.firmware->counters().estimator_runs;
  for (int i = 0; i < 30; ++i) {
    f.stall(67 * 500'000ULL);
    f.run_ticks(2);
  }
  ASSERT_NE(f.firmware->mode(), Mode::kSafe);
  const std::uint64_t span = f.firmware->scheduler().next_index() - first_index;
  // Every slot passed is run once, except where one jump passed two slots of the same task.
  EXPECT_GE(f.firmware->counters().health_runs - health_runs, span / 200U - 1U);
  EXPECT_GE(f.firmware->counters().telemetry_runs - telemetry_runs, 30U);
  EXPECT_GE(f.firmware->counters().estimator_runs - estimator_runs, 30U);
}

// ---- the DTG's fatal threshold ----------------------------------------------------------------

struct DtgThresholdCase {
  int bad_frames;
  bool safe;
};

class FirmwareDtgThreshold : public ::testing::TestWithParam<DtgThresholdCase> {};

TEST_P(FirmwareDtgThreshold, BadFramesBelowTheThresholdRecoverAtItGoSafe) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  run_to(f, 1.0);
  const std::uint32_t threshold = f.firmware->config().health.dtg_fatal_consecutive;
  ASSERT_EQ(threshold, 10U);  // the documented 10 frames = 5 ms at 2 kHz
  const int n = GetParam().bad_frames;
  f.board->dtg_spi().inject(sim::SimDtgInjection::kCorruptCrc, n);
  f.run_ticks(static_cast<std::uint64_t>(n) + 40U);
  if (GetParam().safe) {
    EXPECT_EQ(f.firmware->mode(), Mode::kSafe);
    EXPECT_EQ(f.firmware->health().counters().dtg_fatal_events, 1U);
  } else {
    EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
    EXPECT_EQ(f.firmware->health().counters().dtg_fatal_events, 0U);
    EXPECT_TRUE(f.firmware->inner().dtg_valid);
    EXPECT_EQ(f.firmware->dtg()->health().resets, 0U);  // the driver did not reset either
  }
  EXPECT_EQ(f.firmware->dtg()->health().crc_errors, static_cast<std::uint32_t>(n));
}

INSTANTIATE_TEST_SUITE_P(BothSides, FirmwareDtgThreshold,
                         ::testing::Values(DtgThresholdCase{5, false}, DtgThresholdCase{9, false},
                                           DtgThresholdCase{10, true}),
                         [](const ::testing::TestParamInfo<DtgThresholdCase>& i) {
                           return std::to_string(i.param.bad_frames) + "BadFrames";
                         });

}  // namespace
}  // namespace gimbal::fw
