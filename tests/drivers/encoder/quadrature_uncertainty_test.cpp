// The count's uncertainty: what each fault does to how far the count may be from the truth,
// and what restores a reference (QuadratureChannel::uncertainty_counts(), referenced()).
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/encoder/quadrature_channel.hpp"
#include "quadrature_disk.hpp"

namespace gimbal::drivers::encoder {
namespace {

using test::Disk;
using test::test_config;

EncoderConfig no_index() {
  EncoderConfig c = test_config();
  c.has_index = false;
  return c;
}

TEST(QuadratureUncertainty, WithoutAnIndexTheStartIsTheReference) {
  QuadratureChannel ch(no_index());
  Disk disk(ch);
  for (int i = 0; i < 57; ++i) disk.step(+1);
  disk.finish();
  EXPECT_TRUE(ch.referenced());
  EXPECT_EQ(ch.uncertainty_counts(), 0U);
}

TEST(QuadratureUncertainty, WithAnIndexNothingIsReferencedBeforeTheIndex) {
  QuadratureChannel ch(test_config());
  Disk disk(ch);
  disk.step(+1);  // 00 -> 10, the gated state
  EXPECT_FALSE(ch.referenced());
  disk.index_pulse();
  disk.finish();
  EXPECT_TRUE(ch.referenced());
}

TEST(QuadratureUncertainty, EachIllegalEdgeAddsAMissedEdgePair) {
  QuadratureChannel ch(no_index());
  Disk disk(ch, 0b00);
  disk.edge(LineRole::kA, false);  // A already low: an edge was missed
  disk.finish();
  EXPECT_FALSE(ch.referenced());
  EXPECT_EQ(ch.uncertainty_counts(), kIllegalEdgeCounts);
  ch.on_edge({disk.t_ + 100'000, LineRole::kA, true});
  ch.on_edge({disk.t_ + 100'000, LineRole::kB, true});  // 00 -> 11: both lines at once
  ch.finish_poll(disk.t_ + 200'000);
  EXPECT_EQ(ch.uncertainty_counts(), 2 * kIllegalEdgeCounts);
}

TEST(QuadratureUncertainty, AGlitchTheFilterDropsCostsNothing) {
  QuadratureChannel ch(no_index());
  ch.start(0b00);
  ch.on_edge({1000, LineRole::kA, true});
  ch.on_edge({1500, LineRole::kA, false});
  ch.finish_poll(100'000);
  EXPECT_TRUE(ch.referenced());
}

TEST(QuadratureUncertainty, StormsLostEventsAndRestartsLoseTheCount) {
  for (int kind = 0; kind < 3; ++kind) {
    QuadratureChannel ch(no_index());
    Disk disk(ch);
    for (int i = 0; i < 10; ++i) disk.step(+1);
    disk.finish();
    if (kind == 0) {
      ch.mark_storm();
    } else if (kind == 1) {
      ch.mark_fault();
    } else {
      ch.start(ch.ab_state());
    }
    EXPECT_EQ(ch.uncertainty_counts(), kCountLost) << kind;
    EXPECT_FALSE(ch.referenced()) << kind;
    EXPECT_EQ(ch.position_counts(), 10) << kind << ": the count itself is kept";
  }
}

TEST(QuadratureUncertainty, TheUncertaintySaturatesAtLost) {
  QuadratureChannel ch(no_index());
  ch.start(0b00);
  ch.mark_fault();
  ch.on_edge({1000, LineRole::kA, false});  // an illegal edge on top of a lost count
  ch.finish_poll(100'000);
  EXPECT_EQ(ch.uncertainty_counts(), kCountLost);
}

TEST(QuadratureUncertainty, AnIndexThatConfirmsOrRelatchesRestoresTheReference) {
  for (const bool reindex : {true, false}) {
    EncoderConfig c = test_config();
    c.index_ab_state = -1;
    c.reindex_on_mismatch = reindex;
    QuadratureChannel ch(c);
    Disk disk(ch);
    disk.index_pulse();
    ch.mark_fault();
    for (int i = 0; i < 398; ++i) disk.step(+1);  // two counts short of a revolution
    disk.index_pulse();
    disk.finish();
    EXPECT_EQ(ch.referenced(), reindex) << reindex;
    // Kept without re-latching: the index measured the count 2 off, and it stays that far off
    // (the lost-count state before is replaced by what the index measured).
    EXPECT_EQ(ch.uncertainty_counts(), reindex ? 0U : 2U) << reindex;
  }
}

TEST(QuadratureUncertainty, ClearFaultVouchesForTheCount) {
  QuadratureChannel ch(no_index());
  ch.start(0b00);
  ch.mark_storm();
  ch.clear_fault();
  EXPECT_TRUE(ch.referenced());
}

}  // namespace
}  // namespace gimbal::drivers::encoder
