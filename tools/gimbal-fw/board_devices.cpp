// Opens the four device kinds of [board], each one whatever happened to the others.
#include "board_devices.hpp"

#include <fmt/format.h>

namespace gimbal::app {

namespace lx = platform::linux_os;

BoardDevices::BoardDevices(const hostcfg::BoardConfig& b, const std::string& can_override)
    : can(lx::SocketCanConfig{.interface = can_override.empty() ? b.can_interface : can_override}),
      spi(b.spi_device),
      gpio({.lines = b.encoder_lines, .consumer = "gimbal-fw"}),
      pwm(b.pwm) {}

std::expected<void, std::string> BoardDevices::open_all() {
  std::string missing;
  int failed = 0;
  auto check = [&](const char* kind, const hal::Status& s, const std::string& why) {
    if (!s) {
      ++failed;
      missing += fmt::format("\n  {}: {}", kind, why);
    }
  };
  // The order of run_linux before: the bus first (it is what a host sees first).
  const hal::Status c = can.open();
  check("CAN", c, can.error_message());
  const hal::Status s = spi.open();
  check("SPI", s, spi.error_message());
  const hal::Status g = gpio.open();
  check("GPIO", g, gpio.message());
  const hal::Status p = pwm.open();
  check("PWM", p, pwm.error_message());
  if (failed == 0) {
    return {};
  }
  return std::unexpected(
      fmt::format("board devices missing ({} of 4): not starting{}", failed, missing));
}

}  // namespace gimbal::app
