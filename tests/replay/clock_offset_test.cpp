// The capture's clock (find_clock_offset, docs/tools/replay.md "Time") against hostile or
// stepping input: one well-formed GMB_EstTime frame must not set the offset for the whole
// capture, and a clock that steps (the capture's wall clock set forward or back) is followed
// segment by segment; a gimbal clock that goes back is reported with its line, not hidden.
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

/// Index of the n-th GMB_EstTime frame.
std::size_t nth_est_time(const LoadedCapture& c, std::size_t n) {
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    if (c.frames[i].id == can::EstTime::kId && n-- == 0) {
      return i;
    }
  }
  ADD_FAILURE() << "not that many GMB_EstTime frames";
  return 0;
}

std::uint64_t fused_after(const EstimatorReplayResult& r, double t_s) {
  std::uint64_t n = 0;
  for (const StateRecord& s : r.states) {
    n += s.t_s > t_s && s.fused > 0 ? 1U : 0U;
  }
  return n;
}

TEST(ClockOffset, OneEstTimeFrameTenMinutesAheadIsAnOutlierNotTheClock) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const std::size_t i = nth_est_time(c, 1000);
  can::EstTime t;
  ASSERT_TRUE(decode(c.frames[i], t));
  t.step_time_us += 600'000'000U;  // +10 min, CRC and counter valid
  encode_into(c.frames[i], t);
  find_clock_offset(c);
  EXPECT_EQ(c.report.clock_offset_us, 0);
  EXPECT_EQ(c.report.clock_outliers, 1U);
  EXPECT_EQ(c.report.clock_outlier_first_line, c.frames[i].line);
  EXPECT_EQ(c.report.clock_segments.size(), 1U);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error() << c.report.text();
  EXPECT_EQ(r->input.ins_rx.stale, 0U);
  EXPECT_EQ(r->input.ins_rx.future, 0U);
  EXPECT_EQ(r->aligns, 1U);
  EXPECT_EQ(r->steps_not_after, 0U);
  EXPECT_EQ(r->incomplete_steps, 1U);  // the step whose GMB_EstTime was the outlier
  EXPECT_TRUE(r->problems.empty());
  EXPECT_TRUE(r->states.back().aligned);
  EXPECT_LT(r->states.back().bias_sigma_deg_h[1], 15.0);
}

// replay_estimator_fuzz's est_time_half_second_ahead: a step time 0.5 s ahead lies inside the
// rules' late_us (1 s), so the others "agree" with it as frames sent late, and with the offset
// the fastest frame's, every INS frame after it read 0.5 s stale. At the capture's first
// GMB_EstTime (where it opens the first segment) and in the middle.
TEST(ClockOffset, OneEstTimeFrameHalfASecondAheadIsAnOutlierWhereverItIs) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1000}}) {
    LoadedCapture c = load_file("paper_seed1_10s.log");
    const std::size_t i = nth_est_time(c, n);
    can::EstTime t;
    ASSERT_TRUE(decode(c.frames[i], t));
    t.step_time_us += 500'000U;  // CRC and counter valid
    encode_into(c.frames[i], t);
    find_clock_offset(c);
    EXPECT_EQ(c.report.clock_offset_us, 0) << n;
    EXPECT_EQ(c.report.clock_outliers, 1U) << n;
    EXPECT_EQ(c.report.clock_outlier_first_line, c.frames[i].line) << n;
    EXPECT_EQ(c.report.clock_segments.size(), 1U) << n;
    auto r = replay_estimator(c, default_firmware_config());
    ASSERT_TRUE(r) << r.error() << c.report.text();
    EXPECT_EQ(r->input.ins_rx.stale, 0U) << n;
    EXPECT_EQ(r->aligns, 1U) << n;
    EXPECT_TRUE(r->problems.empty()) << n;
  }
}

TEST(ClockOffset, ACaptureClockSteppingForwardFiveSecondsIsFollowed) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const std::size_t half = c.frames.size() / 2;
  for (std::size_t i = half; i < c.frames.size(); ++i) {
    c.frames[i].time_us += 5'000'000U;  // under the reader's 10 s jump limit
  }
  LoadedCapture stepped = load_text(capture_text(c));
  EXPECT_EQ(stepped.report.lines.rejected(), 0U);
  ASSERT_EQ(stepped.report.clock_segments.size(), 2U) << stepped.report.text();
  EXPECT_EQ(stepped.report.clock_segments[0].offset_us, 0);
  EXPECT_EQ(stepped.report.clock_segments[1].offset_us, 5'000'000);
  EXPECT_EQ(stepped.report.clock_outliers, 0U);
  auto r = replay_estimator(stepped, default_firmware_config());
  ASSERT_TRUE(r) << r.error() << stepped.report.text();
  // Frames of the new clock that come before its first GMB_EstTime are still on the old one:
  // at most one step's INS.
  EXPECT_LE(r->input.ins_rx.stale + r->input.ins_rx.future, 4U);
  EXPECT_EQ(r->aligns, 1U);
  EXPECT_GT(fused_after(*r, 6.0), 700U);  // 4 s at 200 Hz: the replay went on fusing
  EXPECT_TRUE(r->problems.empty());
  EXPECT_NE(stepped.report.text().find("clock step at line"), std::string::npos);
}

TEST(ClockOffset, ACaptureClockSteppingBackFiveSecondsIsFollowed) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  for (LoadedCapture::Frame& f : c.frames) {
    if (f.time_us >= 3'000'000U) {
      f.time_us -= 5'000'000U;  // the reader rejects what is before 3 s, then goes on at 8 s
    }
  }
  // The frames before 3 s stamped after the step are backwards: the reader rejects them.
  LoadedCapture stepped = load_text(capture_text(c));
  EXPECT_GT(stepped.report.lines.of(capture::LineKind::kTimestampBackwards), 1000U);
  ASSERT_EQ(stepped.report.clock_segments.size(), 2U) << stepped.report.text();
  EXPECT_EQ(stepped.report.clock_segments[1].offset_us, -5'000'000);
  auto r = replay_estimator(stepped, default_firmware_config());
  ASSERT_TRUE(r) << r.error() << stepped.report.text();
  EXPECT_LE(r->input.ins_rx.stale + r->input.ins_rx.future, 4U);
  EXPECT_EQ(r->steps_not_after, 0U);
  EXPECT_GT(fused_after(*r, 8.5), 250U);  // the last 1.5 s
  EXPECT_TRUE(r->states.back().aligned);
}

TEST(ClockOffset, AGimbalClockGoingBackIsReportedWithItsLine) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  const std::size_t from = nth_est_time(c, 1200);
  for (std::size_t i = from; i < c.frames.size(); ++i) {
    can::EstTime t;
    if (decode(c.frames[i], t)) {
      t.step_time_us -= 5'000'000U;  // as if the gimbal restarted its clock
      encode_into(c.frames[i], t);
    }
  }
  find_clock_offset(c);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_GT(r->steps_not_after, 700U);
  // The step is complete on the last of its four frames: at most 3 lines after its GMB_EstTime.
  EXPECT_GE(r->steps_not_after_first_line, c.frames[from].line);
  EXPECT_LE(r->steps_not_after_first_line, c.frames[from].line + 3);
  ASSERT_FALSE(r->problems.empty());
  EXPECT_NE(r->problems.front().find("went back"), std::string::npos) << r->problems.front();
  EXPECT_NE(r->problems.front().find(std::to_string(r->steps_not_after_first_line)),
            std::string::npos);
}

}  // namespace
}  // namespace gimbal::replay
