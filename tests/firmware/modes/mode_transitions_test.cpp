// The automatic transitions of ModeMachine and the outputs of each mode
// (docs/firmware/modes.md, "Transitions").
#include <gtest/gtest.h>

#include <string>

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

TEST(ModeMachineReset, StartsInBootWithTorquesOffAndOneBootEntry) {
  ModeMachine m;
  EXPECT_EQ(m.mode(), Mode::kBoot);
  EXPECT_EQ(m.last_reason(), TransitionReason::kNone);
  EXPECT_EQ(m.transitions(), 0U);
  EXPECT_EQ(m.entries(Mode::kBoot), 1U);
  EXPECT_EQ(m.entries(Mode::kSafe), 0U);
  const ModeOutputs o = m.outputs();
  EXPECT_FALSE(o.torque_enabled || o.bias_correction || o.hold_active || o.earth_fixed ||
               o.request_align || o.request_bias_reset || o.request_driver_restart);
}

TEST(ModeMachineReset, ResetReturnsToBootAndClearsCounters) {
  ModeMachine m;
  drive_to(m, Mode::kSlew);
  ASSERT_EQ(m.mode(), Mode::kSlew);
  m.reset();
  EXPECT_EQ(m.mode(), Mode::kBoot);
  EXPECT_EQ(m.transitions(), 0U);
  EXPECT_EQ(m.entries(Mode::kStabilize), 0U);
}

TEST(ModeMachineBoot, StaysInBootUntilDriversReadyThenAligns) {
  ModeMachine m;
  m.step(booting(), 1 * kMs);
  EXPECT_EQ(m.mode(), Mode::kBoot);
  m.step(unaligned(), 7 * kMs);
  EXPECT_EQ(m.mode(), Mode::kAlign);
  EXPECT_EQ(m.last_reason(), TransitionReason::kDriversReady);
  EXPECT_EQ(m.mode_entered_ns(), 7 * kMs);
  EXPECT_EQ(m.transitions(), 1U);
  EXPECT_EQ(m.entries(Mode::kAlign), 1U);
}

TEST(ModeMachineBoot, BootTimeoutGoesToSafeAndZeroDisablesIt) {
  ModeMachine m;
  ModeConfig cfg;
  cfg.boot_timeout_ns = 100 * kMs;
  ASSERT_TRUE(m.configure(cfg));
  m.step(booting(), 100 * kMs);  // exactly the timeout: not yet
  EXPECT_EQ(m.mode(), Mode::kBoot);
  m.step(booting(), 101 * kMs);
  EXPECT_EQ(m.mode(), Mode::kSafe);
  EXPECT_EQ(m.last_reason(), TransitionReason::kBootTimeout);

  cfg.boot_timeout_ns = 0;
  ASSERT_TRUE(m.configure(cfg));
  m.reset();
  m.step(booting(), 1'000'000 * kMs);
  EXPECT_EQ(m.mode(), Mode::kBoot);
}

TEST(ModeMachineAlign, RateStabilisesWithoutBiasCorrectionAndRequestsAlignment) {
  ModeMachine m;
  drive_to(m, Mode::kAlign);
  const ModeOutputs o = m.outputs();
  EXPECT_TRUE(o.torque_enabled);
  EXPECT_FALSE(o.bias_correction);
  EXPECT_TRUE(o.request_align);
  EXPECT_FALSE(o.hold_active);
}

TEST(ModeMachineAlign, GoesToStabilizeWhenTheEstimatorAligns) {
  ModeMachine m;
  drive_to(m, Mode::kAlign);
  m.step(unaligned(), 2 * kMs);
  EXPECT_EQ(m.mode(), Mode::kAlign);
  m.step(healthy(), 3 * kMs);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.last_reason(), TransitionReason::kAligned);
  EXPECT_EQ(m.mode_entered_ns(), 3 * kMs);
}

TEST(ModeMachineAlign, IgnoresAStaleAlignedUntilTheEstimatorDropsIt) {
  ModeMachine m;
  drive_to(m, Mode::kStabilize);
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), 10 * kMs), CmdResult::kAccepted);
  ASSERT_EQ(m.mode(), Mode::kAlign);
  m.step(healthy(), 11 * kMs);  // still "aligned" from before the request
  EXPECT_EQ(m.mode(), Mode::kAlign);
  m.step(unaligned(), 12 * kMs);
  m.step(healthy(), 13 * kMs);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
}

