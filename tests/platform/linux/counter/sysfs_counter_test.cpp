// The sysfs counter backend against a fake /sys/bus/counter/devices tree in a temporary folder.
#include "gimbal/platform/linux/sysfs_counter.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <unistd.h>

#include "gimbal/drivers/encoder/quadrature.hpp"

namespace gimbal::platform::counter {
namespace {

namespace fs = std::filesystem;

class FakeSysfs : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gimbal-counter-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    dir_ = root_ / "counter1" / "count0";
    fs::create_directories(dir_);
    write("count", "0\n");
    write("function", "quadrature x4\n");
    write("ceiling", "39999\n");
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::trunc) << text;  // same inode: an open fd sees it
  }
  SysfsCounterConfig config() const {
    return SysfsCounterConfig{.root = root_.string(), .device = 1, .count = 0};
  }
  fs::path root_;
  fs::path dir_;
};

TEST_F(FakeSysfs, ReadsTheCountAndTheCeiling) {
  SysfsCounter c(config());
  ASSERT_TRUE(c.open().has_value()) << c.message();
  EXPECT_EQ(c.modulus(), 40000U);
  write("count", "12345\n");
  EXPECT_EQ(c.read_count().value(), 12345U);
  write("count", "7\n");
  EXPECT_EQ(c.read_count().value(), 7U);
}

TEST_F(FakeSysfs, CountsThroughTheCeilingWrapToAnAngle) {
  SysfsCounter c(config());
  ASSERT_TRUE(c.open().has_value()) << c.message();
  write("count", "39998\n");
  const std::uint64_t before = c.read_count().value();
  write("count", "2\n");  // four counts forward, through the wrap
  const std::uint64_t after = c.read_count().value();
  const std::int64_t delta = drivers::encoder::counter_delta(after, before, c.modulus());
  EXPECT_EQ(delta, 4);
  const double step = 2.0 * std::numbers::pi / 40000.0;
  EXPECT_NEAR(drivers::encoder::counts_to_angle_rad(39998 + delta, 40000, 1, 0.0), 2.5 * step,
              1e-12);
}

TEST_F(FakeSysfs, MissingDeviceIsUnavailableAndNamesThePath) {
  SysfsCounterConfig cfg = config();
  cfg.device = 7;
  SysfsCounter c(cfg);
  EXPECT_EQ(c.open().error(), hal::Error::kUnavailable);
  EXPECT_NE(c.message().find("counter7/count0/count"), std::string::npos) << c.message();
  EXPECT_EQ(c.read_count().error(), hal::Error::kNotConfigured);
}

TEST_F(FakeSysfs, WrongFunctionIsNotConfigured) {
  write("function", "pulse-direction\n");
  SysfsCounter c(config());
  EXPECT_EQ(c.open().error(), hal::Error::kNotConfigured);
  EXPECT_NE(c.message().find("pulse-direction"), std::string::npos) << c.message();
}

TEST_F(FakeSysfs, MalformedCountIsAnIoErrorAndCounted) {
  SysfsCounter c(config());
  ASSERT_TRUE(c.open().has_value());
  write("count", "12a\n");
  EXPECT_EQ(c.read_count().error(), hal::Error::kIo);
  write("count", "");
  EXPECT_EQ(c.read_count().error(), hal::Error::kIo);
  write("count", "-3\n");
  EXPECT_EQ(c.read_count().error(), hal::Error::kIo);
  EXPECT_EQ(c.read_errors(), 3U);
  write("count", "5\n");
  EXPECT_EQ(c.read_count().value(), 5U);
}

TEST_F(FakeSysfs, WithoutCeilingTheCounterIs32Bit) {
  fs::remove(dir_ / "ceiling");
  fs::remove(dir_ / "function");
  SysfsCounter c(config());
  ASSERT_TRUE(c.open().has_value()) << c.message();
  EXPECT_EQ(c.modulus(), std::uint64_t{1} << 32);
}

}  // namespace
}  // namespace gimbal::platform::counter
