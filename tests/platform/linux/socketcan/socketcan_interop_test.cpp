// Interoperability with can-utils on a vcan interface: a frame cansend writes is received and
// decoded by the adapter; a frame the adapter sends appears in `candump -L` with its bytes.
// Needs vcan and cansend/candump on PATH (tools/vcan/run-socketcan-tests); fails loudly without.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "vcan_test_support.hpp"

namespace {

using gimbal::hal::CanFrame;
using gimbal::platform::linux_os::SocketCanBus;
using vcan_test::interface_name;
using vcan_test::open_or_fail;
using vcan_test::receive_within;

int run(const std::string& command) { return std::system(command.c_str()); }

TEST(CanUtilsInterop, CansendStandardAndExtendedFramesAreDecoded) {
  SocketCanBus bus{{.interface = interface_name()}};
  open_or_fail(bus);
  ASSERT_EQ(run("cansend " + interface_name() + " 7DF#0201A5"), 0) << "cansend on PATH?";
  ASSERT_EQ(run("cansend " + interface_name() + " 18DAF110#1122334455667788"), 0);
  const auto a = receive_within(bus);
  const auto b = receive_within(bus);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(a->id, 0x7DFU);
  EXPECT_FALSE(a->extended);
  EXPECT_EQ(a->dlc, 3);
  EXPECT_EQ(a->data[0], 0x02);
  EXPECT_EQ(a->data[1], 0x01);
  EXPECT_EQ(a->data[2], 0xA5);
  EXPECT_EQ(b->id, 0x18DA'F110U);
  EXPECT_TRUE(b->extended);
  EXPECT_EQ(b->dlc, 8);
  EXPECT_EQ(b->data, (std::array<std::uint8_t, 8>{0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}));
}

// candump -L -n 1 prints one line "(sec.usec) <if> <ID>#<DATA>" and exits. It is started
// first; the adapter sends the same frame until the line arrives (candump binds some time
// after popen returns), so the result does not depend on scheduling.
std::string candump_line_while_sending(SocketCanBus& bus, const CanFrame& frame) {
  const std::string command = "timeout 10 candump -L -n 1 " + interface_name();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return "popen failed";
  }
  std::atomic<bool> done{false};
  std::thread sender([&] {
    while (!done.load()) {
      (void)bus.send(frame);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  std::array<char, 256> line{};
  const bool got = std::fgets(line.data(), static_cast<int>(line.size()), pipe) != nullptr;
  done.store(true);
  sender.join();
  pclose(pipe);
  return got ? std::string(line.data()) : std::string("no output from: " + command);
}

// True when `line` is "(<digits>.<6 digits>) <interface> <frame_text>" plus a line end.
bool is_candump_log_line(std::string line, const std::string& frame_text) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) {
    line.pop_back();
  }
  const std::size_t close = line.find(')');
  if (line.empty() || line.front() != '(' || close == std::string::npos) {
    return false;
  }
  const std::string stamp = line.substr(1, close - 1);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0 || stamp.size() - dot - 1 != 6 ||
      stamp.find_first_not_of("0123456789.") != std::string::npos) {
    return false;
  }
  // Compared piecewise: GCC 12 warns falsely (-Wrestrict) on `" " + std::string` at -O2.
  const std::string rest = line.substr(close + 1);
  const std::string name = interface_name();
  return rest.size() == name.size() + frame_text.size() + 2 && rest[0] == ' ' &&
         rest.compare(1, name.size(), name) == 0 && rest[name.size() + 1] == ' ' &&
         rest.compare(name.size() + 2, std::string::npos, frame_text) == 0;
}

TEST(CanUtilsInterop, CandumpLogLineCheckRejectsWrongBytes) {
  EXPECT_TRUE(is_candump_log_line("(1712.000123) " + interface_name() + " 321#DEAD\n", "321#DEAD"));
  EXPECT_FALSE(
      is_candump_log_line("(1712.000123) " + interface_name() + " 321#DEAE\n", "321#DEAD"));
  EXPECT_FALSE(is_candump_log_line("1712.000123 " + interface_name() + " 321#DEAD", "321#DEAD"));
}

TEST(CanUtilsInterop, AdapterFramesAppearInCandumpLog) {
  SocketCanBus bus{{.interface = interface_name()}};
  open_or_fail(bus);
  const CanFrame std_frame{.id = 0x321, .dlc = 6, .data = {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x02}};
  const std::string a = candump_line_while_sending(bus, std_frame);
  EXPECT_TRUE(is_candump_log_line(a, "321#DEADBEEF0102")) << a;
  const CanFrame ext_frame{.id = 0x0ABC'1234, .extended = true, .dlc = 0};
  const std::string b = candump_line_while_sending(bus, ext_frame);
  EXPECT_TRUE(is_candump_log_line(b, "0ABC1234#")) << b;
  EXPECT_GE(bus.counters().tx_frames, 2U);
}

}  // namespace
