// DtgDriver start-up against scripted bus transactions: the exact bytes of reset, configure,
// verify, self-test and run, and the restart from reset on each start-up fault.
#include <gtest/gtest.h>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "scripted_spi.hpp"

namespace gimbal::drivers::dtg {
namespace {

using testing::bytes;
using testing::command;
using testing::nop;
using testing::reply;
using testing::ScriptedSpi;

TEST(DtgDriverStartup, WritesTheSpecifiedBytesAndReachesRun) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  static_cast<void>(testing::start_up(spi, driver, 0, 7));
  ASSERT_EQ(spi.configs.size(), 1U);
  EXPECT_EQ(spi.configs[0].mode, 3);
  EXPECT_EQ(spi.configs[0].clock_hz, 4'000'000U);
  EXPECT_EQ(driver.last_good().counter, 7);
  EXPECT_EQ(driver.health().good_samples, 1U);
  EXPECT_EQ(driver.health().resets, 0U);
}

// Scripts reset and the id read, then one reply; returns the driver state after it.
DtgState after_bad_reply(const testing::Bytes& tx, const DataFrame& bad, DtgHealth* health) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  spi.expect({command(Cmd::kReset, Reg::kWhoAmI, kResetKey), {}});
  spi.expect(
      {command(Cmd::kReadReg, Reg::kWhoAmI), bytes(reply(Cmd::kReset, Reg::kWhoAmI, kResetKey))});
  spi.expect({tx, bytes(bad)});
  static_cast<void>(driver.poll(0));
  static_cast<void>(driver.poll(1'000'000));
  static_cast<void>(driver.poll(1'500'000));
  EXPECT_TRUE(spi.done());
  *health = driver.health();
  return driver.state();
}

TEST(DtgDriverStartup, WrongWhoAmIRestartsFromReset) {
  DtgHealth h;
  const DtgState s = after_bad_reply(command(Cmd::kWriteReg, Reg::kOdr, 2),
                                     reply(Cmd::kReadReg, Reg::kWhoAmI, 0xD760), &h);
  EXPECT_EQ(s, DtgState::kReset);
  EXPECT_EQ(h.command_errors, 1U);
  EXPECT_EQ(h.init_failures, 1U);
  EXPECT_EQ(h.resets, 1U);
}

TEST(DtgDriverStartup, ConfigMismatchDuringStartUpRestarts) {
  DtgHealth h;
  const DtgState s = after_bad_reply(
      command(Cmd::kWriteReg, Reg::kOdr, 2),
      reply(Cmd::kReadReg, Reg::kWhoAmI, kWhoAmIValue, status::kConfigMismatch), &h);
  EXPECT_EQ(s, DtgState::kReset);
  EXPECT_EQ(h.config_mismatches, 1U);
}

TEST(DtgDriverStartup, CorruptReplyRestarts) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  testing::Bytes corrupt = bytes(reply(Cmd::kReadReg, Reg::kWhoAmI, kWhoAmIValue));
  corrupt[5] ^= 0x10;
  spi.expect({command(Cmd::kReset, Reg::kWhoAmI, kResetKey), {}});
  spi.expect(
      {command(Cmd::kReadReg, Reg::kWhoAmI), bytes(reply(Cmd::kReset, Reg::kWhoAmI, kResetKey))});
  spi.expect({command(Cmd::kWriteReg, Reg::kOdr, 2), corrupt});
  static_cast<void>(driver.poll(0));
  static_cast<void>(driver.poll(1'000'000));
  static_cast<void>(driver.poll(1'500'000));
  EXPECT_EQ(driver.state(), DtgState::kReset);
  EXPECT_EQ(driver.health().crc_errors, 1U);
  EXPECT_EQ(driver.health().init_failures, 1U);
}

// Drives a healthy start-up up to the self-test (started by the poll at 3.5 ms).
void to_self_test(ScriptedSpi& spi, DtgDriver& driver) {
  const std::uint16_t odr = 2;
  const std::uint16_t filter = 2;
  spi.expect({command(Cmd::kReset, Reg::kWhoAmI, kResetKey), {}});
  spi.expect(
      {command(Cmd::kReadReg, Reg::kWhoAmI), bytes(reply(Cmd::kReset, Reg::kWhoAmI, kResetKey))});
  spi.expect({command(Cmd::kWriteReg, Reg::kOdr, odr),
              bytes(reply(Cmd::kReadReg, Reg::kWhoAmI, kWhoAmIValue))});
  spi.expect({command(Cmd::kWriteReg, Reg::kFilter, filter),
              bytes(reply(Cmd::kWriteReg, Reg::kOdr, odr))});
  spi.expect(
      {command(Cmd::kReadReg, Reg::kOdr), bytes(reply(Cmd::kWriteReg, Reg::kFilter, filter))});
  spi.expect({command(Cmd::kReadReg, Reg::kFilter), bytes(reply(Cmd::kReadReg, Reg::kOdr, odr))});
  spi.expect({command(Cmd::kWriteReg, Reg::kCtrl, kCtrlSelfTest),
              bytes(reply(Cmd::kReadReg, Reg::kFilter, filter))});
  static_cast<void>(driver.poll(0));
  for (std::uint64_t t = 1'000'000; t <= 3'500'000; t += 500'000) {
    static_cast<void>(driver.poll(t));
  }
  EXPECT_EQ(driver.state(), DtgState::kSelfTest);
}

