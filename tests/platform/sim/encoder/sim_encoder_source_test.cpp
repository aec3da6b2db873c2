// The simulated encoder disks: edges at their interpolated times, index once a revolution,
// the levels behind read_line(), and every injected fault.
#include "gimbal/platform/sim/sim_encoder_source.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim_encoder_test_support.hpp"

namespace gimbal::sim {
namespace {

constexpr double kPi = std::numbers::pi;

using test::counts_to_rad;
using test::drain;
using test::one_channel;

TEST(SimEncoderSource, EdgesAtInterpolatedTimesWithTheirKinds) {
  SimEncoderSource s(one_channel(10));
  s.reset(0, std::array<double, 1>{0.0});  // cell 0: A high, B low
  EXPECT_TRUE(*s.read_line(0));
  EXPECT_FALSE(*s.read_line(1));
  s.advance(1000, counts_to_rad(2.5, 10));  // crosses counts 1 and 2 at 400 and 800 ns
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 4U);  // with the index pulse over [0.25, 0.75) counts: 100 to 300 ns
  EXPECT_EQ(ev[0].time_ns, 100U);
  EXPECT_EQ(ev[0].line, 2);
  EXPECT_EQ(ev[0].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[1].time_ns, 300U);
  EXPECT_EQ(ev[1].line, 2);
  EXPECT_EQ(ev[1].edge, hal::Edge::kFalling);
  EXPECT_EQ(ev[2].time_ns, 400U);
  EXPECT_EQ(ev[2].line, 1);  // B rises into cell 1 (AB = 11)
  EXPECT_EQ(ev[2].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[3].time_ns, 800U);
  EXPECT_EQ(ev[3].line, 0);  // A falls into cell 2 (AB = 01)
  EXPECT_EQ(ev[3].edge, hal::Edge::kFalling);
  EXPECT_FALSE(*s.read_line(0));
  EXPECT_TRUE(*s.read_line(1));
  EXPECT_EQ(s.read_line(3).error(), hal::Error::kInvalidArgument);
}

TEST(SimEncoderSource, OneRevolutionGivesFourEdgesPerLineAndOneIndexPulse) {
  for (const std::int8_t dir : {std::int8_t{1}, std::int8_t{-1}}) {
    SimEncoderSource s(one_channel(100, dir));
    s.reset(0, std::array<double, 1>{-0.01});
    std::uint64_t t = 0;
    for (int k = 1; k <= 100; ++k) {  // one revolution in 100 steps, crossing +-pi
      t += 10'000;
      s.advance(t, -0.01 + 2.0 * kPi * k / 100.0);
    }
    const auto ev = drain(s);
    std::array<int, 3> per_line{};
    std::uint64_t last = 0;
    for (const auto& e : ev) {
      ++per_line[e.line];
      EXPECT_GE(e.time_ns, last);
      last = e.time_ns;
    }
    EXPECT_EQ(per_line[0], 200) << int{dir};
    EXPECT_EQ(per_line[1], 200) << int{dir};
    EXPECT_EQ(per_line[2], 2) << int{dir};
    EXPECT_NEAR(s.phase_counts(0), dir * (400.0 - 400.0 * 0.01 / (2.0 * kPi)), 1e-6) << int{dir};
  }
}

TEST(SimEncoderSource, ReverseMotionReversesTheEdgeKinds) {
  SimEncoderSource s(one_channel(10));
  s.reset(0, std::array<double, 1>{counts_to_rad(2.5, 10)});
  s.advance(1000, 0.0);
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 4U);
  EXPECT_EQ(ev[0].time_ns, 200U);
  EXPECT_EQ(ev[0].line, 0);  // A rises back into cell 1
  EXPECT_EQ(ev[0].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[1].time_ns, 600U);
  EXPECT_EQ(ev[1].line, 1);  // B falls back into cell 0
  EXPECT_EQ(ev[1].edge, hal::Edge::kFalling);
  EXPECT_EQ(ev[2].time_ns, 700U);
  EXPECT_EQ(ev[2].line, 2);  // index: entered from above, rises at 0.75 counts
  EXPECT_EQ(ev[2].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[3].edge, hal::Edge::kFalling);
  EXPECT_FALSE(*s.read_line(2));
}

TEST(SimEncoderSource, WrappedAngleStepsTheShortWay) {
  SimEncoderSource s(one_channel(10000));
  s.reset(0, std::array<double, 1>{kPi - 1e-3});
  s.advance(1000, -kPi + 1e-3);  // 2e-3 rad forward, not a revolution back
  const auto ev = drain(s);
  EXPECT_NEAR(static_cast<double>(ev.size()), 2e-3 / counts_to_rad(1.0, 10000), 1.0);
}

TEST(SimEncoderSource, GlitchAddsAPulseOnItsLine) {
  SimEncoderSource s(one_channel(10));
  s.reset(0, std::array<double, 1>{0.0});
  s.inject_glitch(0, SimLine::kB, 50);
  s.advance(1000, 0.0);
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].time_ns, 500U);
  EXPECT_EQ(ev[0].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[1].time_ns, 550U);
  EXPECT_EQ(ev[1].edge, hal::Edge::kFalling);
  EXPECT_EQ(s.stats().glitch_edges, 2U);
  EXPECT_FALSE(*s.read_line(1));
}

TEST(SimEncoderSource, SimultaneousGivesBothLinesOneTimestamp) {
  SimEncoderSource s(one_channel(10));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.inject_simultaneous(0);
  s.advance(1000, counts_to_rad(2.5, 10));
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 3U);  // index fall at 0.75 counts, then B and A at one time
  EXPECT_EQ(ev[0].line, 2);
  EXPECT_EQ(ev[1].time_ns, ev[2].time_ns);
  EXPECT_NE(ev[1].line, ev[2].line);
  EXPECT_EQ(s.stats().simultaneous, 1U);
}

TEST(SimEncoderSource, DroppedEdgesChangeTheLineButQueueNothing) {
  SimEncoderSource s(one_channel(10));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.drop_edges(0, 1);
  s.advance(1000, counts_to_rad(2.5, 10));
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].line, 2);      // the index fall
  EXPECT_EQ(ev[1].line, 0);      // the B edge was dropped, the A edge came
  EXPECT_TRUE(*s.read_line(1));  // B did rise
  EXPECT_EQ(s.stats().edges_dropped, 1U);
}

TEST(SimEncoderSource, StormAndQueueOverflow) {
  SimEncoderConfig c = one_channel(10);
  c.queue_capacity = 50;
  SimEncoderSource s(c);
  s.reset(0, std::array<double, 1>{0.0});
  s.inject_storm(0, SimLine::kA, 40, 20);  // 80 edges in 800 ns
  s.advance(1000, 0.0);
  EXPECT_EQ(s.stats().glitch_edges, 80U);
  EXPECT_EQ(s.pending(), 50U);
  EXPECT_EQ(s.overflows(), 30U);
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 50U);
  EXPECT_EQ(ev.front().time_ns, 1U);  // the oldest are kept
  EXPECT_TRUE(*s.read_line(0));       // the storm ends where it began
}

}  // namespace
}  // namespace gimbal::sim
