// Shared by the vcan tests: the interface under test and a bounded wait for a frame.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <expected>
#include <string>
#include <thread>

#include "gimbal/hal/result.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"

namespace vcan_test {

/// GIMBAL_VCAN, default vcan0.
inline std::string interface_name() {
  const char* name = std::getenv("GIMBAL_VCAN");
  return (name != nullptr && *name != '\0') ? name : "vcan0";
}

/// Opens a bus on the vcan interface or fails the test loudly (no vcan is a failure here).
inline void open_or_fail(gimbal::platform::linux_os::SocketCanBus& bus) {
  const auto s = bus.open();
  ASSERT_TRUE(s.has_value()) << "socketcan_tests needs a vcan interface (" << interface_name()
                             << "): " << bus.error_message()
                             << "\nrun it with tools/vcan/run-socketcan-tests";
}

/// The next data frame within `limit` (frames written to vcan are delivered asynchronously by
/// the kernel's receive softirq; the wait is bounded, the result does not depend on it).
inline gimbal::Result<gimbal::hal::CanFrame, gimbal::hal::Error> receive_within(
    gimbal::hal::CanBus& bus, std::chrono::milliseconds limit = std::chrono::milliseconds(2000)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    auto frame = bus.receive();
    if (frame.has_value() || frame.error() != gimbal::hal::Error::kWouldBlock ||
        std::chrono::steady_clock::now() > deadline) {
      return frame;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace vcan_test
