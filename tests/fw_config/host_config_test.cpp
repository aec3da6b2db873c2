// The gimbal-fw config file: the scenario sections plus [firmware], [realtime], [board].
#include "gimbal/fw_config/host_config.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace gimbal::hostcfg {
namespace {

TEST(HostConfig, EveryKeyIsOptional) {
  auto c = load_host_config_string("");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->firmware.telemetry_hz, 50U);
  EXPECT_EQ(c->realtime.fifo_priority, 0);
  EXPECT_EQ(c->board.encoder_lines.size(), 9U);
  EXPECT_EQ(c->board.can_interface, "can0");
}

TEST(HostConfig, ReadsTheThreeSectionsAndTheScenario) {
  auto c = load_host_config_string(R"(
[scenario]
inner_rate_hz = 1000.0
[firmware]
telemetry_hz = 25
overrun_policy = "catch_up"
fatal_consecutive_overruns = 0
[firmware.health]
ins_timeout_ms = 250
[firmware.guidance]
hold_gain_1_s = 0.1
[realtime]
priority = 80
cpus = [1]
[board]
can_interface = "can1"
encoder_chip = "gpiochip2"
encoder_offsets = [10, 11, 12, 13, 14, 15, 16, 17, 18]
encoder_offset_deg = [0.0, 90.0, -10.0]
pwm_el_channel = 3
)",
                                   "test.toml");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->sim.scenario.inner_rate_hz, 1000.0);
  EXPECT_EQ(c->firmware.telemetry_hz, 25U);
  EXPECT_EQ(c->firmware.overrun_policy, fw::OverrunPolicy::kCatchUp);
  EXPECT_EQ(c->firmware.fatal_consecutive_overruns, 0U);
  EXPECT_EQ(c->firmware.health.ins_timeout_ns, 250'000'000U);
  EXPECT_DOUBLE_EQ(c->firmware.guidance.hold_gain_1_s, 0.1);
  EXPECT_EQ(c->realtime.fifo_priority, 80);
  ASSERT_EQ(c->realtime.cpus.size(), 1U);
  EXPECT_EQ(c->board.can_interface, "can1");
  EXPECT_EQ(c->board.encoder_lines[8].chip, "gpiochip2");
  EXPECT_EQ(c->board.encoder_lines[8].offset, 18U);
  EXPECT_NEAR(c->board.encoder_offset_rad[1], std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(c->board.pwm.elevation.channel, 3U);

  // The firmware config for the board takes the rates from the scenario and [firmware].
  const fw::FirmwareConfig f = firmware_config_for_board(*c);
  EXPECT_EQ(f.rates.inner_hz, 1000U);
  EXPECT_EQ(f.rates.telemetry_hz, 25U);
  EXPECT_EQ(f.dtg.odr, drivers::dtg::Odr::k1000Hz);
  EXPECT_EQ(f.dtg.filter, drivers::dtg::Filter::k250Hz);  // <= ODR / 4
  EXPECT_NEAR(f.encoders.encoders[1].offset_rad, std::numbers::pi / 2.0, 1e-12);
  EXPECT_TRUE(fw::validate(f, 100'000).has_value());
}

struct Bad {
  const char* toml;
  const char* says;
};

TEST(HostConfig, RefusesBadKeysNamingTheKeyAndTheLine) {
  const Bad cases[] = {
      {"[firmware]\ntelemetry_hz = 50\nfoo = 1\n", "test.toml:3: firmware.foo: unknown key"},
      {"[firmware]\noverrun_policy = \"maybe\"\n", "firmware.overrun_policy"},
      {"[firmware.health]\nins_timeout_ms = -5\n", "firmware.health.ins_timeout_ms"},
      {"[realtime]\npriority = 120\n", "realtime.priority"},
      {"[board]\nencoder_offsets = [1, 2]\n", "board.encoder_offsets"},
      {"[board]\nspi_clock_hz = \"fast\"\n", "board.spi_clock_hz: must be an integer"},
      {"[board]\ncan_interface = \"\"\n", "board.can_interface"},
      {"[scenario]\nbogus = 1\n", "scenario.bogus"},
      {"firmware = 3\n", "firmware must be a table"},
  };
  for (const Bad& b : cases) {
    auto c = load_host_config_string(b.toml, "test.toml");
    ASSERT_FALSE(c.has_value()) << b.toml;
    EXPECT_NE(c.error().find(b.says), std::string::npos) << c.error();
  }
}

TEST(HostConfig, PrintedSectionsLoadBackTheSame) {
  HostConfig c = default_host_config();
  c.firmware.telemetry_hz = 25;
  c.realtime.fifo_priority = 42;
  c.board.spi_device = "/dev/spidev1.1";
  auto back = load_host_config_string(host_sections_to_toml(c), "printed");
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(back->firmware.telemetry_hz, 25U);
  EXPECT_EQ(back->realtime.fifo_priority, 42);
  EXPECT_EQ(back->board.spi_device, "/dev/spidev1.1");
  EXPECT_EQ(host_sections_to_toml(*back), host_sections_to_toml(c));
}

TEST(HostConfig, GimbalSimReadsTheSameFile) {
  auto s = sim::load_config_string("[firmware]\ntelemetry_hz = 25\n[realtime]\npriority = 1\n");
  EXPECT_TRUE(s.has_value()) << s.error();
}

}  // namespace
}  // namespace gimbal::hostcfg