TEST(ModeMachineAlign, InsLostAfterBeingHealthyRestartsAlignmentOnce) {
  ModeMachine m;
  drive_to(m, Mode::kAlign);
  ModeConditions c = unaligned();
  c.ins_healthy = false;
  m.step(c, 2 * kMs);  // never healthy in this ALIGN yet: waiting, no restart
  EXPECT_EQ(m.entries(Mode::kAlign), 1U);
  m.step(unaligned(), 3 * kMs);
  m.step(c, 4 * kMs);
  EXPECT_EQ(m.mode(), Mode::kAlign);
  EXPECT_EQ(m.last_reason(), TransitionReason::kInsLostDuringAlign);
  EXPECT_EQ(m.entries(Mode::kAlign), 2U);
  EXPECT_EQ(m.mode_entered_ns(), 4 * kMs);
  m.step(c, 5 * kMs);  // still lost: no second restart
  EXPECT_EQ(m.entries(Mode::kAlign), 2U);
}

TEST(ModeMachineAlign, EncodersLostAfterBeingHealthyRestartsAlignment) {
  ModeMachine m;
  drive_to(m, Mode::kAlign);
  m.step(unaligned(), 2 * kMs);
  ModeConditions c = unaligned();
  c.encoders_healthy = false;
  m.step(c, 3 * kMs);
  EXPECT_EQ(m.last_reason(), TransitionReason::kEncodersLostDuringAlign);
  EXPECT_EQ(m.entries(Mode::kAlign), 2U);
}

TEST(ModeMachineStabilize, OutputsFollowHoldAndEarthFixedRequests) {
  ModeMachine m;
  drive_to(m, Mode::kStabilize);
  ModeOutputs o = m.outputs();
  EXPECT_TRUE(o.torque_enabled);
  EXPECT_TRUE(o.bias_correction);
  EXPECT_FALSE(o.hold_active);
  EXPECT_FALSE(o.earth_fixed);
  EXPECT_FALSE(o.request_align);
  drivers::can::CmdMode cmd{};
  cmd.hold = true;
  cmd.earth_fixed = true;
  ASSERT_EQ(m.command(cmd, healthy(), 5 * kMs), CmdResult::kAccepted);
  o = m.outputs();
  EXPECT_TRUE(o.hold_active);
  EXPECT_TRUE(o.earth_fixed);
  cmd.hold = false;
  ASSERT_EQ(m.command(cmd, healthy(), 6 * kMs), CmdResult::kAccepted);
  EXPECT_FALSE(m.outputs().hold_active);
  EXPECT_TRUE(m.outputs().earth_fixed);
}

TEST(ModeMachineSlewCage, SlewHasNoHoldButKeepsEarthFixedAndCageHoldsJoints) {
  ModeMachine m;
  drive_to(m, Mode::kStabilize);
  drivers::can::CmdMode cmd = req(Mode::kSlew);
  cmd.hold = true;
  cmd.earth_fixed = true;
  ASSERT_EQ(m.command(cmd, healthy(), 5 * kMs), CmdResult::kAccepted);
  ModeOutputs o = m.outputs();
  EXPECT_TRUE(o.torque_enabled && o.bias_correction && o.earth_fixed);
  EXPECT_FALSE(o.hold_active);
  cmd.mode_req = static_cast<std::uint32_t>(Mode::kCage);
  ASSERT_EQ(m.command(cmd, healthy(), 6 * kMs), CmdResult::kAccepted);
  o = m.outputs();
  EXPECT_TRUE(o.torque_enabled);
  EXPECT_FALSE(o.bias_correction || o.hold_active || o.earth_fixed || o.request_align);
}

TEST(ModeMachineAlignmentLost, StabilizeAndSlewFallBackToAlignButCageStays) {
  for (Mode from : {Mode::kStabilize, Mode::kSlew}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    m.step(unaligned(), t + kMs);
    EXPECT_EQ(m.mode(), Mode::kAlign) << to_string(from);
    EXPECT_EQ(m.last_reason(), TransitionReason::kAlignmentLost);
    m.step(healthy(), t + 2 * kMs);  // the re-initialised estimator aligns
    EXPECT_EQ(m.mode(), Mode::kStabilize);
  }
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kCage);
  m.step(unaligned(), t + kMs);
  EXPECT_EQ(m.mode(), Mode::kCage);
}

