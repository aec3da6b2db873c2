// SocketCAN adapter without a kernel CAN stack: error-frame decoding (pure) and open errors.
// The error-frame bytes are those of <linux/can/error.h>, written out here.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/platform/linux/socketcan_bus.hpp"

namespace {

using gimbal::hal::BusState;
using gimbal::hal::Error;
using gimbal::platform::linux_os::apply_error_frame;
using gimbal::platform::linux_os::CanErrorTracking;
using gimbal::platform::linux_os::note_data_frame;
using gimbal::platform::linux_os::SocketCanBus;

constexpr std::uint32_t kErrFlag = 0x2000'0000U;  // CAN_ERR_FLAG
constexpr std::uint32_t kCrtl = 0x004U;           // CAN_ERR_CRTL: data[1]
constexpr std::uint32_t kBusOff = 0x040U;         // CAN_ERR_BUSOFF
constexpr std::uint32_t kRestarted = 0x100U;      // CAN_ERR_RESTARTED
constexpr std::uint32_t kCnt = 0x200U;            // CAN_ERR_CNT: data[6] TEC, data[7] REC
constexpr std::uint8_t kCrtlRxOverflow = 0x01U;   // CAN_ERR_CRTL_RX_OVERFLOW
constexpr std::uint8_t kCrtlTxPassive = 0x20U;    // CAN_ERR_CRTL_TX_PASSIVE
constexpr std::uint8_t kCrtlActive = 0x40U;       // CAN_ERR_CRTL_ACTIVE

void apply(std::uint32_t id, std::array<std::uint8_t, 8> data, CanErrorTracking& t) {
  apply_error_frame(kErrFlag | id, std::span<const std::uint8_t, 8>(data), t);
}

TEST(SocketCanErrorFrames, TxPassiveWithCountersEntersErrorPassive) {
  CanErrorTracking t;
  apply(kCrtl | kCnt, {0, kCrtlTxPassive, 0, 0, 0, 0, 130, 5}, t);
  EXPECT_EQ(t.state, BusState::kErrorPassive);
  EXPECT_EQ(t.tx_error_counter, 130);
  EXPECT_EQ(t.rx_error_counter, 5);
  EXPECT_EQ(t.error_frames, 1U);
}

TEST(SocketCanErrorFrames, CountersOnlyTakenWhenCntFlagSet) {
  CanErrorTracking t;
  apply(kCrtl, {0, kCrtlRxOverflow, 0, 0, 0, 0, 99, 99}, t);
  EXPECT_EQ(t.tx_error_counter, 0);
  EXPECT_EQ(t.controller_rx_overflows, 1U);
  EXPECT_EQ(t.state, BusState::kErrorActive);
}

TEST(SocketCanErrorFrames, PassiveEndsOnCrtlActiveOrCountersBelow128) {
  CanErrorTracking t;
  apply(kCrtl | kCnt, {0, kCrtlTxPassive, 0, 0, 0, 0, 128, 0}, t);
  apply(kCrtl, {0, kCrtlActive, 0, 0, 0, 0, 0, 0}, t);
  EXPECT_EQ(t.state, BusState::kErrorActive);
  apply(kCrtl | kCnt, {0, kCrtlTxPassive, 0, 0, 0, 0, 128, 0}, t);
  apply(kCnt, {0, 0, 0, 0, 0, 0, 127, 10}, t);
  EXPECT_EQ(t.state, BusState::kErrorActive);
}

TEST(SocketCanErrorFrames, BusOffCountedOnceAndEndsOnRestartOrTraffic) {
  CanErrorTracking t;
  apply(kBusOff, {}, t);
  apply(kBusOff, {}, t);  // repeated report of the same bus-off
  EXPECT_EQ(t.state, BusState::kBusOff);
  EXPECT_EQ(t.bus_off_events, 1U);
  apply(kRestarted, {}, t);
  EXPECT_EQ(t.state, BusState::kErrorActive);
  apply(kBusOff, {}, t);
  EXPECT_EQ(t.bus_off_events, 2U);
  note_data_frame(t);
  EXPECT_EQ(t.state, BusState::kErrorActive);
}

TEST(SocketCanErrorFrames, DataFrameDoesNotClearErrorPassive) {
  CanErrorTracking t;
  apply(kCrtl | kCnt, {0, kCrtlTxPassive, 0, 0, 0, 0, 140, 0}, t);
  note_data_frame(t);  // an error-passive node still receives
  EXPECT_EQ(t.state, BusState::kErrorPassive);
}

TEST(SocketCanOpen, MissingInterfaceIsUnavailableAndNamed) {
  // Holds on any kernel: without CAN support socket() fails, with it the name is unknown.
  SocketCanBus bus({.interface = "gimbalnocan7"});
  const auto s = bus.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(bus.error_message().find("gimbalnocan7"), std::string::npos) << bus.error_message();
  EXPECT_FALSE(bus.is_open());
}

TEST(SocketCanOpen, TooLongNameIsInvalidArgument) {
  SocketCanBus bus({.interface = "a-name-longer-than-ifnamsiz"});
  const auto s = bus.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kInvalidArgument);
}

TEST(SocketCanOpen, EveryCallBeforeOpenIsUnavailable) {
  SocketCanBus bus({.interface = "vcan0"});
  EXPECT_EQ(bus.send({.id = 0x123, .dlc = 1}).error(), Error::kUnavailable);
  EXPECT_EQ(bus.receive().error(), Error::kUnavailable);
  EXPECT_EQ(bus.set_filters({}).error(), Error::kUnavailable);
  EXPECT_EQ(bus.recover().error(), Error::kUnavailable);
  EXPECT_EQ(bus.state(), BusState::kErrorActive);
}

}  // namespace
