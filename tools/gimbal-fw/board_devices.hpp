// The board's devices for gimbal-fw --platform linux, built from the config's [board]
// section (docs/board.md, "Bus and pin map").
//
// open_all() opens every device, also after one has failed, so that a config naming a
// missing CAN interface, spidev node, GPIO chip or line, or PWM chip or channel is reported
// in one message that lists each missing device by name (an integrator fixing a device tree
// sees everything at once, not one device per attempt). Nothing ticks before it succeeded.
#pragma once

#include <expected>
#include <string>

#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/platform/linux/gpiod_edge_source.hpp"
#include "gimbal/platform/linux/pwm_torque_output.hpp"
#include "gimbal/platform/linux/socketcan_bus.hpp"
#include "gimbal/platform/linux/spidev_device.hpp"

namespace gimbal::app {

struct BoardDevices {
  /// can_override: --can, which replaces board.can_interface when not empty.
  BoardDevices(const hostcfg::BoardConfig& b, const std::string& can_override);

  /// Every device opened, or one line per device that is not there:
  ///   "board devices missing (2 of 4): not starting\n  CAN: socketcan 'can0': ...\n  SPI: ..."
  [[nodiscard]] std::expected<void, std::string> open_all();

  platform::linux_os::SocketCanBus can;
  platform::linux_os::SpidevDevice spi;
  platform::gpiod::GpiodEdgeSource gpio;
  platform::linux_os::PwmTorqueOutput pwm;
};

}  // namespace gimbal::app
