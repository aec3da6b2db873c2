// The recording tap: FrameQueue (bounded SPSC, overflow counted), RecordingCanBus (every frame
// sent and received copied, nothing changed for the caller) and CaptureRecorder (candump lines
// that read back frame for frame, monotonic times, comments, a writer thread).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gimbal/capture/reader.hpp"
#include "gimbal/capture/recorder.hpp"
#include "gimbal/firmware/recording/recording_can_bus.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal {
namespace {

hal::CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 3;
  f.data = {b0, 0x22, 0x33};
  return f;
}

TEST(FrameQueue, KeepsOrderAndCountsOverflowWithoutLosingWhatItHolds) {
  fw::FrameQueue<4> q;
  for (std::uint8_t i = 0; i < 6; ++i) {
    const bool ok = q.push({.frame = frame(0x100, i), .time_ns = i});
    EXPECT_EQ(ok, i < 4) << int(i);
  }
  EXPECT_EQ(q.size(), 4U);
  EXPECT_EQ(q.overflows(), 2U);
  EXPECT_EQ(q.pushed(), 4U);
  fw::RecordedFrame r;
  for (std::uint8_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(r));
    EXPECT_EQ(r.frame.data[0], i);  // the first four kept, in order
  }
  EXPECT_FALSE(q.pop(r));
  EXPECT_TRUE(q.push({.frame = frame(0x100, 9)}));  // room again after the pops
}

TEST(FrameQueue, OneProducerOneConsumerThreadsLoseNothingWhenTheConsumerKeepsUp) {
  static fw::FrameQueue<1024> q;  // static: 48 KiB is too much for a test's stack
  constexpr std::uint32_t kN = 200'000;
  std::thread producer([] {
    for (std::uint32_t i = 0; i < kN;) {
      if (q.push({.frame = frame(0x100, 0), .time_ns = i})) {
        ++i;
      }
    }
  });
  std::uint64_t expect = 0;
  fw::RecordedFrame r;
  while (expect < kN) {
    if (q.pop(r)) {
      ASSERT_EQ(r.time_ns, expect);
      ++expect;
    }
  }
  producer.join();
  EXPECT_EQ(q.pushed(), kN);
}

struct Bench {
  sim::SimClock clock{1'000'000};
  sim::can::SimCanWire wire{clock};
  sim::can::SimCanNode a{wire, 16};
  sim::can::SimCanNode b{wire, 16};
  fw::RecordQueue queue;
};

TEST(RecordingCanBus, CopiesSentAndReceivedFramesAndChangesNothingForTheCaller) {
  static Bench bench;  // the queue is 400 KiB
  fw::RecordingCanBus tap(bench.a, bench.clock, bench.queue);
  ASSERT_TRUE(tap.send(frame(0x301, 1)));
  bench.clock.advance_ns(500'000);
  ASSERT_TRUE(bench.b.send(frame(0x100, 2)));
  bench.clock.advance_ns(500'000);
  bench.wire.deliver_due();
  auto got = tap.receive();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->id, 0x100U);
  EXPECT_FALSE(tap.receive());  // nothing more: the error comes through unrecorded
  // A frame the bus refuses is not recorded.
  hal::CanFrame bad = frame(0x800, 0);
  EXPECT_FALSE(tap.send(bad));

  fw::RecordedFrame r;
  ASSERT_TRUE(bench.queue.pop(r));
  EXPECT_EQ(r.direction, fw::FrameDirection::kTx);
  EXPECT_EQ(r.frame.id, 0x301U);
  EXPECT_EQ(r.time_ns, 1'000'000U);
  ASSERT_TRUE(bench.queue.pop(r));
  EXPECT_EQ(r.direction, fw::FrameDirection::kRx);
  EXPECT_EQ(r.frame.id, 0x100U);
  EXPECT_EQ(r.time_ns, got->rx_time_ns);
  EXPECT_FALSE(bench.queue.pop(r));
  EXPECT_EQ(tap.counters().tx_frames, bench.a.counters().tx_frames);
}

std::vector<capture::CaptureLine> read_all(const std::string& text, capture::ReaderStats& stats) {
  std::istringstream in(text);
  capture::CaptureReader reader(in);
  std::vector<capture::CaptureLine> lines;
  while (auto l = reader.next()) {
    lines.push_back(*l);
  }
  stats = reader.stats();
  return lines;
}

TEST(CaptureRecorder, WritesLinesThatReadBackWithDirectionsAndMonotonicTimes) {
  static fw::RecordQueue queue;
  std::ostringstream out;
  capture::CaptureRecorder rec(out, "vcan0", queue);
  rec.comment("gimbal capture\nwith a newline");
  ASSERT_TRUE(queue.push(
      {.frame = frame(0x100, 1), .time_ns = 2'000'500, .direction = fw::FrameDirection::kRx}));
  ASSERT_TRUE(queue.push(
      {.frame = frame(0x301, 2), .time_ns = 2'001'000, .direction = fw::FrameDirection::kTx}));
  // Received 1 us before the send above but read after it: written at the send's time.
  ASSERT_TRUE(queue.push(
      {.frame = frame(0x101, 3), .time_ns = 2'000'000, .direction = fw::FrameDirection::kRx}));
  EXPECT_EQ(rec.drain(), 3U);
  rec.stop();
  const capture::RecorderStats s = rec.stats();
  EXPECT_EQ(s.written, 3U);
  EXPECT_EQ(s.clamped, 1U);
  EXPECT_EQ(s.comments, 1U);

  capture::ReaderStats rs;
  const auto lines = read_all(out.str(), rs);
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[0].kind, capture::LineKind::kComment);
  EXPECT_EQ(rs.frames(), 3U);
  EXPECT_EQ(rs.rejected(), 0U);
  EXPECT_EQ(lines[1].frame.time_us, 2000U);
  EXPECT_EQ(lines[1].frame.direction, capture::Direction::kRx);
  EXPECT_EQ(lines[1].frame.iface, "vcan0");
  EXPECT_EQ(lines[2].frame.direction, capture::Direction::kTx);
  EXPECT_EQ(lines[2].frame.id, 0x301U);
  EXPECT_EQ(lines[3].frame.time_us, 2001U);  // clamped
  EXPECT_EQ(lines[3].frame.data[0], 3);
  EXPECT_NE(out.str().find("# gimbal capture with a newline\n"), std::string::npos);
}

TEST(CaptureRecorder, ThreadDrainsWhileTheProducerRunsAndReportsOverflow) {
  static fw::RecordQueue queue;
  std::ostringstream out;
  capture::CaptureRecorder rec(out, "can0", queue);
  rec.start(std::chrono::milliseconds(1));
  constexpr std::uint64_t kN = 50'000;
  std::uint64_t accepted = 0;
  for (std::uint64_t i = 0; i < kN; ++i) {
    accepted += queue.push({.frame = frame(0x100, 0), .time_ns = i * 1000}) ? 1U : 0U;
  }
  rec.stop();
  const capture::RecorderStats s = rec.stats();
  // Every frame is either written or counted as dropped: nothing vanishes.
  EXPECT_EQ(s.written, accepted);
  EXPECT_EQ(s.written + s.overflows, kN);
  capture::ReaderStats rs;
  (void)read_all(out.str(), rs);
  EXPECT_EQ(rs.frames(), accepted);
  EXPECT_EQ(rs.rejected(), 0U);
  EXPECT_NE(rec.summary().find("frames written"), std::string::npos);
}

}  // namespace
}  // namespace gimbal
