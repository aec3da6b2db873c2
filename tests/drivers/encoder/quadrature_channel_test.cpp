// One encoder channel fed edge by edge: counting, illegal transitions, glitches, the index and
// the rate estimate.
#include "gimbal/drivers/encoder/quadrature_channel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/encoder/quadrature.hpp"
#include "quadrature_disk.hpp"

namespace gimbal::drivers::encoder {
namespace {

using test::Disk;
using test::kEdgeNs;
using test::test_config;

TEST(QuadratureChannel, EveryTransitionFromEveryStateBothDirections) {
  for (std::uint8_t s = 0; s < 4; ++s) {
    for (const int dir : {+1, -1}) {
      QuadratureChannel ch(test_config());
      Disk disk(ch, s);
      disk.step(dir);
      disk.finish();
      EXPECT_EQ(ch.position_counts(), dir) << "state " << int{s} << " dir " << dir;
      EXPECT_EQ(ch.counters().illegal_no_change + ch.counters().illegal_both_lines, 0U);
    }
  }
}

TEST(QuadratureChannel, ManyCountsBothWaysReturnToZero) {
  QuadratureChannel ch(test_config());
  Disk disk(ch);
  for (int i = 0; i < 1003; ++i) disk.step(+1);
  for (int i = 0; i < 1003; ++i) disk.step(-1);
  disk.finish();
  EXPECT_EQ(ch.position_counts(), 0);
  EXPECT_EQ(ch.counters().counts_forward, 1003U);
  EXPECT_EQ(ch.counters().counts_backward, 1003U);
  EXPECT_FALSE(ch.fault_since_index());
}

TEST(QuadratureChannel, EdgeThatDoesNotChangeTheStateIsCountedAndIgnored) {
  QuadratureChannel ch(test_config());
  Disk disk(ch, 0b00);
  disk.edge(LineRole::kA, false);  // A already low
  disk.edge(LineRole::kB, false);  // B already low
  disk.finish();
  EXPECT_EQ(ch.position_counts(), 0);
  EXPECT_EQ(ch.counters().illegal_no_change, 2U);
  EXPECT_EQ(ch.ab_state(), 0b00);
  EXPECT_TRUE(ch.fault_since_index());
}

TEST(QuadratureChannel, BothLinesAtOnceIsIllegalAndResynchronizes) {
  QuadratureChannel ch(test_config());
  ch.start(0b00);
  ch.on_edge({1000, LineRole::kA, true});
  ch.on_edge({1000, LineRole::kB, true});  // same timestamp: 00 -> 11
  ch.finish_poll(100'000);
  EXPECT_EQ(ch.position_counts(), 0);
  EXPECT_EQ(ch.counters().illegal_both_lines, 1U);
  EXPECT_EQ(ch.ab_state(), 0b11);
  // Decoding goes on from the new state: 11 -> 01 is +1.
  ch.on_edge({200'000, LineRole::kA, false});
  ch.finish_poll(300'000);
  EXPECT_EQ(ch.position_counts(), 1);
}

TEST(QuadratureChannel, GlitchInsideTheFilterIsDroppedOutsideItCancels) {
  QuadratureChannel ch(test_config());
  ch.start(0b00);
  ch.on_edge({1000, LineRole::kA, true});
  ch.on_edge({1500, LineRole::kA, false});  // 500 ns pulse < 1000 ns filter
  ch.finish_poll(100'000);
  EXPECT_EQ(ch.counters().glitches, 1U);
  EXPECT_EQ(ch.counters().counts_forward, 0U);
  ch.on_edge({200'000, LineRole::kB, true});
  ch.on_edge({205'000, LineRole::kB, false});  // 5 us: decoded, -1 then +1
  ch.finish_poll(300'000);
  EXPECT_EQ(ch.counters().glitches, 1U);
  EXPECT_EQ(ch.counters().counts_backward, 1U);
  EXPECT_EQ(ch.counters().counts_forward, 1U);
  EXPECT_EQ(ch.position_counts(), 0);
  EXPECT_FALSE(ch.fault_since_index());
}

TEST(QuadratureChannel, HeldEdgeWaitsForThePairingWindowOnly) {
  QuadratureChannel ch(test_config());
  ch.start(0b00);
  ch.on_edge({1000, LineRole::kA, true});
  ch.finish_poll(1500);  // within 1 us: may still pair
  EXPECT_EQ(ch.position_counts(), 0);
  ch.finish_poll(5000);
  EXPECT_EQ(ch.position_counts(), 1);
}

TEST(QuadratureChannel, FirstIndexLatchesLaterIndexesCheck) {
  QuadratureChannel ch(test_config());
  Disk disk(ch);
  disk.step(+1);  // 00 -> 10: the gated index state
  for (int i = 0; i < 57; ++i) disk.step(+1);
  EXPECT_FALSE(ch.index_seen());
  for (int i = 0; i < 400 - 58 + 1; ++i) disk.step(+1);  // back into the gated state, 10
  disk.index_pulse();
  disk.finish();
  EXPECT_TRUE(ch.index_seen());
  EXPECT_EQ(ch.position_counts(), 0);
  EXPECT_EQ(ch.count(), 0U);
  for (int turn = 0; turn < 3; ++turn) {
    for (int i = 0; i < 400; ++i) disk.step(+1);
    disk.index_pulse();
  }
  for (int i = 0; i < 800; ++i) disk.step(-1);
  disk.index_pulse();
  disk.finish();
  EXPECT_EQ(ch.counters().index_pulses, 5U);
  EXPECT_EQ(ch.counters().index_mismatches, 0U);
  EXPECT_EQ(ch.position_counts(), 400);
  EXPECT_EQ(ch.count(), 0U);
}

TEST(QuadratureChannel, IndexMismatchIsCountedAndRelatched) {
  for (const bool reindex : {true, false}) {
    EncoderConfig c = test_config();
    c.index_ab_state = -1;
    c.reindex_on_mismatch = reindex;
    QuadratureChannel ch(c);
    Disk disk(ch);
    disk.index_pulse();
    for (int i = 0; i < 398; ++i) disk.step(+1);  // two counts short of a revolution
    disk.index_pulse();
    disk.finish();
    EXPECT_EQ(ch.counters().index_mismatches, 1U);
    EXPECT_EQ(ch.count(), reindex ? 0U : 398U);
    EXPECT_EQ(ch.fault_since_index(), !reindex);
  }
}

TEST(QuadratureChannel, IndexOutsideItsGatedStateIsRejected) {
  QuadratureChannel ch(test_config());
  Disk disk(ch);  // state 00, gate is 10
  disk.index_pulse();
  disk.finish();
  EXPECT_FALSE(ch.index_seen());
  EXPECT_EQ(ch.counters().index_rejected, 1U);
}

TEST(QuadratureChannel, RateFromEdgeTimesThenBoundedThenZero) {
  QuadratureChannel ch(test_config());
  Disk disk(ch);
  for (int i = 0; i < 10; ++i) disk.step(+1);
  ch.finish_poll(disk.t_ + 2000);
  for (int i = 0; i < 10; ++i) disk.step(+1);
  ch.finish_poll(disk.t_ + 2000);
  const double expected = counts_to_rate_rad_s(1e9 / kEdgeNs, 400, 1);
  EXPECT_NEAR(ch.rate_rad_s(), expected, 1e-9 * expected);
  // No edge for 10 edge periods: at most one count in that time.
  ch.finish_poll(disk.t_ + 10 * kEdgeNs);
  EXPECT_NEAR(ch.rate_rad_s(), expected / 10.0, 1e-9 * expected);
  ch.finish_poll(disk.t_ + test_config().standstill_timeout_ns);
  EXPECT_EQ(ch.rate_rad_s(), 0.0);
}

TEST(QuadratureChannel, RateSignFollowsDirectionConfig) {
  EncoderConfig c = test_config();
  c.direction = -1;
  QuadratureChannel ch(c);
  Disk disk(ch);
  disk.step(+1);
  ch.finish_poll(disk.t_ + 2000);
  for (int i = 0; i < 5; ++i) disk.step(+1);
  ch.finish_poll(disk.t_ + 2000);
  EXPECT_LT(ch.rate_rad_s(), 0.0);
  EXPECT_LT(ch.angle_rad(), 0.0);
}

}  // namespace
}  // namespace gimbal::drivers::encoder
