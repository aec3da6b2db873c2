// The simulated bus: delivery to the other nodes, receive timestamps, filters, capacities.
#include "gimbal/sim/can/sim_can_bus.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace gimbal::sim::can {
namespace {

hal::CanFrame frame(std::uint32_t id, std::uint8_t first = 0, bool extended = false) {
  hal::CanFrame f;
  f.id = id;
  f.extended = extended;
  f.dlc = 8;
  f.data = {first, 1, 2, 3, 4, 5, 6, 7};
  return f;
}

class SimCanBusTest : public ::testing::Test {
 protected:
  ManualClock clock;
  SimCanWire wire{clock};
  SimCanNode a{wire, 16};
  SimCanNode b{wire, 16};
  SimCanNode c{wire, 4};
};

TEST_F(SimCanBusTest, AFrameReachesEveryOtherNodeWithTheSendTimeAsReceiveTime) {
  clock.advance_ns(1'234'000);
  ASSERT_TRUE(a.send(frame(0x100, 42)).has_value());
  for (SimCanNode* n : {&b, &c}) {
    auto r = n->receive();
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->id, 0x100U);
    EXPECT_EQ(r->data[0], 42);
    EXPECT_EQ(r->rx_time_ns, 1'234'000U);
  }
  auto own = a.receive();
  ASSERT_FALSE(own.has_value());
  EXPECT_EQ(own.error(), hal::Error::kWouldBlock);
  EXPECT_EQ(a.counters().tx_frames, 1U);
  EXPECT_EQ(b.counters().rx_frames, 1U);
}

TEST_F(SimCanBusTest, FramesArriveInSendOrder) {
  for (std::uint8_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(a.send(frame(0x200, i)).has_value());
    clock.advance_ns(10);
  }
  for (std::uint8_t i = 0; i < 5; ++i) {
    auto r = b.receive();
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->data[0], i);
  }
}

TEST_F(SimCanBusTest, FiltersPassMatchingIdsOfTheirFormatOnly) {
  const std::array<hal::CanFilter, 2> filters{hal::CanFilter{0x100, 0x7F0, false},
                                              hal::CanFilter{0x1234'5678, 0x1FFF'FFFF, true}};
  ASSERT_TRUE(b.set_filters(filters).has_value());
  ASSERT_TRUE(a.send(frame(0x105)).has_value());
  ASSERT_TRUE(a.send(frame(0x120)).has_value());
  ASSERT_TRUE(a.send(frame(0x105, 0, true)).has_value());        // extended, no match
  ASSERT_TRUE(a.send(frame(0x1234'5678, 0, true)).has_value());  // extended match
  auto r1 = b.receive();
  auto r2 = b.receive();
  ASSERT_TRUE(r1.has_value() && r2.has_value());
  EXPECT_EQ(r1->id, 0x105U);
  EXPECT_FALSE(r1->extended);
  EXPECT_EQ(r2->id, 0x1234'5678U);
  EXPECT_FALSE(b.receive().has_value());
  // An empty list receives everything again.
  ASSERT_TRUE(b.set_filters({}).has_value());
  ASSERT_TRUE(a.send(frame(0x7FF)).has_value());
  EXPECT_TRUE(b.receive().has_value());
}

TEST_F(SimCanBusTest, TooManyFiltersAndBadFramesAreRefusedByTheHalContract) {
  std::array<hal::CanFilter, hal::CanBus::kMaxFilters + 1> many{};
  EXPECT_EQ(b.set_filters(many).error(), hal::Error::kInvalidArgument);
  hal::CanFrame f = frame(0x100);
  f.dlc = 9;
  EXPECT_EQ(a.send(f).error(), hal::Error::kInvalidArgument);
  EXPECT_EQ(a.send(frame(0x800)).error(), hal::Error::kInvalidArgument);
}

TEST_F(SimCanBusTest, FullRxQueueDropsAndCounts) {
  for (std::uint8_t i = 0; i < 6; ++i) {
    ASSERT_TRUE(a.send(frame(0x300, i)).has_value());
  }
  ASSERT_TRUE(c.receive().has_value());  // delivers all six: four fit
  EXPECT_EQ(c.counters().rx_dropped, 2U);
  EXPECT_EQ(c.counters().rx_frames, 4U);
  EXPECT_EQ(c.rx_pending(), 3U);
  EXPECT_EQ(b.counters().rx_dropped, 0U);
}

TEST_F(SimCanBusTest, FullWireRefusesSendWithWouldBlock) {
  for (std::size_t i = 0; i < SimCanWire::kMaxInFlight; ++i) {
    ASSERT_TRUE(a.send(frame(0x300)).has_value()) << i;
  }
  auto r = a.send(frame(0x300));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), hal::Error::kWouldBlock);
  EXPECT_EQ(a.counters().tx_dropped, 1U);
  wire.deliver_due();
  EXPECT_EQ(wire.in_flight(), 0U);
  EXPECT_TRUE(a.send(frame(0x300)).has_value());
}

TEST(SimCanWire, AtMostMaxNodesAttach) {
  ManualClock clock;
  SimCanWire wire{clock};
  std::array<SimCanNode*, SimCanWire::kMaxNodes + 1> nodes{};
  alignas(SimCanNode) static unsigned char storage[SimCanWire::kMaxNodes + 1][sizeof(SimCanNode)];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i] = new (storage[i]) SimCanNode(wire, 1);
  }
  EXPECT_TRUE(nodes[SimCanWire::kMaxNodes - 1]->attached());
  EXPECT_FALSE(nodes[SimCanWire::kMaxNodes]->attached());
  for (SimCanNode* n : nodes) {
    n->~SimCanNode();
  }
}

}  // namespace
}  // namespace gimbal::sim::can
