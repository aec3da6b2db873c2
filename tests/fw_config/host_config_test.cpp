// The gimbal-fw config file: the gimbal's sections plus [firmware], [realtime], [board], and
// the world's sections, which it leaves to gimbal-sim's reader.
#include "gimbal/fw_config/host_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "gimbal/estimator/units.hpp"
#include "gimbal/fw_config/firmware_check.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::hostcfg {
namespace {

TEST(HostConfig, EveryKeyIsOptional) {
  auto c = load_host_config_string("");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->firmware.rates.telemetry_hz, 50U);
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
  EXPECT_EQ(c->gimbal.inner_rate_hz, 1000.0);
  EXPECT_EQ(c->firmware.rates.telemetry_hz, 25U);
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
      {"[firmware]\ntelemetry_hz = 50\nfoo = 1\n", "firmware.foo (line 3): unknown key"},
      {"[firmware]\noverrun_policy = \"maybe\"\n", "firmware.overrun_policy"},
      {"[firmware.health]\nins_timeout_ms = -5\n", "firmware.health.ins_timeout_ms"},
      {"[realtime]\npriority = 120\n", "realtime.priority"},
      {"[board]\nencoder_offsets = [1, 2]\n", "board.encoder_offsets"},
      {"[board]\nspi_clock_hz = \"fast\"\n", "board.spi_clock_hz (line 2): expected an integer"},
      {"[board]\ncan_interface = \"\"\n", "board.can_interface"},
      {"[scenario]\nbogus = 1\n", "scenario.bogus (line 2): unknown key"},
      {"[plant]\nm_a_kg = true\n", "plant.m_a_kg (line 2): expected a number"},
      {"[plant]\nm_a_kg = -1.0\n", "plant.m_a_kg: must be > 0 (got -1.0)"},
      {"[scenario]\nestimator_rate_hz = 300\n", "scenario.estimator_rate_hz"},
      {"[fusion]\nhistory_steps = 65\n", "fusion.history_steps (line 2): must be in [1, 64]"},
      {"firmware = 3\n", "firmware (line 1): expected a table, got an integer"},
      {"[firmware.tune]\nmax_amplitude_N_m = 2.5\n", "firmware.tune.max_amplitude_N_m"},
      {"[firmware.tune]\nmax_torque_N_m = nan\n", "firmware.tune.max_torque_N_m"},
      {"[firmware.tune]\nmax_joint_rate_deg_s = 70\n", "firmware.tune.max_joint_rate_deg_s"},
      {"[firmware.tune]\nmultisine_period_samples = 1000\n",
       "firmware.tune.multisine_period_samples: 1000 is not a power of two"},
      // A count kept in ns: a value that rounds to 0 ns would mean "never fatal".
      {"[firmware]\nfatal_tick_lateness_ms = 1e-7\n",
       "firmware.fatal_tick_lateness_ms (line 2): rounds to 0, which means off"},
  };
  for (const Bad& b : cases) {
    auto c = load_host_config_string(b.toml, "test.toml");
    ASSERT_FALSE(c.has_value()) << b.toml;
    EXPECT_NE(c.error().find(b.says), std::string::npos) << c.error();
  }
}

TEST(HostConfig, AFirmwareValueOutOfRangeInACodeBuiltConfigIsRefusedNamed) {
  // What a file cannot hold (its ranges are checked as it is read) but code can set.
  HostConfig c = default_host_config();
  c.firmware.guidance.cage_gain_1_s = 1000.0;
  const auto r = check_firmware(c, "code");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("firmware.guidance.cage_gain_1_s"), std::string::npos) << r.error();
}

TEST(HostConfig, PrintedSectionsLoadBackTheSame) {
  HostConfig c = default_host_config();
  c.firmware.rates.telemetry_hz = 25;
  c.realtime.fifo_priority = 42;
  c.board.spi_device = "/dev/spidev1.1";
  c.firmware.tune.max_torque_N_m = 4.5;
  c.firmware.tune.max_excursion_rad = 0.05;
  auto back = load_host_config_string(host_sections_to_toml(c), "printed");
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(back->firmware.rates.telemetry_hz, 25U);
  EXPECT_EQ(back->realtime.fifo_priority, 42);
  EXPECT_EQ(back->board.spi_device, "/dev/spidev1.1");
  EXPECT_EQ(back->firmware.tune.max_torque_N_m, 4.5);
  EXPECT_EQ(firmware_config_for_board(*back).tune.max_torque_N_m, 4.5);
  EXPECT_EQ(host_sections_to_toml(*back), host_sections_to_toml(c));
}

