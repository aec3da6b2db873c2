// spidev adapter: the three configuration ioctls and SPI_IOC_MESSAGE(1) per frame.
#include "gimbal/platform/linux/spidev_device.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include <utility>

namespace gimbal::platform::linux_os {

std::string spidev_path(unsigned bus, unsigned chip_select) {
  return "/dev/spidev" + std::to_string(bus) + "." + std::to_string(chip_select);
}

SpidevDevice::SpidevDevice(std::string path) : path_(std::move(path)) {}

SpidevDevice::~SpidevDevice() { close(); }

void SpidevDevice::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);
    fd_ = -1;
  }
}

hal::Status SpidevDevice::fail(hal::Error error, const char* what, int err) {
  error_message_ = "spidev '" + path_ + "': " + what;
  if (err != 0) {
    error_message_ += ": ";
    error_message_ += std::strerror(err);
  }
  return std::unexpected(error);
}

hal::Status SpidevDevice::open() {
  close();
  error_message_.clear();
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg): POSIX open
  const int fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    return fail(hal::Error::kUnavailable, "cannot open the device", errno);
  }
  fd_ = fd;
  return {};
}

hal::Status SpidevDevice::DoConfigure(const hal::SpiConfig& config) {
  if (fd_ < 0) {
    return fail(hal::Error::kUnavailable, "configure() before a successful open()", 0);
  }
  std::uint8_t mode = config.mode;  // SPI_MODE_0..3 are CPOL/CPHA in bits 1 and 0
  std::uint8_t bits = config.bits_per_word;
  std::uint32_t speed = config.clock_hz;
  // NOLINTBEGIN(cppcoreguidelines-pro-type-vararg): the spidev ioctls
  if (ioctl(fd_, SPI_IOC_WR_MODE, &mode) != 0) {
    return fail(hal::Error::kIo, "ioctl(SPI_IOC_WR_MODE)", errno);
  }
  if (ioctl(fd_, SPI_IOC_WR_BITS_PER_WORD, &bits) != 0) {
    return fail(hal::Error::kIo, "ioctl(SPI_IOC_WR_BITS_PER_WORD)", errno);
  }
  if (ioctl(fd_, SPI_IOC_WR_MAX_SPEED_HZ, &speed) != 0) {
    return fail(hal::Error::kIo, "ioctl(SPI_IOC_WR_MAX_SPEED_HZ)", errno);
  }
  // NOLINTEND(cppcoreguidelines-pro-type-vararg)
  clock_hz_ = config.clock_hz;
  bits_per_word_ = config.bits_per_word;
  error_message_.clear();
  return {};
}

hal::Status SpidevDevice::DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  if (fd_ < 0) {
    return fail(hal::Error::kUnavailable, "transfer() on a closed device", 0);
  }
  spi_ioc_transfer t{};
  // NOLINTBEGIN(cppcoreguidelines-pro-type-reinterpret-cast): the ioctl takes addresses as u64
  t.tx_buf = reinterpret_cast<std::uintptr_t>(tx.data());
  t.rx_buf = reinterpret_cast<std::uintptr_t>(rx.data());
  // NOLINTEND(cppcoreguidelines-pro-type-reinterpret-cast)
  t.len = static_cast<std::uint32_t>(tx.size());
  t.speed_hz = clock_hz_;
  t.bits_per_word = bits_per_word_;
  // SPI_IOC_MESSAGE(1) returns the byte count on success.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg)
  if (ioctl(fd_, SPI_IOC_MESSAGE(1), &t) < 0) {
    return fail(hal::Error::kIo, "ioctl(SPI_IOC_MESSAGE)", errno);
  }
  return {};
}

}  // namespace gimbal::platform::linux_os
