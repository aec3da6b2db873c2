// SimDtgDevice at byte level, without the driver: the frames it answers, the commands it
// executes, and how loudly it refuses a wrong set-up.
#include "gimbal/platform/sim/sim_dtg_device.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "sim_dtg_test_support.hpp"

namespace gimbal::sim {
namespace {

namespace dtg = drivers::dtg;
using test::Bytes;
using test::command;

dtg::DataFrame xfer(SimDtgDevice& dev, const Bytes& tx) {
  const Bytes rx = test::transfer(dev, tx);
  EXPECT_EQ(dtg::check_data_frame(rx), dtg::FrameCheck::kOk);
  return dtg::decode_data_frame(rx);
}

void configure_ok(SimDtgDevice& dev) {
  EXPECT_TRUE(dev.configure(hal::SpiConfig{3, 4'000'000, 8}).has_value());
}

TEST(SimDtgDevice, AnswersReadsOneTransferLater) {
  SimDtgDevice dev(SimDtgConfig{});
  configure_ok(dev);
  const dtg::DataFrame first = xfer(dev, command(dtg::Cmd::kReadReg, dtg::Reg::kWhoAmI));
  EXPECT_EQ(first.status, dtg::status::kMarker);  // standby, nothing pending
  EXPECT_EQ(first.reply_cmd, 0);
  const dtg::DataFrame second = xfer(dev, command(dtg::Cmd::kReadReg, dtg::Reg::kOdr));
  EXPECT_EQ(second.reply_cmd, static_cast<std::uint8_t>(dtg::Cmd::kReadReg));
  EXPECT_EQ(second.reply_reg, 0);
  EXPECT_EQ(second.reply_value, dtg::kWhoAmIValue);
  const dtg::DataFrame third = xfer(dev, command(dtg::Cmd::kNop));
  EXPECT_EQ(third.reply_value, 1U);  // ODR reset value: 1 kHz
  EXPECT_DOUBLE_EQ(dtg::temperature_c(third.temperature_lsb), 25.0);
  EXPECT_TRUE(dev.errors().empty());
}

TEST(SimDtgDevice, BadCommandCrcIsRejectedLoudly) {
  SimDtgDevice dev(SimDtgConfig{});
  configure_ok(dev);
  Bytes tx = command(dtg::Cmd::kWriteReg, dtg::Reg::kOdr, 2);
  tx[4] ^= 0x80;
  static_cast<void>(xfer(dev, tx));
  const dtg::DataFrame next = xfer(dev, command(dtg::Cmd::kReadReg, dtg::Reg::kOdr));
  EXPECT_NE(next.status & dtg::status::kCommandError, 0U);
  EXPECT_TRUE(dev.has_error(SimDtgErrorKind::kBadCommand));
  EXPECT_EQ(xfer(dev, command(dtg::Cmd::kNop)).reply_value, 1U);  // the write did not happen
}

TEST(SimDtgDevice, WrongSpiModeSetsConfigMismatchUntilReconfigured) {
  SimDtgDevice dev(SimDtgConfig{});
  ASSERT_TRUE(dev.configure(hal::SpiConfig{0, 4'000'000, 8}).has_value());
  ASSERT_TRUE(dev.has_error(SimDtgErrorKind::kSpiMode));
  EXPECT_NE(dev.errors().front().message.find("mode 0"), std::string::npos);
  EXPECT_NE(xfer(dev, command(dtg::Cmd::kNop)).status & dtg::status::kConfigMismatch, 0U);
  ASSERT_TRUE(dev.configure(hal::SpiConfig{3, 4'000'000, 8}).has_value());
  EXPECT_EQ(xfer(dev, command(dtg::Cmd::kNop)).status & dtg::status::kConfigMismatch, 0U);
}

TEST(SimDtgDevice, SpiClockOutsideTheRangeIsRecorded) {
  SimDtgDevice dev(SimDtgConfig{});
  ASSERT_TRUE(dev.configure(hal::SpiConfig{3, 10'000'000, 8}).has_value());
  EXPECT_TRUE(dev.has_error(SimDtgErrorKind::kSpiClock));
  EXPECT_TRUE(dev.config_mismatch());
}

TEST(SimDtgDevice, RunsAndCountsSamplesAfterRun) {
  SimDtgDevice dev(SimDtgConfig{});
  configure_ok(dev);
  static_cast<void>(xfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kOdr, 2)));
  static_cast<void>(xfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kFilter, 2)));
  static_cast<void>(xfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kCtrl, dtg::kCtrlRun)));
  dtg::DataFrame f = xfer(dev, command(dtg::Cmd::kNop));
  EXPECT_NE(f.status & dtg::status::kRunning, 0U);
  EXPECT_EQ(f.status & dtg::status::kDataValid, 0U);  // no sample period over yet
  dev.advance(dev.period_ns(), Eigen::Vector3d(0.0, 1.0, -1.0));
  f = xfer(dev, command(dtg::Cmd::kNop));
  EXPECT_NE(f.status & dtg::status::kDataValid, 0U);
  EXPECT_EQ(f.counter, 1);
  EXPECT_TRUE(dev.errors().empty());
  // Writing the ODR while running is refused.
  static_cast<void>(xfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kOdr, 1)));
  EXPECT_NE(xfer(dev, command(dtg::Cmd::kNop)).status & dtg::status::kCommandError, 0U);
  EXPECT_TRUE(dev.has_error(SimDtgErrorKind::kBadRegister));
}

TEST(SimDtgDevice, RunWithTheWrongOdrIsRefused) {
  SimDtgDevice dev(SimDtgConfig{});  // simulates 2 kHz; ODR register left at 1 kHz
  configure_ok(dev);
  static_cast<void>(xfer(dev, command(dtg::Cmd::kWriteReg, dtg::Reg::kCtrl, dtg::kCtrlRun)));
  dev.advance(4 * dev.period_ns(), Eigen::Vector3d::Zero());
  const dtg::DataFrame f = xfer(dev, command(dtg::Cmd::kNop));
  EXPECT_NE(f.status & dtg::status::kConfigMismatch, 0U);
  EXPECT_EQ(f.status & dtg::status::kDataValid, 0U);
  EXPECT_TRUE(dev.has_error(SimDtgErrorKind::kOdrMismatch));
}

TEST(SimDtgDevice, RefusesADoubleQuantizingModelConfig) {
  SimDtgConfig config;
  config.errors.quantization_rad_s = 1e-6;
  SimDtgDevice dev(config);
  EXPECT_TRUE(dev.has_error(SimDtgErrorKind::kSimConfig));
  EXPECT_TRUE(dev.config_mismatch());
}

}  // namespace
}  // namespace gimbal::sim
