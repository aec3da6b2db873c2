// TUNE: entered by a tuning command from STABILIZE or CAGE only, it keeps that mode's loop and
// adds the excitation; it goes back to that mode when the run ends, is stopped or is aborted,
// and a mode request or a fault ends it as it would end the base mode.
#include <gtest/gtest.h>

#include "mode_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::booting;
using test::drive_to;
using test::fatal;
using test::healthy;
using test::kMs;
using test::req;
using test::unaligned;

TEST(ModeTune, OnlyStabilizeAndCageMayStartARun) {
  for (const Mode from : {Mode::kBoot, Mode::kAlign, Mode::kSlew, Mode::kSafe}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    const std::uint32_t transitions = m.transitions();
    EXPECT_EQ(m.tune_command(true, healthy(), t + kMs), CmdResult::kRejectedTransition)
        << to_string(from);
    EXPECT_EQ(m.mode(), from);
    EXPECT_EQ(m.transitions(), transitions);
  }
  for (const Mode from : {Mode::kStabilize, Mode::kCage}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    ASSERT_EQ(m.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted) << to_string(from);
    EXPECT_EQ(m.mode(), Mode::kTune);
    EXPECT_EQ(m.tune_base_mode(), from);
    EXPECT_EQ(m.last_reason(), TransitionReason::kTuneStart);
    EXPECT_TRUE(m.outputs().tune_active);
    EXPECT_TRUE(m.outputs().torque_enabled);
  }
}

TEST(ModeTune, NotWithAFaultAnUnalignedEstimatorOrTwice) {
  ModeMachine m;
  std::uint64_t t = drive_to(m, Mode::kStabilize);
  EXPECT_EQ(m.tune_command(true, fatal(), t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.tune_command(true, unaligned(), t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  ASSERT_EQ(m.tune_command(true, healthy(), t + 2 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.tune_command(true, healthy(), t + 3 * kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.entries(Mode::kTune), 1U);
  // CAGE needs healthy encoders for its loop.
  ModeMachine caged;
  t = drive_to(caged, Mode::kCage);
  ModeConditions no_encoders = healthy();
  no_encoders.encoders_healthy = false;
  EXPECT_EQ(caged.tune_command(true, no_encoders, t + kMs), CmdResult::kRejectedTransition);
}

TEST(ModeTune, TheRunKeepsItsBaseModesLoop) {
  ModeMachine stab;
  std::uint64_t t = drive_to(stab, Mode::kStabilize);
  ASSERT_EQ(stab.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  EXPECT_TRUE(stab.outputs().bias_correction);
  ModeMachine caged;
  t = drive_to(caged, Mode::kCage);
  ASSERT_EQ(caged.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  EXPECT_FALSE(caged.outputs().bias_correction);  // as in CAGE
  EXPECT_FALSE(caged.outputs().hold_active);
}

TEST(ModeTune, ItEndsBackInItsBaseMode) {
  struct End {
    bool aborted;
    bool stop_command;
    TransitionReason reason;
  };
  for (const End e : {End{false, false, TransitionReason::kTuneDone},
                      End{true, false, TransitionReason::kTuneAborted},
                      End{false, true, TransitionReason::kTuneStopped}}) {
    for (const Mode base : {Mode::kStabilize, Mode::kCage}) {
      ModeMachine m;
      const std::uint64_t t = drive_to(m, base);
      ASSERT_EQ(m.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
      if (e.stop_command) {
        EXPECT_EQ(m.tune_command(false, healthy(), t + 2 * kMs), CmdResult::kAccepted);
      } else {
        m.tune_finished(e.aborted, t + 2 * kMs);
      }
      EXPECT_EQ(m.mode(), base);
      EXPECT_EQ(m.last_reason(), e.reason);
      EXPECT_FALSE(m.outputs().tune_active);
      EXPECT_EQ(m.tune_aborts(), e.aborted ? 1U : 0U);
    }
  }
}

TEST(ModeTune, AStopOrAnEndOutsideTuneChangesNothing) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  const std::uint32_t transitions = m.transitions();
  EXPECT_EQ(m.tune_command(false, healthy(), t + kMs), CmdResult::kAccepted);
  m.tune_finished(true, t + 2 * kMs);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.transitions(), transitions);
  EXPECT_EQ(m.tune_aborts(), 0U);  // no run, nothing aborted
}

TEST(ModeTune, AFaultTheLossOfAlignmentOrAModeRequestEndsTheRun) {
  ModeMachine faulted;
  std::uint64_t t = drive_to(faulted, Mode::kStabilize);
  ASSERT_EQ(faulted.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  faulted.step(fatal(), t + 2 * kMs);
  EXPECT_EQ(faulted.mode(), Mode::kSafe);
  EXPECT_FALSE(faulted.outputs().torque_enabled);

  ModeMachine lost;
  t = drive_to(lost, Mode::kStabilize);
  ASSERT_EQ(lost.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  lost.step(unaligned(), t + 2 * kMs);
  EXPECT_EQ(lost.mode(), Mode::kAlign);
  EXPECT_EQ(lost.last_reason(), TransitionReason::kAlignmentLost);

  // From CAGE the run keeps CAGE's rule: the estimator is not needed.
  ModeMachine caged;
  t = drive_to(caged, Mode::kCage);
  ASSERT_EQ(caged.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  caged.step(unaligned(), t + 2 * kMs);
  EXPECT_EQ(caged.mode(), Mode::kTune);

  ModeMachine taken;
  t = drive_to(taken, Mode::kStabilize);
  ASSERT_EQ(taken.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  ASSERT_EQ(taken.command(req(Mode::kCage), healthy(), t + 2 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(taken.mode(), Mode::kCage);
  EXPECT_EQ(taken.command(req(Mode::kSafe), booting(), t + 3 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(taken.mode(), Mode::kSafe);
}

TEST(ModeTune, TheHostsRepeatedModeFrameDoesNotEndTheRun) {
  ModeMachine m;
  std::uint64_t t = drive_to(m, Mode::kStabilize);
  // The host keeps sending the STABILIZE it asked for (every 50 ms).
  ASSERT_EQ(m.command(req(Mode::kStabilize), healthy(), t + kMs), CmdResult::kAccepted);
  ASSERT_EQ(m.tune_command(true, healthy(), t + 2 * kMs), CmdResult::kAccepted);
  for (int i = 1; i <= 5; ++i) {
    t += 50 * kMs;
    EXPECT_EQ(m.command(req(Mode::kStabilize), healthy(), t), CmdResult::kAccepted);
    m.step(healthy(), t);
  }
  EXPECT_EQ(m.mode(), Mode::kTune);
}

TEST(ModeTune, ABiasResetIsRefusedDuringARun) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  ASSERT_EQ(m.tune_command(true, healthy(), t + kMs), CmdResult::kAccepted);
  drivers::can::CmdMode reset{};
  reset.bias_reset = true;
  EXPECT_EQ(m.command(reset, healthy(), t + 2 * kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.mode(), Mode::kTune);
}

}  // namespace
}  // namespace gimbal::fw