TEST(DtgDriverStartup, ReadBackMismatchRestarts) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  spi.expect({command(Cmd::kReset, Reg::kWhoAmI, kResetKey), {}});
  spi.expect(
      {command(Cmd::kReadReg, Reg::kWhoAmI), bytes(reply(Cmd::kReset, Reg::kWhoAmI, kResetKey))});
  spi.expect({command(Cmd::kWriteReg, Reg::kOdr, 2),
              bytes(reply(Cmd::kReadReg, Reg::kWhoAmI, kWhoAmIValue))});
  spi.expect(
      {command(Cmd::kWriteReg, Reg::kFilter, 2), bytes(reply(Cmd::kWriteReg, Reg::kOdr, 2))});
  spi.expect({command(Cmd::kReadReg, Reg::kOdr), bytes(reply(Cmd::kWriteReg, Reg::kFilter, 2))});
  // The device reads back ODR code 1 instead of 2.
  spi.expect({command(Cmd::kReadReg, Reg::kFilter), bytes(reply(Cmd::kReadReg, Reg::kOdr, 1))});
  static_cast<void>(driver.poll(0));
  for (std::uint64_t t = 1'000'000; t <= 3'000'000; t += 500'000) {
    static_cast<void>(driver.poll(t));
  }
  EXPECT_TRUE(spi.done());
  EXPECT_EQ(driver.state(), DtgState::kReset);
  EXPECT_EQ(driver.health().init_failures, 1U);
}

TEST(DtgDriverStartup, SelfTestFailureRestarts) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  to_self_test(spi, driver);
  spi.expect(
      {nop(), bytes(reply(Cmd::kWriteReg, Reg::kCtrl, kCtrlSelfTest, status::kSelfTestActive))});
  spi.expect({nop(), bytes(reply(Cmd::kNop, Reg::kWhoAmI, 0, status::kSelfTestFail))});
  static_cast<void>(driver.poll(4'000'000));
  EXPECT_EQ(driver.state(), DtgState::kSelfTest);
  static_cast<void>(driver.poll(4'500'000));
  EXPECT_EQ(driver.state(), DtgState::kReset);
  EXPECT_EQ(driver.health().self_test_failures, 1U);
}

TEST(DtgDriverStartup, SelfTestThatNeverEndsTimesOut) {
  ScriptedSpi spi;
  DtgDriverConfig config;
  config.self_test_timeout_ns = 2'000'000;
  DtgDriver driver(spi, config);
  to_self_test(spi, driver);  // deadline 3.5 ms + 2 ms
  spi.expect(
      {nop(), bytes(reply(Cmd::kWriteReg, Reg::kCtrl, kCtrlSelfTest, status::kSelfTestActive))});
  spi.expect({nop(), bytes(reply(Cmd::kNop, Reg::kWhoAmI, 0, status::kSelfTestActive))});
  static_cast<void>(driver.poll(5'499'999));
  EXPECT_EQ(driver.state(), DtgState::kSelfTest);
  static_cast<void>(driver.poll(5'500'000));
  EXPECT_EQ(driver.state(), DtgState::kReset);
  EXPECT_EQ(driver.health().timeouts, 1U);
}

TEST(DtgDriverStartup, BusErrorsAreCountedAndRetried) {
  ScriptedSpi spi;
  DtgDriver driver(spi, DtgDriverConfig{});
  spi.expect({command(Cmd::kReset, Reg::kWhoAmI, kResetKey), {}, true});
  static_cast<void>(driver.poll(0));
  EXPECT_EQ(driver.health().bus_errors, 1U);
  EXPECT_EQ(driver.state(), DtgState::kReset);
  static_cast<void>(testing::start_up(spi, driver, 500'000, 0));
}

TEST(DtgDriverStartup, InvalidConfigNeverTouchesTheBus) {
  ScriptedSpi spi;
  DtgDriverConfig config;
  config.spi_clock_hz = 20'000'000;
  EXPECT_FALSE(DtgDriver::valid_config(config));
  DtgDriver driver(spi, config);
  for (std::uint64_t t = 0; t < 10'000'000; t += 500'000) {
    EXPECT_FALSE(driver.poll(t).valid);
  }
  EXPECT_EQ(spi.transfers(), 0U);
  EXPECT_TRUE(spi.configs.empty());
}

}  // namespace
}  // namespace gimbal::drivers::dtg
