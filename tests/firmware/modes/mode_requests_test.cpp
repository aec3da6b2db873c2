// The other requests of GMB_CmdMode and GMB_CmdCage: repeated frames, the bias-reset edge and
// its one-shot, slew rates, cage positions, and the config.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mode_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::booting;
using test::drive_to;
using test::healthy;
using test::kMs;
using test::req;
using test::unaligned;

drivers::can::CmdMode bias_reset(bool level) {
  drivers::can::CmdMode c{};
  c.bias_reset = level;
  return c;
}

TEST(ModeRepeatedFrames, APeriodicAlignAfterSafeDoesNotPingPong) {
  ModeMachine m;
  m.reset();
  ASSERT_EQ(m.command(req(Mode::kSafe), booting(), 1 * kMs), CmdResult::kAccepted);
  // The host now sends ModeReq = Align every 50 ms, frame after frame.
  std::uint64_t t = 2 * kMs;
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), t), CmdResult::kAccepted);
  ASSERT_EQ(m.mode(), Mode::kBoot);
  const ModeConditions sequence[] = {booting(), unaligned(), unaligned(), healthy(), healthy()};
  for (const ModeConditions& c : sequence) {
    t += 50 * kMs;
    m.step(c, t);
    EXPECT_EQ(m.command(req(Mode::kAlign), c, t), CmdResult::kAccepted);
  }
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.entries(Mode::kAlign), 1U);
}

TEST(ModeRepeatedFrames, ARepeatOfTheAcceptedRequestIsANoOp) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  const std::uint32_t transitions = m.transitions();
  for (int i = 1; i <= 5; ++i) {
    EXPECT_EQ(m.command(req(Mode::kSlew), healthy(), t + static_cast<std::uint64_t>(i) * kMs),
              CmdResult::kAccepted);
  }
  EXPECT_EQ(m.transitions(), transitions);
  EXPECT_EQ(m.mode_entered_ns(), t);
}

TEST(ModeRepeatedFrames, ANoChangeFrameInBetweenMakesTheSameRequestActAgain) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), t + 1 * kMs), CmdResult::kAccepted);
  m.step(unaligned(), t + 2 * kMs);
  m.step(healthy(), t + 3 * kMs);
  ASSERT_EQ(m.mode(), Mode::kStabilize);
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), t + 4 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kStabilize);  // a repeat
  ASSERT_EQ(m.command(test::no_change(), healthy(), t + 5 * kMs), CmdResult::kAccepted);
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), t + 6 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kAlign);  // a new request: re-aligns again
  EXPECT_EQ(m.entries(Mode::kAlign), 3U);
}

TEST(ModeBiasReset, AnEdgeGivesOneOneShotBetweenTwoSteps) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  ASSERT_EQ(m.command(bias_reset(true), healthy(), t + kMs), CmdResult::kAccepted);
  EXPECT_FALSE(m.outputs().request_bias_reset);  // published by the next step
  m.step(healthy(), t + 2 * kMs);
  EXPECT_TRUE(m.outputs().request_bias_reset);
  m.step(healthy(), t + 3 * kMs);
  EXPECT_FALSE(m.outputs().request_bias_reset);
  // Held at 1: no new request. Dropped and raised: a new one.
  ASSERT_EQ(m.command(bias_reset(true), healthy(), t + 4 * kMs), CmdResult::kAccepted);
  m.step(healthy(), t + 5 * kMs);
  EXPECT_FALSE(m.outputs().request_bias_reset);
  ASSERT_EQ(m.command(bias_reset(false), healthy(), t + 6 * kMs), CmdResult::kAccepted);
  ASSERT_EQ(m.command(bias_reset(true), healthy(), t + 7 * kMs), CmdResult::kAccepted);
  m.step(healthy(), t + 8 * kMs);
  EXPECT_TRUE(m.outputs().request_bias_reset);
}

TEST(ModeBiasReset, StepThenCommandOrderIsPublishedOneTickLater) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  m.step(healthy(), t + kMs);
  ASSERT_EQ(m.command(bias_reset(true), healthy(), t + kMs), CmdResult::kAccepted);
  EXPECT_FALSE(m.outputs().request_bias_reset);
  m.step(healthy(), t + 2 * kMs);
  EXPECT_TRUE(m.outputs().request_bias_reset);
}

TEST(ModeBiasReset, IsAcceptedInCageAndRefusedInBootAlignAndSafe) {
  for (Mode from : {Mode::kBoot, Mode::kAlign, Mode::kSafe}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    EXPECT_EQ(m.command(bias_reset(true), healthy(), t + kMs), CmdResult::kRejectedTransition)
        << to_string(from);
  }
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kCage);
  EXPECT_EQ(m.command(bias_reset(true), healthy(), t + kMs), CmdResult::kAccepted);
}

