// SimDtgDevice's record of what it sent (SimDtgStats): the faulted frames a correct driver must
// reject, in a row, and the samples dropped; the truth a fault soak checks the firmware with.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"
#include "sim_dtg_test_support.hpp"

namespace gimbal::sim {
namespace {

namespace dtg = drivers::dtg;
using test::Bytes;
using test::command;
/// A device in RUN at 2 kHz; one sample per sample() call.
class Running {
 public:
  Running() {
    EXPECT_TRUE(dev.configure(hal::SpiConfig{3, 4'000'000, 8}).has_value());
    (void)test::transfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kOdr, 2));
    (void)test::transfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kFilter, 2));
    (void)test::transfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kCtrl, dtg::kCtrlRun));
    (void)sample();
    EXPECT_TRUE(dev.errors().empty());
  }
  Bytes sample() {
    dev.advance(dev.period_ns(), Eigen::Vector3d(0.0, 0.1, -0.1));
    return test::transfer(dev, command(dtg::Cmd::kNop));
  }
  SimDtgDevice dev{SimDtgConfig{}};
};

TEST(SimDtgStats, GoodFramesAreNotFaulted) {
  Running r;
  const std::uint64_t before = r.dev.stats().frames;
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kOk);
  }
  EXPECT_EQ(r.dev.stats().frames, before + 5);
  EXPECT_EQ(r.dev.stats().faulted_frames, 0U);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
  EXPECT_EQ(r.dev.pending_injections(), 0);
}

TEST(SimDtgStats, EveryFrameInjectionCountsInARowAndAGoodFrameEndsTheRun) {
  Running r;
  r.dev.inject(SimDtgInjection::kCorruptCrc, 2);
  r.dev.inject(SimDtgInjection::kAllZero, 1);
  EXPECT_EQ(r.dev.pending_injections(), 3);
  // CRC and all-zero apply to the same frames where both are pending: 2 faulted frames.
  EXPECT_EQ(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kAllZero);
  EXPECT_EQ(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kBadCrc);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 2U);
  r.dev.inject(SimDtgInjection::kAllOne, 1);
  EXPECT_EQ(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kAllOne);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 3U);
  EXPECT_EQ(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kOk);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
  EXPECT_EQ(r.dev.stats().faulted_frames, 3U);
  EXPECT_EQ(r.dev.pending_injections(), 0);
}

TEST(SimDtgStats, ARepeatedFrameIsFaultedAndTheNextGoodOneEndsTheRun) {
  Running r;
  const Bytes before = r.sample();
  r.dev.inject(SimDtgInjection::kRepeat, 2);
  EXPECT_EQ(r.sample(), before);
  EXPECT_EQ(r.sample(), before);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 2U);
  EXPECT_EQ(r.dev.stats().faulted_frames, 2U);
  EXPECT_NE(dtg::decode_data_frame(r.sample()).counter, dtg::decode_data_frame(before).counter);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
}

TEST(SimDtgStats, ARepeatOfAFrameFirstSentCorruptedDeliversItsSampleAndIsNotFaulted) {
  // A repeat and a CRC fault pending together flip the repeated frame's CRC bit back: the
  // frame whose first sending was corrupted goes out intact, with a counter the receiver has
  // not had. The driver takes it as a new sample, and so must the truth (a long soak's seeds
  // 1080 and 1092 once counted it faulted and expected SAFE 6 frames too early).
  Running r;
  const Bytes good = r.sample();
  r.dev.inject(SimDtgInjection::kCorruptCrc, 2);
  const Bytes corrupted = r.sample();
  EXPECT_EQ(dtg::check_data_frame(corrupted), dtg::FrameCheck::kBadCrc);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 1U);
  r.dev.inject(SimDtgInjection::kRepeat, 1);
  const Bytes again = r.sample();  // the corrupted frame, its CRC flipped back
  ASSERT_EQ(dtg::check_data_frame(again), dtg::FrameCheck::kOk);
  EXPECT_EQ(dtg::decode_data_frame(again).counter,
            static_cast<std::uint16_t>(dtg::decode_data_frame(good).counter + 1));
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
  EXPECT_EQ(r.dev.stats().faulted_frames, 1U);
  // Repeated once more, intact now: that counter was delivered, so this one is faulted.
  r.dev.inject(SimDtgInjection::kRepeat, 1);
  EXPECT_EQ(r.sample(), again);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 1U);
}

TEST(SimDtgStats, StuckFramesAreFaultedWhileStuck) {
  Running r;
  (void)r.sample();
  r.dev.set_stuck(true);
  EXPECT_EQ(r.dev.pending_injections(), 1);
  for (int i = 0; i < 4; ++i) {
    (void)r.sample();
  }
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 4U);
  r.dev.set_stuck(false);
  (void)r.sample();
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
  EXPECT_EQ(r.dev.stats().faulted_frames, 4U);
}

TEST(SimDtgStats, AnOverRangeSampleIsFaultedInRun) {
  Running r;
  (void)r.sample();
  r.dev.advance(r.dev.period_ns(), Eigen::Vector3d(0.0, 20.0, 0.0));  // beyond the 8 rad/s range
  const Bytes f = test::transfer(r.dev, command(dtg::Cmd::kNop));
  EXPECT_NE(dtg::decode_data_frame(f).status & dtg::status::kOverRangeY, 0U);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 1U);
  (void)r.sample();
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
}

TEST(SimDtgStats, GlitchesAreFaultedAndADroppedSampleIsNot) {
  Running r;
  r.dev.inject(SimDtgInjection::kGlitch, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(dtg::check_data_frame(r.sample()), dtg::FrameCheck::kOk);
  }
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 3U);
  const std::uint16_t c0 = dtg::decode_data_frame(r.sample()).counter;
  r.dev.inject(SimDtgInjection::kDropSample, 1);
  const Bytes skipped = r.sample();
  EXPECT_EQ(dtg::check_data_frame(skipped), dtg::FrameCheck::kOk);
  EXPECT_EQ(dtg::decode_data_frame(skipped).counter, static_cast<std::uint16_t>(c0 + 2));
  EXPECT_EQ(r.dev.stats().dropped_samples, 1U);
  EXPECT_EQ(r.dev.stats().consecutive_faulted, 0U);
  EXPECT_EQ(r.dev.stats().faulted_frames, 3U);
}

}  // namespace
}  // namespace gimbal::sim
