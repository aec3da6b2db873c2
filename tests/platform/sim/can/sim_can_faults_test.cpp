// Fault injection on the simulated bus, seen through the CAN receiver of drivers/can.
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim::can {
namespace {

namespace dc = gimbal::drivers::can;

constexpr std::uint64_t kPeriodNs = 5'000'000;

class SimCanFaultsTest : public ::testing::Test {
 protected:
  ManualClock clock;
  SimCanWire wire{clock};
  SimCanNode ins{wire, 64};
  SimCanNode gimbal{wire, 64, 2'000'000};  // bus-off recovery takes 2 ms
  dc::HostTransmitter tx;
  dc::GimbalReceiver rx{dc::RxConfig{50'000, 1'000, 3}};

  void setup_clock() { clock.set_ns(1'000'000'000); }

  // One INS_Rates2 frame, valid now, then one period passes.
  hal::Status send_rates(double r_rad_s) {
    dc::InsRates2 m;
    m.r_rad_s = r_rad_s;
    m.time_tag_us = static_cast<std::uint32_t>((clock.now_ns() / 1000U) % dc::kTimeTagModulo);
    const hal::Status s = ins.send(dc::to_hal(tx.encode_next(m)));
    clock.advance_ns(kPeriodNs);
    return s;
  }
  std::size_t drain() { return dc::drain(gimbal, rx, 64); }
  const dc::RxCounters& counts() const { return rx.counters_of<dc::InsRates2>(); }
};

TEST_F(SimCanFaultsTest, CleanBusDeliversEveryFrame) {
  setup_clock();
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(send_rates(0.01 * i).has_value());
  }
  EXPECT_EQ(drain(), 20U);
  EXPECT_EQ(counts().accepted, 20U);
  EXPECT_EQ(counts().rejected(), 0U);
  EXPECT_EQ(rx.latest<dc::InsRates2>().updates, 20U);
}

TEST_F(SimCanFaultsTest, DroppedFramesShowAsACounterGap) {
  setup_clock();
  ASSERT_TRUE(wire.add_fault({FaultKind::kDrop, dc::InsRates2::kId, 0x7FF, 2}).has_value());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(send_rates(0.1).has_value());
  }
  EXPECT_EQ(drain(), 3U);
  EXPECT_EQ(wire.counters().dropped, 2U);
  EXPECT_EQ(counts().accepted, 3U);
  EXPECT_EQ(counts().frames_lost, 0U);  // the first two were lost before any reference
  ASSERT_TRUE(wire.add_fault({FaultKind::kDrop, dc::InsRates2::kId, 0x7FF, 1}).has_value());
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(send_rates(0.1).has_value());
  }
  EXPECT_EQ(drain(), 1U);
  EXPECT_EQ(counts().accepted_after_gap, 1U);
  EXPECT_EQ(counts().frames_lost, 1U);
}

TEST_F(SimCanFaultsTest, LateFramesArriveLaterAndAreRejectedWhenStale) {
  setup_clock();
  FaultRule late{FaultKind::kDelay, dc::InsRates2::kId, 0x7FF, 1};
  late.delay_ns = 60'000'000;  // 60 ms > the 50 ms age limit
  ASSERT_TRUE(wire.add_fault(late).has_value());
  const std::uint64_t sent_ns = clock.now_ns();
  ASSERT_TRUE(send_rates(0.2).has_value());
  EXPECT_EQ(drain(), 0U);  // still in flight
  clock.advance_ns(60'000'000);
  auto f = gimbal.receive();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->rx_time_ns, sent_ns + 60'000'000);
  EXPECT_EQ(rx.receive(f->id, f->extended, f->data.data(), f->dlc, f->rx_time_ns / 1000U),
            dc::RxVerdict::kStale);
  EXPECT_EQ(wire.counters().delayed, 1U);
  EXPECT_FALSE(rx.latest<dc::InsRates2>().valid);
}

TEST_F(SimCanFaultsTest, CorruptedByteIsABadCrcAndKeepsTheGoodValue) {
  setup_clock();
  ASSERT_TRUE(send_rates(0.3).has_value());
  FaultRule corrupt{FaultKind::kCorrupt, 0, 0, 1};
  corrupt.byte_index = 5;
  corrupt.xor_mask = 0x40;
  ASSERT_TRUE(wire.add_fault(corrupt).has_value());
  ASSERT_TRUE(send_rates(-0.3).has_value());
  EXPECT_EQ(drain(), 2U);
  EXPECT_EQ(counts().bad_crc, 1U);
  EXPECT_NEAR(rx.latest<dc::InsRates2>().value.r_rad_s, 0.3, 1e-3);
}

TEST_F(SimCanFaultsTest, DuplicatedFrameIsARepeatedCounter) {
  setup_clock();
  ASSERT_TRUE(wire.add_fault({FaultKind::kDuplicate, dc::InsRates2::kId, 0x7FF, 1}).has_value());
  ASSERT_TRUE(send_rates(0.4).has_value());
  EXPECT_EQ(drain(), 2U);
  EXPECT_EQ(wire.counters().duplicated, 1U);
  EXPECT_EQ(counts().accepted, 1U);
  EXPECT_EQ(counts().repeated_counter, 1U);
}

TEST_F(SimCanFaultsTest, BusOffStopsTrafficUntilRecoveredAfterTheRecoveryTime) {
  setup_clock();
  gimbal.force_bus_off();
  EXPECT_EQ(gimbal.state(), hal::BusState::kBusOff);
  EXPECT_EQ(gimbal.counters().bus_off_events, 1U);
  EXPECT_EQ(gimbal.send(dc::to_hal(dc::encode(dc::CmdCage{}, 0))).error(), hal::Error::kBusOff);
  ASSERT_TRUE(send_rates(0.5).has_value());  // the INS still sends; the gimbal hears nothing
  EXPECT_EQ(drain(), 0U);

  ASSERT_TRUE(gimbal.recover().has_value());
  EXPECT_EQ(gimbal.state(), hal::BusState::kBusOff);  // 2 ms recovery
  clock.advance_ns(2'000'000);
  EXPECT_EQ(gimbal.state(), hal::BusState::kBusOff);  // state() only reports
  ASSERT_TRUE(send_rates(0.6).has_value());           // the node restarts on its next access
  EXPECT_EQ(drain(), 1U);
  EXPECT_EQ(gimbal.state(), hal::BusState::kErrorActive);
  EXPECT_TRUE(gimbal.send(dc::to_hal(dc::encode(dc::CmdCage{}, 0))).has_value());
  EXPECT_NEAR(rx.latest<dc::InsRates2>().value.r_rad_s, 0.6, 1e-3);
}

}  // namespace
}  // namespace gimbal::sim::can