TEST(ModeBiasReset, WithARealignRequestTheWholeFrameIsRefused) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  drivers::can::CmdMode cmd = req(Mode::kAlign);
  cmd.bias_reset = true;
  EXPECT_EQ(m.command(cmd, healthy(), t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
}

TEST(ModeSlewRates, AreUsedOnlyInSlewAndClearedOnLeavingIt) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  drivers::can::CmdMode cmd{};
  cmd.slew_q_rad_s = 0.2;
  cmd.slew_r_rad_s = -0.3;
  ASSERT_EQ(m.command(cmd, healthy(), t + kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.slew_q_rad_s(), 0.0);  // STABILIZE holds the rate at zero
  cmd.mode_req = static_cast<std::uint32_t>(Mode::kSlew);
  ASSERT_EQ(m.command(cmd, healthy(), t + 2 * kMs), CmdResult::kAccepted);
  EXPECT_DOUBLE_EQ(m.slew_q_rad_s(), 0.2);
  EXPECT_DOUBLE_EQ(m.slew_r_rad_s(), -0.3);
  ASSERT_EQ(m.command(req(Mode::kStabilize), healthy(), t + 3 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.slew_q_rad_s(), 0.0);
  ASSERT_EQ(m.command(req(Mode::kSlew), healthy(), t + 4 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.slew_q_rad_s(), 0.0);  // the new frame carried no rate
  EXPECT_EQ(m.slew_r_rad_s(), 0.0);
}

TEST(ModeCage, InsideTheJointLimitsIsStoredAndUsedAtOnce) {
  ModeMachine m;
  drive_to(m, Mode::kCage);
  EXPECT_EQ(m.cage_psi_m_rad(), 0.0);
  EXPECT_EQ(m.cage_command({.az_rad = 1.5, .el_rad = -0.3}), CmdResult::kAccepted);
  EXPECT_DOUBLE_EQ(m.cage_psi_m_rad(), 1.5);
  EXPECT_DOUBLE_EQ(m.cage_theta_m_rad(), -0.3);
  const ModeConfig cfg;
  EXPECT_EQ(m.cage_command({.az_rad = cfg.cage_psi_m_max_rad, .el_rad = cfg.cage_theta_m_max_rad}),
            CmdResult::kAccepted);
}

TEST(ModeCage, OutsideTheLimitsOrNonFiniteIsRejectedAndTheOldPositionKept) {
  ModeMachine m;
  drive_to(m, Mode::kStabilize);
  ASSERT_EQ(m.cage_command({.az_rad = 0.5, .el_rad = 0.2}), CmdResult::kAccepted);
  const ModeConfig cfg;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const drivers::can::CmdCage bad[] = {{cfg.cage_psi_m_max_rad + 1e-6, 0.0},
                                       {cfg.cage_psi_m_min_rad - 1e-6, 0.0},
                                       {0.0, cfg.cage_theta_m_max_rad + 1e-6},
                                       {0.0, cfg.cage_theta_m_min_rad - 1e-6},
                                       {nan, 0.0},
                                       {0.0, std::numeric_limits<double>::infinity()}};
  for (const auto& c : bad) {
    EXPECT_EQ(m.cage_command(c), CmdResult::kRejectedRange);
  }
  EXPECT_DOUBLE_EQ(m.cage_psi_m_rad(), 0.5);
  EXPECT_DOUBLE_EQ(m.cage_theta_m_rad(), 0.2);
}

TEST(ModeConfigCheck, RefusesInvalidLimitsAndKeepsTheOldConfig) {
  ModeMachine m;
  ModeConfig bad;
  bad.cage_theta_m_min_rad = 1.0;
  bad.cage_theta_m_max_rad = 0.5;
  EXPECT_FALSE(m.configure(bad));
  bad = ModeConfig{};
  bad.cage_psi_m_default_rad = 4.0;
  EXPECT_FALSE(m.configure(bad));
  bad = ModeConfig{};
  bad.max_slew_rate_rad_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(m.configure(bad));
  EXPECT_EQ(m.config().max_slew_rate_rad_s, ModeConfig{}.max_slew_rate_rad_s);
  ModeConfig good;
  good.cage_theta_m_default_rad = 0.5;
  EXPECT_TRUE(m.configure(good));
  EXPECT_DOUBLE_EQ(m.cage_theta_m_rad(), 0.5);
}

}  // namespace
}  // namespace gimbal::fw
