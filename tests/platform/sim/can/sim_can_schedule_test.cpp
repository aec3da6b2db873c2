// The simulated bus's faults as a fault schedule uses them (docs/firmware/faults.md): spent
// rules free their places (100 INS drops, one at a time or in one rule), floods from no node,
// and a bus-off that no recover() ends before its hold.
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim::can {
namespace {

hal::CanFrame frame(std::uint32_t id, std::uint8_t b0 = 0) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = b0;
  return f;
}

class SimCanScheduleTest : public ::testing::Test {
 protected:
  ManualClock clock;
  SimCanWire wire{clock};
  SimCanNode ins{wire, 128};
  SimCanNode gimbal{wire, 128};

  int received(SimCanNode& n) {
    int k = 0;
    while (n.receive().has_value()) {
      ++k;
    }
    return k;
  }
};

TEST_F(SimCanScheduleTest, SpentRulesFreeTheirPlacesSoAHundredDropsFitOneAtATime) {
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(wire.add_fault({FaultKind::kDrop, 0x100, 0x7FF, 1}).has_value()) << i;
    EXPECT_EQ(wire.pending_rules(), 1U);
    ASSERT_TRUE(ins.send(frame(0x100)).has_value());
    EXPECT_EQ(wire.pending_rules(), 0U);
  }
  EXPECT_EQ(wire.counters().dropped, 100U);
  EXPECT_EQ(received(gimbal), 0);
}

TEST_F(SimCanScheduleTest, AHundredDropsPendingAtOnceAndOneRuleWithACountOfAHundred) {
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(wire.add_fault({FaultKind::kDrop, 0x100, 0x7FF, 1}).has_value()) << i;
  }
  ASSERT_TRUE(wire.add_fault({FaultKind::kDrop, 0x101, 0x7FF, 100}).has_value());
  EXPECT_EQ(wire.pending_rules(), 101U);
  for (int i = 0; i < 101; ++i) {
    ASSERT_TRUE(ins.send(frame(0x100)).has_value());
    ASSERT_TRUE(ins.send(frame(0x101)).has_value());
  }
  EXPECT_EQ(wire.counters().dropped, 200U);
  EXPECT_EQ(received(gimbal), 2);  // the 101st of each
  EXPECT_EQ(wire.pending_rules(), 0U);
}

TEST_F(SimCanScheduleTest, TheLimitIsOnPendingRulesAndACountOfZeroIsRefused) {
  for (std::size_t i = 0; i < SimCanWire::kMaxFaultRules; ++i) {
    ASSERT_TRUE(wire.add_fault({FaultKind::kDelay, 0x200, 0x7FF, 1}).has_value()) << i;
  }
  EXPECT_FALSE(wire.add_fault({FaultKind::kDrop, 0x100, 0x7FF, 1}).has_value());
  ASSERT_TRUE(ins.send(frame(0x200)).has_value());  // spends all the delay rules at once
  EXPECT_EQ(wire.pending_rules(), 0U);
  EXPECT_FALSE(wire.add_fault({FaultKind::kDrop, 0x100, 0x7FF, 0}).has_value());
}

TEST_F(SimCanScheduleTest, AFloodComesFromNoNodeAtItsRateUntilItsEnd) {
  clock.set_ns(1'000'000);
  ASSERT_TRUE(
      wire.start_flood({.id = 0x100, .period_ns = 100'000, .until_ns = 2'000'000}).has_value());
  EXPECT_EQ(wire.floods_active(), 1U);
  clock.set_ns(1'250'000);
  ASSERT_TRUE(ins.send(frame(0x101, 7)).has_value());  // at 1.25 ms, between flood frames
  clock.set_ns(1'500'000);
  // Flood frames at 1.0, 1.1, 1.2, 1.3, 1.4, 1.5 ms and the INS frame at 1.25, in time order.
  std::uint64_t last = 0;
  int flood = 0;
  int other = 0;
  while (auto f = gimbal.receive()) {
    EXPECT_GE(f->rx_time_ns, last);
    last = f->rx_time_ns;
    (f->id == 0x100 ? flood : other) += 1;
  }
  EXPECT_EQ(flood, 6);
  EXPECT_EQ(other, 1);
  EXPECT_EQ(received(ins), 6);  // every node hears the flood
  clock.set_ns(5'000'000);
  EXPECT_EQ(received(gimbal), 4);  // 1.6 .. 1.9 ms: none at or after 2 ms
  EXPECT_EQ(wire.floods_active(), 0U);
  EXPECT_EQ(wire.counters().flood_frames, 10U);  // frames, each heard by every node
}

TEST_F(SimCanScheduleTest, AFloodStartsAtItsStartTime) {
  ASSERT_TRUE(wire.start_flood({.id = 0x100, .period_ns = 1000, .start_ns = 5000, .until_ns = 8000})
                  .has_value());
  clock.set_ns(4999);
  EXPECT_EQ(received(gimbal), 0);
  clock.set_ns(9000);
  std::uint64_t first = 0;
  int n = 0;
  while (auto f = gimbal.receive()) {
    first = n++ == 0 ? f->rx_time_ns : first;
  }
  EXPECT_EQ(n, 3);  // 5, 6, 7 us
  EXPECT_EQ(first, 5000U);
}

TEST_F(SimCanScheduleTest, AFloodPassesTheFiltersOfEachNode) {
  const hal::CanFilter only_0x120{0x120, 0x7FF, false};
  ASSERT_TRUE(gimbal.set_filters({&only_0x120, 1}).has_value());
  ASSERT_TRUE(wire.start_flood({.id = 0x000, .period_ns = 1000, .until_ns = 10'000}).has_value());
  clock.set_ns(20'000);
  EXPECT_EQ(received(gimbal), 0);
  EXPECT_EQ(received(ins), 10);
}

TEST_F(SimCanScheduleTest, AtMostEightFloodsAndBadFloodsAreRefused) {
  for (std::size_t i = 0; i < SimCanWire::kMaxFloods; ++i) {
    ASSERT_TRUE(wire.start_flood({.id = 0x300, .period_ns = 1000, .until_ns = 4000}).has_value());
  }
  EXPECT_FALSE(wire.start_flood({.id = 0x300, .period_ns = 1000, .until_ns = 4000}).has_value());
  clock.set_ns(5000);  // the floods are over: their places are free
  EXPECT_TRUE(wire.start_flood({.id = 0x300, .period_ns = 1000, .until_ns = 9000}).has_value());
  EXPECT_FALSE(wire.start_flood({.id = 0x300, .period_ns = 0, .until_ns = 9000}).has_value());
  EXPECT_FALSE(
      wire.start_flood({.id = 0x300, .period_ns = 10, .until_ns = 9000, .dlc = 9}).has_value());
}

TEST_F(SimCanScheduleTest, ABusOffHoldOutlastsEveryRecoverBeforeIt) {
  gimbal.force_bus_off(300'000'000);
  ASSERT_TRUE(gimbal.recover().has_value());
  clock.set_ns(100'000'000);
  ASSERT_TRUE(gimbal.recover().has_value());
  EXPECT_FALSE(gimbal.send(frame(0x300)).has_value());
  EXPECT_EQ(gimbal.state(), hal::BusState::kBusOff);
  clock.set_ns(300'000'000);
  EXPECT_TRUE(
      gimbal.send(frame(0x300)).has_value());  // the last recover() is due and the hold over
  EXPECT_EQ(gimbal.state(), hal::BusState::kErrorActive);
  EXPECT_EQ(gimbal.counters().bus_off_events, 1U);
}

}  // namespace
}  // namespace gimbal::sim::can
