// spidev adapter error paths that need no SPI in the kernel: a missing device, calls before
// open(), and a file that is not a spidev device (the ioctls are refused).
#include "gimbal/platform/linux/spidev_device.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>

namespace {

using gimbal::hal::Error;
using gimbal::hal::SpiConfig;
using gimbal::platform::linux_os::spidev_path;
using gimbal::platform::linux_os::SpidevDevice;

TEST(Spidev, PathNamesBusAndChipSelect) { EXPECT_EQ(spidev_path(1, 0), "/dev/spidev1.0"); }

TEST(Spidev, MissingDeviceIsUnavailableAndNamed) {
  SpidevDevice dev(spidev_path(97, 3));
  const auto s = dev.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(dev.error_message().find("/dev/spidev97.3"), std::string::npos) << dev.error_message();
  EXPECT_FALSE(dev.is_open());
}

TEST(Spidev, ConfigureBeforeOpenIsUnavailable) {
  SpidevDevice dev(spidev_path(97, 3));
  const auto s = dev.configure(SpiConfig{.mode = 3, .clock_hz = 4'000'000});
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(dev.error_message().find("/dev/spidev97.3"), std::string::npos);
}

TEST(Spidev, TransferBeforeConfigureIsNotConfigured) {
  SpidevDevice dev("/dev/null");
  ASSERT_TRUE(dev.open().has_value()) << dev.error_message();
  std::array<std::uint8_t, 4> tx{1, 2, 3, 4};
  std::array<std::uint8_t, 4> rx{};
  EXPECT_EQ(dev.transfer(tx, rx).error(), Error::kNotConfigured);
}

TEST(Spidev, NotASpidevDeviceRefusesTheModeIoctl) {
  SpidevDevice dev("/dev/null");  // opens, but ioctl(SPI_IOC_WR_MODE) is ENOTTY
  ASSERT_TRUE(dev.open().has_value()) << dev.error_message();
  const auto s = dev.configure(SpiConfig{.mode = 0, .clock_hz = 1'000'000});
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kIo);
  EXPECT_NE(dev.error_message().find("SPI_IOC_WR_MODE"), std::string::npos) << dev.error_message();
  EXPECT_NE(dev.error_message().find("/dev/null"), std::string::npos);
}

TEST(Spidev, InvalidConfigRejectedBeforeTheKernel) {
  SpidevDevice dev(spidev_path(97, 3));
  EXPECT_EQ(dev.configure(SpiConfig{.mode = 4}).error(), Error::kInvalidArgument);
}

}  // namespace