TEST(ModeMachineAlignmentLost, ForgetsTheStandingSlewRequest) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  m.step(unaligned(), t + kMs);
  ASSERT_EQ(m.mode(), Mode::kAlign);
  // The host keeps sending Slew: refused in ALIGN, accepted again once aligned.
  EXPECT_EQ(m.command(req(Mode::kSlew), unaligned(), t + 2 * kMs), CmdResult::kRejectedTransition);
  m.step(healthy(), t + 3 * kMs);
  ASSERT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.command(req(Mode::kSlew), healthy(), t + 4 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kSlew);
}

TEST(ModeMachineSlew, NoCommandForTheTimeoutReturnsToStabilize) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);  // the Slew frame at t
  m.step(healthy(), t + 250 * kMs);
  EXPECT_EQ(m.mode(), Mode::kSlew);
  ASSERT_EQ(m.command(test::no_change(), healthy(), t + 200 * kMs), CmdResult::kAccepted);
  m.step(healthy(), t + 450 * kMs);  // 250 ms after the last frame: not yet
  EXPECT_EQ(m.mode(), Mode::kSlew);
  m.step(healthy(), t + 451 * kMs);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.last_reason(), TransitionReason::kSlewCommandTimeout);
}

TEST(ModeMachineSlew, ZeroTimeoutDisablesIt) {
  ModeMachine m;
  ModeConfig cfg;
  cfg.slew_command_timeout_ns = 0;
  ASSERT_TRUE(m.configure(cfg));
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  m.step(healthy(), t + 1'000'000 * kMs);
  EXPECT_EQ(m.mode(), Mode::kSlew);
}

TEST(ModeMachineSlew, ClockGoingBackwardsNeverTriggersTheTimeout) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  m.step(healthy(), 0);
  EXPECT_EQ(m.mode(), Mode::kSlew);
  EXPECT_EQ(m.time_in_mode_ns(0), 0U);
  EXPECT_EQ(m.time_in_mode_ns(t + 5 * kMs), 5 * kMs);
}

class ModeMachineFatal : public ::testing::TestWithParam<Mode> {};

TEST_P(ModeMachineFatal, AFatalFaultGoesToSafeWithTorquesOff) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, GetParam());
  ASSERT_EQ(m.mode(), GetParam());
  m.step(fatal(), t + kMs);
  EXPECT_EQ(m.mode(), Mode::kSafe);
  EXPECT_EQ(m.last_reason(), TransitionReason::kFatalFault);
  EXPECT_EQ(m.entries(Mode::kSafe), 1U);
  const ModeOutputs o = m.outputs();
  EXPECT_FALSE(o.torque_enabled || o.bias_correction || o.hold_active || o.request_align);
  m.step(fatal(), t + 2 * kMs);  // no re-entry while in SAFE
  EXPECT_EQ(m.entries(Mode::kSafe), 1U);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, ModeMachineFatal,
                         ::testing::Values(Mode::kBoot, Mode::kAlign, Mode::kStabilize, Mode::kSlew,
                                           Mode::kCage),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(ModeMachineSafe, StaysInSafeWhenTheFaultClearsWithoutACommand) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  m.step(fatal(), t + kMs);
  m.step(healthy(), t + 2 * kMs);
  m.step(healthy(), t + 10'000 * kMs);
  EXPECT_EQ(m.mode(), Mode::kSafe);
}

TEST(ModeMachineSafe, AlignCommandRestartsDriversThroughBoot) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  m.step(fatal(), t + kMs);
  ASSERT_EQ(m.command(req(Mode::kAlign), healthy(), t + 2 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kBoot);
  EXPECT_EQ(m.last_reason(), TransitionReason::kSafeExitCommand);
  EXPECT_EQ(m.entries(Mode::kBoot), 2U);
  // The restart is published by the next step; drivers_ready is still true from before the
  // restart, which must not count.
  m.step(healthy(), t + 3 * kMs);
  EXPECT_TRUE(m.outputs().request_driver_restart);
  EXPECT_EQ(m.mode(), Mode::kBoot);
  m.step(booting(), t + 4 * kMs);
  EXPECT_FALSE(m.outputs().request_driver_restart);
  EXPECT_EQ(m.mode(), Mode::kBoot);
  m.step(unaligned(), t + 5 * kMs);
  EXPECT_EQ(m.mode(), Mode::kAlign);
}

}  // namespace
}  // namespace gimbal::fw
