// ModeReq legality in every mode (docs/firmware/modes.md, "Commands"): the whole table, the
// conditional refusals, the range checks, and that a refused frame changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "mode_test_util.hpp"

namespace gimbal::fw {
namespace {

using test::drive_to;
using test::fatal;
using test::healthy;
using test::kMs;
using test::req;
using test::unaligned;

struct Row {
  Mode from;
  Mode target;
  CmdResult result;
  Mode after;
};

std::string row_name(const ::testing::TestParamInfo<Row>& info) {
  return std::string(to_string(info.param.from)) + "_to_" + to_string(info.param.target);
}

class ModeCommandTable : public ::testing::TestWithParam<Row> {};

TEST_P(ModeCommandTable, RequestGivesTheTableResultAndMode) {
  const Row row = GetParam();
  ModeMachine m;
  const std::uint64_t t = drive_to(m, row.from);
  ASSERT_EQ(m.mode(), row.from);
  const std::uint32_t before = m.transitions();
  EXPECT_EQ(m.command(req(row.target), healthy(), t + kMs), row.result);
  EXPECT_EQ(m.mode(), row.after);
  const bool moved = row.after != row.from;
  EXPECT_EQ(m.transitions(), before + (moved ? 1U : 0U));
  if (moved) {
    EXPECT_EQ(m.mode_entered_ns(), t + kMs);
  }
}

constexpr CmdResult kA = CmdResult::kAccepted;
constexpr CmdResult kR = CmdResult::kRejectedTransition;
constexpr Mode B = Mode::kBoot, AL = Mode::kAlign, ST = Mode::kStabilize, SL = Mode::kSlew,
               CA = Mode::kCage, SA = Mode::kSafe;

INSTANTIATE_TEST_SUITE_P(
    EveryModeAndRequest, ModeCommandTable,
    ::testing::Values(
        // from BOOT: only SAFE; ALIGN follows by itself when the drivers are ready
        Row{B, AL, kR, B}, Row{B, ST, kR, B}, Row{B, SL, kR, B}, Row{B, CA, kR, B},
        Row{B, SA, kA, SA},
        // from ALIGN: nothing before alignment but SAFE (ALIGN itself is a no-op)
        Row{AL, AL, kA, AL}, Row{AL, ST, kR, AL}, Row{AL, SL, kR, AL}, Row{AL, CA, kR, AL},
        Row{AL, SA, kA, SA},
        // operating modes: free among themselves, ALIGN re-aligns
        Row{ST, AL, kA, AL}, Row{ST, ST, kA, ST}, Row{ST, SL, kA, SL}, Row{ST, CA, kA, CA},
        Row{ST, SA, kA, SA}, Row{SL, AL, kA, AL}, Row{SL, ST, kA, ST}, Row{SL, SL, kA, SL},
        Row{SL, CA, kA, CA}, Row{SL, SA, kA, SA}, Row{CA, AL, kA, AL}, Row{CA, ST, kA, ST},
        Row{CA, SL, kA, SL}, Row{CA, CA, kA, CA}, Row{CA, SA, kA, SA},
        // from SAFE: only ALIGN (restart through BOOT) and SAFE
        Row{SA, AL, kA, B}, Row{SA, ST, kR, SA}, Row{SA, SL, kR, SA}, Row{SA, CA, kR, SA},
        Row{SA, SA, kA, SA}),
    row_name);

TEST(ModeCommandConditions, StabilizeAndSlewFromCageNeedAnAlignedEstimator) {
  for (Mode target : {Mode::kStabilize, Mode::kSlew}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, Mode::kCage);
    EXPECT_EQ(m.command(req(target), unaligned(), t + kMs), CmdResult::kRejectedTransition);
    EXPECT_EQ(m.mode(), Mode::kCage);
  }
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  EXPECT_EQ(m.command(req(Mode::kSlew), unaligned(), t + kMs), CmdResult::kRejectedTransition);
}

TEST(ModeCommandConditions, CageNeedsHealthyEncoders) {
  for (Mode from : {Mode::kStabilize, Mode::kSlew}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    ModeConditions c = healthy();
    c.encoders_healthy = false;
    EXPECT_EQ(m.command(req(Mode::kCage), c, t + kMs), CmdResult::kRejectedTransition);
    EXPECT_EQ(m.mode(), from);
  }
}

TEST(ModeCommandConditions, AFatalFaultRefusesEveryTransitionButSafe) {
  ModeMachine m;
  std::uint64_t t = drive_to(m, Mode::kStabilize);
  EXPECT_EQ(m.command(req(Mode::kSlew), fatal(), t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.command(req(Mode::kAlign), fatal(), t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.command(req(Mode::kStabilize), fatal(), t + kMs), CmdResult::kAccepted);  // no-op
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.command(req(Mode::kSafe), fatal(), t + kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kSafe);
  // Leaving SAFE is refused while the fault is active.
  EXPECT_EQ(m.command(req(Mode::kAlign), fatal(), t + 2 * kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.mode(), Mode::kSafe);
  EXPECT_EQ(m.command(req(Mode::kAlign), healthy(), t + 3 * kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kBoot);
}

TEST(ModeCommandRange, ModeValuesAboveSafeAreRejectedAsRangeInEveryMode) {
  for (Mode from :
       {Mode::kBoot, Mode::kAlign, Mode::kStabilize, Mode::kSlew, Mode::kCage, Mode::kSafe}) {
    ModeMachine m;
    const std::uint64_t t = drive_to(m, from);
    for (std::uint32_t v : {6U, 7U, 15U, 255U, 0xFFFFFFFFU}) {
      drivers::can::CmdMode cmd{};
      cmd.mode_req = v;
      EXPECT_EQ(m.command(cmd, healthy(), t + kMs), CmdResult::kRejectedRange) << v;
      EXPECT_EQ(m.mode(), from);
    }
  }
}

TEST(ModeCommandRange, NonFiniteOrTooLargeSlewRatesAreRejectedAsRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double too_fast = ModeConfig{}.max_slew_rate_rad_s * 1.001;
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  for (double bad : {nan, inf, -inf, too_fast, -too_fast}) {
    drivers::can::CmdMode q = req(Mode::kSlew);
    q.slew_q_rad_s = bad;
    EXPECT_EQ(m.command(q, healthy(), t + kMs), CmdResult::kRejectedRange) << bad;
    drivers::can::CmdMode r = req(Mode::kSlew);
    r.slew_r_rad_s = bad;
    EXPECT_EQ(m.command(r, healthy(), t + kMs), CmdResult::kRejectedRange) << bad;
    EXPECT_EQ(m.mode(), Mode::kStabilize);
  }
  drivers::can::CmdMode edge = req(Mode::kSlew);
  edge.slew_q_rad_s = -ModeConfig{}.max_slew_rate_rad_s;
  EXPECT_EQ(m.command(edge, healthy(), t + kMs), CmdResult::kAccepted);
}

TEST(ModeCommandRange, SafeIsNeverRefusedWhateverElseTheFrameHolds) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kSlew);
  drivers::can::CmdMode cmd = req(Mode::kSafe);
  cmd.slew_q_rad_s = std::numeric_limits<double>::quiet_NaN();
  cmd.bias_reset = true;
  EXPECT_EQ(m.command(cmd, fatal(), t + kMs), CmdResult::kAccepted);
  EXPECT_EQ(m.mode(), Mode::kSafe);
  EXPECT_EQ(m.last_reason(), TransitionReason::kCommand);
  m.step(fatal(), t + 2 * kMs);
  EXPECT_FALSE(m.outputs().request_bias_reset);  // the rest of the frame was ignored
}

TEST(ModeCommandRefused, ARefusedFrameChangesNothing) {
  ModeMachine m;
  const std::uint64_t t = drive_to(m, Mode::kStabilize);
  const std::uint32_t transitions = m.transitions();
  drivers::can::CmdMode cmd = req(Mode::kCage);
  cmd.hold = true;
  cmd.earth_fixed = true;
  cmd.bias_reset = true;
  cmd.slew_q_rad_s = 0.1;
  ModeConditions c = healthy();
  c.encoders_healthy = false;
  ASSERT_EQ(m.command(cmd, c, t + kMs), CmdResult::kRejectedTransition);
  EXPECT_EQ(m.mode(), Mode::kStabilize);
  EXPECT_EQ(m.transitions(), transitions);
  EXPECT_FALSE(m.hold_requested());
  EXPECT_FALSE(m.earth_fixed_requested());
  m.step(healthy(), t + 2 * kMs);
  EXPECT_FALSE(m.outputs().request_bias_reset);
  EXPECT_FALSE(m.outputs().hold_active);
  // The bias-reset bit was not taken as seen: the next legal frame with it is an edge.
  ASSERT_EQ(m.command(test::no_change(), healthy(), t + 3 * kMs), CmdResult::kAccepted);
  drivers::can::CmdMode reset{};
  reset.bias_reset = true;
  ASSERT_EQ(m.command(reset, healthy(), t + 4 * kMs), CmdResult::kAccepted);
  m.step(healthy(), t + 5 * kMs);
  EXPECT_TRUE(m.outputs().request_bias_reset);
}

}  // namespace
}  // namespace gimbal::fw
