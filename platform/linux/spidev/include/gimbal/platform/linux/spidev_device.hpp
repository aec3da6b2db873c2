// hal::SpiDevice over the Linux spidev character device (/dev/spidevB.C: bus B, chip select C).
//
// Usage: construct with the device path, open() once at start-up, configure(), then transfer().
// - open(): a missing device (no spidev driver bound, wrong bus or chip select) or one the
//   process may not open is kUnavailable; error_message() names the path and the reason.
//   configure() and transfer() before a successful open() are kUnavailable.
// - configure(): SPI_IOC_WR_MODE, SPI_IOC_WR_BITS_PER_WORD and SPI_IOC_WR_MAX_SPEED_HZ; a
//   refused ioctl (a file that is not spidev, a mode the controller lacks) is kIo.
// - transfer(): one SPI_IOC_MESSAGE(1) with chip select held for the whole frame, at the
//   configured clock; a failed ioctl is kIo. The call completes before it returns.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "gimbal/hal/spi_device.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::platform::linux_os {

/// "/dev/spidev<bus>.<chip_select>"
[[nodiscard]] std::string spidev_path(unsigned bus, unsigned chip_select);

class SpidevDevice final : public hal::SpiDevice {
 public:
  explicit SpidevDevice(std::string path);
  ~SpidevDevice() override;
  SpidevDevice(const SpidevDevice&) = delete;
  SpidevDevice& operator=(const SpidevDevice&) = delete;

  [[nodiscard]] hal::Status open();
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Why the last open(), configure() or transfer() failed, naming the device.
  [[nodiscard]] const std::string& error_message() const { return error_message_; }

 private:
  hal::Status DoConfigure(const hal::SpiConfig& config) override;
  hal::Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;

  hal::Status fail(hal::Error error, const char* what, int err);

  std::string path_;
  int fd_ = -1;
  std::uint32_t clock_hz_ = 0;
  std::uint8_t bits_per_word_ = 8;
  std::string error_message_;
};

}  // namespace gimbal::platform::linux_os
