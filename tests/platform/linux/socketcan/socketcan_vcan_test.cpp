// SocketCAN adapter on a vcan interface: round trip with timestamps, filters, empty-bus
// receive, the missing-interface error, error frames and the receive-overflow count.
// Needs vcan (tools/vcan/run-socketcan-tests); fails loudly without it.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "vcan_test_support.hpp"

namespace {

using gimbal::hal::BusState;
using gimbal::hal::CanFilter;
using gimbal::hal::CanFrame;
using gimbal::hal::Error;
using gimbal::platform::linux_os::SocketCanBus;
using vcan_test::interface_name;
using vcan_test::open_or_fail;
using vcan_test::receive_within;

std::uint64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000U +
         static_cast<std::uint64_t>(t.tv_nsec);
}

CanFrame frame(std::uint32_t id, bool extended, std::uint8_t dlc, std::uint8_t first = 0) {
  CanFrame f{.id = id, .extended = extended, .dlc = dlc};
  for (std::uint8_t i = 0; i < dlc; ++i) {
    f.data[i] = static_cast<std::uint8_t>(first + i);
  }
  return f;
}

class VcanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    open_or_fail(tx_);
    open_or_fail(rx_);
  }
  SocketCanBus tx_{{.interface = interface_name()}};
  SocketCanBus rx_{{.interface = interface_name()}};
};