/// A file under the test's temporary folder holding text.
std::string config_file(const char* name, const char* text) {
  const std::filesystem::path p = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

// `--config base.toml --config overlay.toml` (a gimbal-tune overlay): the later file's keys
// replace the earlier one's, the rest stays; both readers; a bad later file names its key.
TEST(HostConfig, LaterFilesOverlayEarlierOnes) {
  const std::vector<std::string> files = {
      config_file("base.toml", "[controller]\nwn_hz = 40.0\nxi = 0.7\n[firmware]\nhealth_hz = 5\n"),
      config_file("overlay.toml", "[controller]\nwn_hz = 16.5\n")};
  auto board = load_host_config_files(files);
  ASSERT_TRUE(board.has_value()) << board.error();
  EXPECT_EQ(board->gimbal.controller.wn_hz, 16.5);
  EXPECT_EQ(board->gimbal.controller.xi, 0.7);
  EXPECT_EQ(board->firmware.rates.health_hz, 5U);
  auto world = sim::load_config_files(files);
  ASSERT_TRUE(world.has_value()) << world.error();
  EXPECT_EQ(world->controller.wn_hz, 16.5);
  EXPECT_EQ(world->controller.xi, 0.7);
  EXPECT_EQ(load_host_config_files({})->gimbal.controller.wn_hz,
            default_host_config().gimbal.controller.wn_hz);
  const std::vector<std::string> bad = {files[0],
                                        config_file("bad.toml", "[controller]\nxi = -1.0\n")};
  auto refused = load_host_config_files(bad);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().find("controller.xi"), std::string::npos) << refused.error();
  EXPECT_FALSE(sim::load_config_files(bad).has_value());
}

TEST(HostConfig, GimbalSimReadsTheSameFile) {
  auto s = sim::load_config_string("[firmware]\ntelemetry_hz = 25\n[realtime]\npriority = 1\n");
  EXPECT_TRUE(s.has_value()) << s.error();
}

// The board reads the gimbal's keys, and leaves the world's to gimbal-sim: every key that
// gimbal-sim writes is one of the two, so the board accepts gimbal-sim's whole file.
TEST(HostConfig, TheBoardAcceptsEveryKeyGimbalSimWrites) {
  sim::SimConfig world = sim::default_config();
  world.scenario.duration_s = 7.0;
  world.faults.events.push_back(
      sim::FaultEvent{.time_s = 1.0, .kind = sim::FaultKind::kDtgCrc, .count = 2});
  const std::string text = sim::to_toml(world);
  ASSERT_NE(text.find("[scenario.motion.structural]"), std::string::npos) << text;
  ASSERT_NE(text.find("[[faults.event]]"), std::string::npos) << text;
  auto c = load_host_config_string(text, "sim.toml");
  EXPECT_TRUE(c.has_value()) << c.error();
}

// One file, two readers: the gimbal's keys come out the same from both, defaults included.
TEST(HostConfig, BothReadersGiveTheSameGimbal) {
  EXPECT_EQ(config::gimbal_to_toml(sim::gimbal_part(sim::default_config())),
            config::gimbal_to_toml(default_host_config().gimbal));
  const char* doc =
      "[scenario]\ninner_rate_hz = 1000\nestimator_rate_hz = 100\nlatitude_deg = -33.5\n"
      "duration_s = 5\n[plant]\nm_m_kg = 15.5\n[estimator]\nencoder_sigma_deg = [0.1, 0.1, "
      "0.1]\n[fusion]\nhistory_steps = 8\n[controller]\nwn_hz = 40\n[firmware]\nhealth_hz = 5\n";
  auto board = load_host_config_string(doc, "f.toml");
  auto world = sim::load_config_string(doc, "f.toml");
  ASSERT_TRUE(board.has_value()) << board.error();
  ASSERT_TRUE(world.has_value()) << world.error();
  EXPECT_EQ(config::gimbal_to_toml(board->gimbal),
            config::gimbal_to_toml(sim::gimbal_part(*world)));
  EXPECT_EQ(board->gimbal.latitude_rad, -33.5 * est::units::kDeg);
  EXPECT_EQ(board->gimbal.estimator.latitude_rad, board->gimbal.latitude_rad);  // derived
  EXPECT_EQ(board->gimbal.controller.rate_hz, 1000.0);
}

