// The encoder faults added for the fault schedule (docs/firmware/faults.md): several illegal
// (simultaneous) pairs armed at once, a missing index, the storm truth and what is pending.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "gimbal/platform/sim/sim_encoder_source.hpp"
#include "sim_encoder_test_support.hpp"

namespace gimbal::sim {
namespace {

using test::counts_to_rad;
using test::drain;

SimEncoderConfig channel_of(std::uint32_t lines, bool has_index = true) {
  return test::one_channel(lines, 1, has_index);
}

TEST(SimEncoderFaults, SeveralSimultaneousPairsAreSpentOneAfterTheOther) {
  SimEncoderSource s(channel_of(10, false));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.inject_simultaneous(0, 2);
  EXPECT_EQ(s.pending_faults(), 2U);
  s.advance(1000, counts_to_rad(4.5, 10));  // four A/B edges: two pairs
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 4U);
  EXPECT_EQ(ev[0].time_ns, ev[1].time_ns);
  EXPECT_EQ(ev[2].time_ns, ev[3].time_ns);
  EXPECT_NE(ev[1].time_ns, ev[2].time_ns);
  EXPECT_EQ(s.stats().simultaneous, 2U);
  EXPECT_EQ(s.pending_faults(), 0U);
}

TEST(SimEncoderFaults, AnArmedPairWaitsForMotion) {  // and is kept across steps
  SimEncoderSource s(channel_of(10, false));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.inject_simultaneous(0, 1);
  s.advance(1000, counts_to_rad(0.5, 10));  // standing still: nothing to merge
  EXPECT_EQ(s.pending_faults(), 1U);
  s.advance(2000, counts_to_rad(2.5, 10));
  EXPECT_EQ(s.stats().simultaneous, 1U);
  EXPECT_EQ(s.pending_faults(), 0U);
}

TEST(SimEncoderFaults, APairWaitsForAStepWithBothEdgesAndTheSecondComesEarly) {
  SimEncoderSource s(channel_of(10, false));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.inject_simultaneous(0, 1);
  s.advance(1000, counts_to_rad(1.5, 10));  // one edge (B at 500 ns): no pair in this step
  EXPECT_EQ(drain(s).size(), 1U);
  EXPECT_EQ(s.pending_faults(), 1U);
  s.advance(2000, counts_to_rad(3.5, 10));  // A at 1250 ns, B at 1750 ns: B comes at 1250
  const auto ev = drain(s);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].line, 0);
  EXPECT_EQ(ev[1].line, 1);
  EXPECT_EQ(ev[0].time_ns, 1250U);
  EXPECT_EQ(ev[1].time_ns, 1250U);
  EXPECT_EQ(s.pending_faults(), 0U);
}

TEST(SimEncoderFaults, AnIllegalEdgeComesWithAPulseOnTheOtherLine) {
  SimEncoderSource s(channel_of(10, false));
  s.reset(0, std::array<double, 1>{counts_to_rad(0.5, 10)});
  s.inject_illegal(0, 2, 100);
  EXPECT_EQ(s.pending_faults(), 2U);
  s.advance(1000, counts_to_rad(1.5, 10));  // B at 500 ns, and A with it for 100 ns
  auto ev = drain(s);
  ASSERT_EQ(ev.size(), 3U);
  EXPECT_EQ(ev[0].line, 1);
  EXPECT_EQ(ev[0].edge, hal::Edge::kRising);
  EXPECT_EQ(ev[1].line, 0);
  EXPECT_EQ(ev[1].time_ns, 500U);
  EXPECT_EQ(ev[1].edge, hal::Edge::kFalling);  // A was high in cell 0..1
  EXPECT_EQ(ev[2].line, 0);
  EXPECT_EQ(ev[2].time_ns, 600U);
  EXPECT_EQ(ev[2].edge, hal::Edge::kRising);
  EXPECT_TRUE(*s.read_line(0));
  s.advance(2000, counts_to_rad(2.5, 10));  // the second on the next edge (A at 1500 ns)
  ev = drain(s);
  ASSERT_EQ(ev.size(), 3U);
  EXPECT_EQ(ev[1].line, 1);
  EXPECT_EQ(ev[1].time_ns, 1500U);
  EXPECT_EQ(s.stats().illegal, 2U);
  EXPECT_EQ(s.disturbances(0), 2U);
  EXPECT_EQ(s.pending_faults(), 0U);
}

TEST(SimEncoderFaults, ASuppressedIndexChangesTheLineButQueuesNothing) {
  SimEncoderSource s(channel_of(10));
  s.reset(0, std::array<double, 1>{counts_to_rad(-0.5, 10)});
  s.suppress_index(0, 1);
  EXPECT_EQ(s.pending_faults(), 2U);
  s.advance(1000, counts_to_rad(0.5, 10));  // into the index cell: the rising index edge
  auto ev = drain(s);
  ASSERT_EQ(ev.size(), 1U);  // only the A/B edge into cell 0
  EXPECT_NE(ev[0].line, 2);
  EXPECT_TRUE(*s.read_line(2));             // the index line is high all the same
  s.advance(2000, counts_to_rad(1.5, 10));  // out of it: the falling edge, also suppressed
  ev = drain(s);
  ASSERT_EQ(ev.size(), 1U);
  EXPECT_NE(ev[0].line, 2);
  EXPECT_EQ(s.stats().index_suppressed, 2U);
  EXPECT_EQ(s.pending_faults(), 0U);
  // The revolution after: the index is back.
  s.advance(3000, counts_to_rad(15.5, 10));  // steps below half a revolution
  s.advance(4000, counts_to_rad(30.5, 10));
  s.advance(5000, counts_to_rad(41.5, 10));
  ev = drain(s);
  int index_edges = 0;
  for (const hal::EdgeEvent& e : ev) {
    index_edges += e.line == 2 ? 1 : 0;
  }
  EXPECT_EQ(index_edges, 2);
}

TEST(SimEncoderFaults, SuppressingTheIndexOfADiskWithoutOneDoesNothing) {
  SimEncoderSource s(channel_of(10, false));
  s.suppress_index(0, 3);
  EXPECT_EQ(s.pending_faults(), 0U);
}

TEST(SimEncoderFaults, StormStepsAreCountedInARowAndAGlitchIsNoStorm) {
  SimEncoderSource s(channel_of(10, false));
  s.reset(0, std::array<double, 1>{0.0});
  for (std::uint64_t k = 1; k <= 3; ++k) {
    s.inject_storm(0, SimLine::kA, 10, 20);
    EXPECT_EQ(s.pending_faults(), 1U);
    s.advance(k * 1000, 0.0);
  }
  EXPECT_EQ(s.consecutive_storm_steps(), 3U);
  EXPECT_EQ(s.stats().storm_steps, 3U);
  s.inject_glitch(0, SimLine::kB, 50);
  s.advance(4000, 0.0);
  EXPECT_EQ(s.consecutive_storm_steps(), 0U);
  EXPECT_EQ(s.stats().storm_steps, 3U);
  EXPECT_EQ(s.disturbances(0), 31U);  // 3 storms of 10 pulses, one glitch
  EXPECT_EQ(s.pending_faults(), 0U);
  (void)drain(s);
}

}  // namespace
}  // namespace gimbal::sim
