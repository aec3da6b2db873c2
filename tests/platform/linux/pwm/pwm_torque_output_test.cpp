// PWM sysfs adapter against a fake /sys/class/pwm tree of plain files in a temporary folder.
#include "gimbal/platform/linux/pwm_torque_output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace {

namespace fs = std::filesystem;
using gimbal::hal::Error;
using gimbal::platform::linux_os::duty_ns_for;
using gimbal::platform::linux_os::PwmChannelConfig;
using gimbal::platform::linux_os::PwmTorqueConfig;
using gimbal::platform::linux_os::PwmTorqueOutput;

constexpr std::uint64_t kPeriod = 50'000;

TEST(PwmDuty, FiftyPercentCentredWithClampAndInversion) {
  const PwmChannelConfig ch{.period_ns = kPeriod, .full_scale_N_m = 2.0};
  EXPECT_EQ(duty_ns_for(0.0, ch), 25'000U);
  EXPECT_EQ(duty_ns_for(2.0, ch), 50'000U);
  EXPECT_EQ(duty_ns_for(-2.0, ch), 0U);
  EXPECT_EQ(duty_ns_for(1.0, ch), 37'500U);
  EXPECT_EQ(duty_ns_for(-0.5, ch), 18'750U);
  EXPECT_EQ(duty_ns_for(5.0, ch), 50'000U);
  EXPECT_EQ(duty_ns_for(-5.0, ch), 0U);
  PwmChannelConfig inverted = ch;
  inverted.inverted = true;
  EXPECT_EQ(duty_ns_for(1.0, inverted), 12'500U);
}

// <tmp>/pwmchip0/{export,pwm0/,pwm1/} with period, duty_cycle and enable files.
class FakeSysfs : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "gimbal-pwm-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
    fs::create_directories(root_ / "pwmchip0");
    write(root_ / "pwmchip0" / "export", "");
    for (const char* ch : {"pwm0", "pwm1"}) {
      fs::create_directories(root_ / "pwmchip0" / ch);
      for (const char* f : {"period", "duty_cycle", "enable"}) {
        write(root_ / "pwmchip0" / ch / f, "0\n");
      }
    }
  }
  void TearDown() override { fs::remove_all(root_); }

  static void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
  // sysfs semantics: the value last written is the file's first line.
  std::string value(const std::string& channel, const std::string& file) const {
    std::ifstream in(root_ / "pwmchip0" / channel / file);
    std::string line;
    std::getline(in, line);
    return line;
  }
  PwmTorqueConfig config() const {
    return {.sysfs_root = root_.string(),
            .azimuth = {.chip = 0, .channel = 0, .period_ns = kPeriod, .full_scale_N_m = 2.0},
            .elevation = {.chip = 0, .channel = 1, .period_ns = kPeriod, .full_scale_N_m = 1.0}};
  }

  fs::path root_;
};

TEST_F(FakeSysfs, OpenSetsPeriodZeroTorqueAndLeavesDisabled) {
  PwmTorqueOutput out(config());
  ASSERT_TRUE(out.open().has_value()) << out.error_message();
  for (const char* ch : {"pwm0", "pwm1"}) {
    EXPECT_EQ(value(ch, "period"), "50000");
    EXPECT_EQ(value(ch, "duty_cycle"), "25000");
    EXPECT_EQ(value(ch, "enable"), "0");
  }
  EXPECT_FALSE(out.enabled());
}

TEST_F(FakeSysfs, CommandBeforeEnableWritesNothing) {
  PwmTorqueOutput out(config());
  ASSERT_TRUE(out.open().has_value());
  EXPECT_EQ(out.command({.tau_a_N_m = 1.0, .tau_e_N_m = 0.5}).error(), Error::kNotConfigured);
  EXPECT_EQ(value("pwm0", "duty_cycle"), "25000");
}

TEST_F(FakeSysfs, EnableCommandDisableSequence) {
  PwmTorqueOutput out(config());
  ASSERT_TRUE(out.open().has_value());
  ASSERT_TRUE(out.set_limits(1.5, 1.0).has_value());
  ASSERT_TRUE(out.enable(true).has_value()) << out.error_message();
  EXPECT_EQ(value("pwm0", "enable"), "1");
  EXPECT_EQ(value("pwm1", "enable"), "1");
  ASSERT_TRUE(out.command({.tau_a_N_m = 1.0, .tau_e_N_m = -0.5}).has_value());
  EXPECT_EQ(value("pwm0", "duty_cycle"), "37500");  // 1.0 of 2.0 N*m full scale
  EXPECT_EQ(value("pwm1", "duty_cycle"), "12500");  // -0.5 of 1.0 N*m
  ASSERT_TRUE(out.command({.tau_a_N_m = 9.0, .tau_e_N_m = 0.0}).has_value());
  EXPECT_EQ(value("pwm0", "duty_cycle"), "43750");  // clamped to the 1.5 N*m limit
  EXPECT_EQ(out.counters().clamped, 1U);
  ASSERT_TRUE(out.enable(false).has_value());
  EXPECT_EQ(value("pwm0", "enable"), "0");
  EXPECT_EQ(value("pwm1", "enable"), "0");
  EXPECT_EQ(value("pwm0", "duty_cycle"), "25000");
}

TEST_F(FakeSysfs, NonFiniteTorqueZeroesTheOutputs) {
  PwmTorqueOutput out(config());
  ASSERT_TRUE(out.open().has_value());
  ASSERT_TRUE(out.set_limits(2.0, 1.0).has_value());
  ASSERT_TRUE(out.enable(true).has_value());
  ASSERT_TRUE(out.command({.tau_a_N_m = 1.0, .tau_e_N_m = 1.0}).has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(out.command({.tau_a_N_m = nan, .tau_e_N_m = 0.2}).error(), Error::kInvalidArgument);
  EXPECT_EQ(value("pwm0", "duty_cycle"), "25000");
  EXPECT_EQ(value("pwm1", "duty_cycle"), "25000");
}

TEST_F(FakeSysfs, MissingChipIsUnavailableAndNamed) {
  PwmTorqueConfig c = config();
  c.elevation.chip = 3;
  PwmTorqueOutput out(c);
  const auto s = out.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(out.error_message().find("pwmchip3"), std::string::npos) << out.error_message();
  EXPECT_FALSE(out.is_open());
}

TEST_F(FakeSysfs, UnexportedChannelIsExported) {
  fs::remove_all(root_ / "pwmchip0" / "pwm1");
  PwmTorqueOutput out(config());
  const auto s = out.open();
  // The fake tree has no kernel to create pwm1 after the export write.
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kUnavailable);
  EXPECT_NE(out.error_message().find("pwm1"), std::string::npos) << out.error_message();
  std::ifstream in(root_ / "pwmchip0" / "export");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "1");
}

TEST_F(FakeSysfs, FailedWriteIsIoAndNamesTheFile) {
  fs::remove(root_ / "pwmchip0" / "pwm0" / "duty_cycle");
  fs::create_symlink("/dev/full", root_ / "pwmchip0" / "pwm0" / "duty_cycle");  // ENOSPC
  PwmTorqueOutput out(config());
  const auto s = out.open();
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error(), Error::kIo);
  EXPECT_NE(out.error_message().find("pwm0/duty_cycle"), std::string::npos) << out.error_message();
}

TEST_F(FakeSysfs, EnableBeforeOpenIsUnavailable) {
  PwmTorqueOutput out(config());
  EXPECT_EQ(out.enable(true).error(), Error::kUnavailable);
  EXPECT_FALSE(out.enabled());
}

}  // namespace