// The board does not check the world's sections: gimbal-sim and gimbal-fw-sim do.
TEST(HostConfig, TheWorldsSectionsAreGimbalSimsToCheck) {
  const Bad cases[] = {
      {"[sensors.dtg]\nbogus = 1\n", "sensors.dtg.bogus (line 2): unknown key"},
      {"[scenario]\nduration_s = -1\n", "scenario.duration_s: must be > 0"},
      {"[verdict]\nfail_on_gimbal_lock = 3\n", "verdict.fail_on_gimbal_lock (line 2)"},
  };
  for (const Bad& b : cases) {
    EXPECT_TRUE(load_host_config_string(b.toml, "f.toml").has_value()) << b.toml;
    auto world = sim::load_config_string(b.toml, "f.toml");
    ASSERT_FALSE(world.has_value()) << b.toml;
    EXPECT_NE(world.error().find(b.says), std::string::npos) << world.error();
  }
}

// The stabilizer's notches (the auto-tune's overlay writes them), read by both programs.
TEST(HostConfig, NotchesAreReadCheckedAndWrittenBack) {
  const char* doc =
      "[controller]\nnotch_elevation = [{ center_hz = 150.0, bandwidth_hz = 30.0, depth_db = 20.0 "
      "}, { center_hz = 410.0, bandwidth_hz = 60.0, depth_db = 12.0 }]\n"
      "[[controller.notch_azimuth]]\ncenter_hz = 220.0\nbandwidth_hz = 40.0\ndepth_db = 30.0\n";
  auto c = load_host_config_string(doc, "f.toml");
  ASSERT_TRUE(c.has_value()) << c.error();
  const ctl::StabilizerConfig& k = c->gimbal.controller;
  ASSERT_EQ(k.notch_count_e, 2);
  ASSERT_EQ(k.notch_count_a, 1);
  EXPECT_EQ(k.notch_e[1],
            (ctl::NotchConfig{.center_hz = 410.0, .bandwidth_hz = 60.0, .depth_db = 12.0}));
  EXPECT_EQ(k.notch_a[0].center_hz, 220.0);
  // The firmware runs what was read.
  EXPECT_EQ(firmware_config_for_board(*c).controller, k);
  // gimbal-sim reads the same, and both write it back as read.
  auto world = sim::load_config_string(doc, "f.toml");
  ASSERT_TRUE(world.has_value()) << world.error();
  EXPECT_EQ(world->controller, k);
  auto back = load_host_config_string(config::gimbal_to_toml(c->gimbal), "back.toml");
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(back->gimbal.controller, k);
}

TEST(HostConfig, BadNotchesAreRefusedNamingTheNotch) {
  const Bad cases[] = {
      {"[controller]\nnotch_elevation = [{ center_hz = 150.0, bandwidth_hz = 30.0, depth_db = "
       "90.0 }]\n",
       "controller.notch_elevation[0].depth_db: must be in (0, 80] (got 90.0)"},
      {"[controller]\nnotch_elevation = [{ center_hz = 950.0, bandwidth_hz = 30.0, depth_db = "
       "20.0 }]\n",
       "controller.notch_elevation[0]: the center must be > 0 and below 0.45 x the sample rate"},
      {"[controller]\nnotch_azimuth = [{ center_hz = 150.0, bandwidth_hz = 30.0 }]\n",
       "controller.notch_azimuth[0].depth_db (line 2): missing key"},
      {"[controller]\nnotch_azimuth = [{ center_hz = 150.0, bandwidth_hz = 30.0, depth_db = 3.0, "
       "q = 1 }]\n",
       "controller.notch_azimuth[0].q (line 2): unknown key"},
      {"[controller]\nnotch_azimuth = [{ center_hz = 150.0, bandwidth_hz = 400.0, depth_db = 3.0 "
       "}]\n",
       "controller.notch_azimuth[0]: the bandwidth must be > 0 and narrow enough"},
      {"[controller]\nnotch_azimuth = [{center_hz=1.0,bandwidth_hz=1.0,depth_db=1.0}, "
       "{center_hz=1.0,bandwidth_hz=1.0,depth_db=1.0}, "
       "{center_hz=1.0,bandwidth_hz=1.0,depth_db=1.0}, "
       "{center_hz=1.0,bandwidth_hz=1.0,depth_db=1.0}, "
       "{center_hz=1.0,bandwidth_hz=1.0,depth_db=1.0}]\n",
       "controller.notch_azimuth (line 2): at most 4 elements (got 5)"},
  };
  for (const Bad& b : cases) {
    auto c = load_host_config_string(b.toml, "test.toml");
    ASSERT_FALSE(c.has_value()) << b.toml;
    EXPECT_NE(c.error().find(b.says), std::string::npos) << c.error();
    auto world = sim::load_config_string(b.toml, "test.toml");
    ASSERT_FALSE(world.has_value()) << b.toml;
    EXPECT_NE(world.error().find(b.says), std::string::npos) << world.error();
  }
}

}  // namespace
}  // namespace gimbal::hostcfg