TEST_F(VcanTest, RoundTripKeepsFieldsAndTimestampsOnMonotonicClock) {
  const std::uint64_t t0 = monotonic_ns();
  ASSERT_TRUE(tx_.send(frame(0x123, false, 8, 0xA0)).has_value()) << tx_.error_message();
  ASSERT_TRUE(tx_.send(frame(0x1ABC'DEF0, true, 3, 0x10)).has_value()) << tx_.error_message();
  const auto a = receive_within(rx_);
  const auto b = receive_within(rx_);
  const std::uint64_t t1 = monotonic_ns();
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(a->id, 0x123U);
  EXPECT_FALSE(a->extended);
  EXPECT_EQ(a->dlc, 8);
  EXPECT_EQ(a->data, frame(0x123, false, 8, 0xA0).data);
  EXPECT_EQ(b->id, 0x1ABC'DEF0U);
  EXPECT_TRUE(b->extended);
  EXPECT_EQ(b->dlc, 3);
  EXPECT_EQ(b->data, frame(0, true, 3, 0x10).data);
  // Kernel receive times, converted to CLOCK_MONOTONIC: inside [t0, t1] and in order.
  EXPECT_GE(a->rx_time_ns, t0);
  EXPECT_LE(b->rx_time_ns, t1);
  EXPECT_LE(a->rx_time_ns, b->rx_time_ns);
  EXPECT_EQ(tx_.counters().tx_frames, 2U);
  EXPECT_EQ(rx_.counters().rx_frames, 2U);
  EXPECT_EQ(receive_within(tx_, std::chrono::milliseconds(0)).error(), Error::kWouldBlock)
      << "a socket does not receive its own frames";
}

TEST_F(VcanTest, ReceiveOnEmptyBusReturnsWouldBlockAtOnce) {
  const std::uint64_t t0 = monotonic_ns();
  const auto r = rx_.receive();
  const std::uint64_t t1 = monotonic_ns();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Error::kWouldBlock);
  EXPECT_LT(t1 - t0, 50'000'000U) << "receive() must not wait";
}

TEST_F(VcanTest, FiltersPassOnlyMatchingFramesOfTheirFormat) {
  const std::array<CanFilter, 2> filters{
      CanFilter{.id = 0x100, .mask = 0x700},
      CanFilter{.id = 0x18FF'0000, .mask = 0x1FFF'0000, .extended = true}};
  ASSERT_TRUE(rx_.set_filters(filters).has_value());
  for (const CanFrame& f :
       {frame(0x223, false, 1), frame(0x123, true, 1), frame(0x18FE'0001, true, 1),
        frame(0x1AB, false, 2, 7), frame(0x18FF'1234, true, 4, 9)}) {
    ASSERT_TRUE(tx_.send(f).has_value());
  }
  // Queue order is send order: the rejected frames came first, so the first frame received
  // must be the first accepted one, and nothing follows the second.
  const auto a = receive_within(rx_);
  const auto b = receive_within(rx_);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(a->id, 0x1ABU);
  EXPECT_FALSE(a->extended);
  EXPECT_EQ(b->id, 0x18FF'1234U);
  EXPECT_TRUE(b->extended);
  EXPECT_EQ(rx_.receive().error(), Error::kWouldBlock);
  // An empty list receives everything again.
  ASSERT_TRUE(rx_.set_filters({}).has_value());
  ASSERT_TRUE(tx_.send(frame(0x223, false, 1)).has_value());
  const auto c = receive_within(rx_);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->id, 0x223U);
}

TEST(VcanOpen, MissingInterfaceIsUnavailableAndNamed) {
  SocketCanBus bus({.interface = "nosuchcan9"});
  const auto s = bus.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(bus.error_message().find("nosuchcan9"), std::string::npos) << bus.error_message();
  EXPECT_NE(bus.error_message().find("no such network interface"), std::string::npos)
      << "on a kernel with CAN the failure is the name, not the socket: " << bus.error_message();
}

// Error frames are what a controller driver sends; on vcan a raw socket injects them.
class ErrorFrameInjector {
 public:
  ErrorFrameInjector() {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(interface_name().c_str()));
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
    ok_ = fd_ >= 0 && bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~ErrorFrameInjector() {
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  ErrorFrameInjector(const ErrorFrameInjector&) = delete;
  ErrorFrameInjector& operator=(const ErrorFrameInjector&) = delete;
  bool send(canid_t classes, std::array<std::uint8_t, 8> data) const {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | classes;
    f.len = CAN_ERR_DLC;
    std::copy(data.begin(), data.end(), std::begin(f.data));
    return ok_ && write(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

// Waits (bounded) until receive() has consumed `n` error frames in total.
bool error_frames_reach(SocketCanBus& bus, std::uint64_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (bus.counters().error_frames < n && std::chrono::steady_clock::now() < deadline) {
    EXPECT_EQ(bus.receive().error(), Error::kWouldBlock) << "error frames are not data";
  }
  return bus.counters().error_frames >= n;
}

TEST_F(VcanTest, ErrorFramesDriveBusStateAndCounters) {
  ErrorFrameInjector inject;
  ASSERT_TRUE(
      inject.send(CAN_ERR_CRTL | CAN_ERR_CNT, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 136, 2}));
  ASSERT_TRUE(error_frames_reach(rx_, 1));
  EXPECT_EQ(rx_.state(), BusState::kErrorPassive);
  EXPECT_EQ(rx_.counters().tx_error_counter, 136);
  EXPECT_EQ(rx_.counters().rx_error_counter, 2);

  ASSERT_TRUE(inject.send(CAN_ERR_BUSOFF, {}));
  ASSERT_TRUE(error_frames_reach(rx_, 2));
  EXPECT_EQ(rx_.state(), BusState::kBusOff);
  EXPECT_EQ(rx_.counters().bus_off_events, 1U);
  EXPECT_EQ(rx_.send(frame(0x10, false, 0)).error(), Error::kBusOff);
  EXPECT_EQ(rx_.recover().error(), Error::kBusOff) << "Linux restarts the controller itself";

  // Frames flowing again: the controller restarted.
  ASSERT_TRUE(tx_.send(frame(0x42, false, 1)).has_value());
  EXPECT_TRUE(error_frames_reach(tx_, 2)) << "every socket sees the error frames";
  EXPECT_EQ(tx_.state(), BusState::kBusOff);
  const auto f = receive_within(rx_);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->id, 0x42U);
  EXPECT_EQ(rx_.state(), BusState::kErrorActive);
  EXPECT_TRUE(rx_.recover().has_value());
  EXPECT_TRUE(rx_.send(frame(0x10, false, 0)).has_value());
  const auto g = receive_within(tx_);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(tx_.state(), BusState::kErrorActive);
}

TEST_F(VcanTest, FramesLostToAFullReceiveQueueAreCounted) {
  SocketCanBus small{{.interface = interface_name(), .rx_buffer_bytes = 1}};  // kernel minimum
  open_or_fail(small);
  constexpr std::uint64_t kFlood = 500;
  for (std::uint64_t i = 0; i < kFlood; ++i) {
    ASSERT_TRUE(tx_.send(frame(0x300, false, 8)).has_value());
  }
  std::uint64_t received = 0;
  while (small.receive().has_value()) {  // what the small queue kept
    ++received;
  }
  // One more frame, sent to the drained queue, carries the kernel's final drop count
  // (SO_RXQ_OVFL is stamped on each queued frame).
  ASSERT_TRUE(tx_.send(frame(0x301, false, 1)).has_value());
  bool last_seen = false;
  while (!last_seen) {
    const auto f = receive_within(small);
    ASSERT_TRUE(f.has_value()) << "the frame after the flood must arrive";
    ++received;
    last_seen = f->id == 0x301U;
  }
  EXPECT_LT(received, kFlood + 1) << "the queue of a minimum-size buffer must overflow";
  EXPECT_EQ(small.counters().rx_dropped + received, kFlood + 1);
  EXPECT_EQ(small.counters().rx_frames, received);
}

// A full transmit queue: on real hardware the interface's qdisc (txqueuelen) fills while the
// controller is busy. vcan sends synchronously, so the test uses a second vcan interface with a
// token-bucket qdisc (GIMBAL_VCAN_SHAPED, set up by run-socketcan-tests: `tc qdisc add dev
// vcan1 root tbf rate 8kbit burst 256 limit 256`) that drops what exceeds its small queue;
// the kernel then refuses the write with ENOBUFS.
TEST(VcanTxQueue, FullTransmitQueueIsWouldBlockAndCounted) {
  const char* shaped = std::getenv("GIMBAL_VCAN_SHAPED");
  ASSERT_TRUE(shaped != nullptr && *shaped != '\0')
      << "GIMBAL_VCAN_SHAPED must name a vcan interface with a tbf qdisc "
         "(tools/vcan/run-socketcan-tests sets one up)";
  SocketCanBus tx{{.interface = shaped}};
  SocketCanBus rx{{.interface = shaped}};
  open_or_fail(tx);
  open_or_fail(rx);
  constexpr std::uint64_t kBurst = 200;  // 3 s of traffic at the qdisc's rate
  for (std::uint64_t i = 0; i < kBurst; ++i) {
    const auto s = tx.send(frame(0x400, false, 8));
    ASSERT_TRUE(s.has_value() || s.error() == Error::kWouldBlock) << tx.error_message();
  }
  const auto c = tx.counters();
  EXPECT_GT(c.tx_dropped, 0U) << "the qdisc's queue must fill";
  EXPECT_LT(c.tx_dropped, kBurst) << "the burst and queue of the qdisc take some frames";
  EXPECT_EQ(c.tx_frames + c.tx_dropped, kBurst);
  // Only the frames the kernel accepted reach the other socket.
  std::uint64_t received = 0;
  while (receive_within(rx, std::chrono::milliseconds(200)).has_value()) {
    ++received;
  }
  EXPECT_EQ(received, c.tx_frames);
  std::printf("[ info     ] burst of %llu frames: %llu sent, %llu refused (kWouldBlock)\n",
              static_cast<unsigned long long>(kBurst), static_cast<unsigned long long>(c.tx_frames),
              static_cast<unsigned long long>(c.tx_dropped));
}

}  // namespace
