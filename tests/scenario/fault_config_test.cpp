// [faults] in the TOML config (docs/config.md, "[faults]"): every kind with every key loads and
// comes back from to_toml bit for bit; every bad value is refused with its key and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fault_config_support.hpp"
#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/fault_schedule.hpp"

namespace gimbal::sim {
namespace {

using test::error_of;
using test::event;

/// Every kind once, each with every key it takes.
constexpr const char* kEveryKind = R"toml(
[[faults.event]]
time_s = 0.5
kind = "dtg_crc"
count = 3
[[faults.event]]
time_s = 0.6
kind = "dtg_glitch"
count = 2
[[faults.event]]
time_s = 0.7
kind = "dtg_all_zero"
count = 1
[[faults.event]]
time_s = 0.8
kind = "dtg_all_one"
count = 4
[[faults.event]]
time_s = 0.9
kind = "dtg_repeat"
count = 5
[[faults.event]]
time_s = 1.0
kind = "dtg_drop"
count = 6
[[faults.event]]
time_s = 1.1
kind = "dtg_stuck"
duration_s = 0.003
[[faults.event]]
time_s = 1.2
kind = "encoder_glitch"
joint = "azimuth"
line = "b"
width_us = 3.5
count = 2
[[faults.event]]
time_s = 1.3
kind = "encoder_illegal"
joint = "elevation"
count = 2
[[faults.event]]
time_s = 1.4
kind = "encoder_storm"
joint = "base"
line = "index"
pulses = 300
period_us = 1.5
duration_s = 0.01
[[faults.event]]
time_s = 1.5
kind = "encoder_lost_edges"
joint = "azimuth"
count = 7
[[faults.event]]
time_s = 1.6
kind = "encoder_index_spurious"
joint = "elevation"
width_us = 4.0
count = 1
[[faults.event]]
time_s = 1.7
kind = "encoder_index_missing"
joint = "base"
count = 2
[[faults.event]]
time_s = 1.8
kind = "can_drop"
id = 0x100
id_mask = 0x7FC
count = 100
[[faults.event]]
time_s = 1.9
kind = "can_delay"
id = 0x101
id_mask = 0x7FF
count = 3
delay_ms = 12.5
[[faults.event]]
time_s = 2.0
kind = "can_corrupt"
id = 0x102
id_mask = 0x7FF
count = 2
byte = 5
xor = 0x80
[[faults.event]]
time_s = 2.1
kind = "can_duplicate"
id = 0x120
id_mask = 0x7FE
count = 4
[[faults.event]]
time_s = 2.2
kind = "can_flood"
id = 0x0
rate_hz = 8000
duration_s = 0.25
e2e = 1
[[faults.event]]
time_s = 2.3
kind = "can_bus_off"
duration_s = 0.3
[[faults.event]]
time_s = 2.4
kind = "ins_silence"
duration_s = 0.2
[[faults.event]]
time_s = 2.5
kind = "ins_stale"
duration_s = 0.4
age_ms = 80
[[faults.event]]
time_s = 2.6
kind = "ins_frozen_counter"
duration_s = 0.1
[[faults.event]]
time_s = 2.7
kind = "cpu_stall"
stall_ms = 1.2
count = 12
)toml";

TEST(FaultConfig, NoSectionMeansNoFaultsAndWritesNone) {
  const SimConfig d = default_config();
  EXPECT_TRUE(d.faults.events.empty());
  EXPECT_EQ(to_toml(d).find("faults"), std::string::npos);
}

TEST(FaultConfig, EveryKindWithEveryKeyLoadsAndComesBackExactly) {
  auto c = load_config_string(kEveryKind);
  ASSERT_TRUE(c.has_value()) << c.error();
  ASSERT_EQ(c->faults.events.size(), kFaultKindCount);
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    EXPECT_EQ(static_cast<std::size_t>(c->faults.events[i].kind), i) << i;
  }
  const FaultEvent& glitch = c->faults.events[7];
  EXPECT_EQ(glitch.joint, FaultJoint::kAzimuth);
  EXPECT_EQ(glitch.line, FaultLine::kB);
  EXPECT_DOUBLE_EQ(glitch.width_s, 3.5e-6);
  EXPECT_EQ(c->faults.events[13].count, 100U);
  EXPECT_EQ(c->faults.events[13].can_id_mask, 0x7FC);
  EXPECT_DOUBLE_EQ(c->faults.events[14].delay_s, 12.5e-3);
  EXPECT_EQ(c->faults.events[15].xor_mask, 0x80);
  EXPECT_DOUBLE_EQ(c->faults.events[20].age_s, 0.08);
  EXPECT_DOUBLE_EQ(c->faults.events[22].stall_s, 1.2e-3);
  const std::string text = to_toml(*c);
  auto back = load_config_string(text);
  ASSERT_TRUE(back.has_value()) << back.error() << "\n" << text;
  EXPECT_EQ(back->faults, c->faults);
  EXPECT_EQ(to_toml(*back), text);
}

TEST(FaultConfig, OptionalKeysTakeTheirDefaults) {
  auto c = load_config_string(event("time_s = 1\nkind = \"encoder_storm\"\njoint = \"base\"\n"));
  ASSERT_TRUE(c.has_value()) << c.error();
  const FaultEvent& e = c->faults.events.at(0);
  EXPECT_EQ(e.line, FaultLine::kA);
  EXPECT_EQ(e.pulses, 200U);
  EXPECT_DOUBLE_EQ(e.duration_s, 0.0);  // one tick
  EXPECT_DOUBLE_EQ(e.time_s, 1.0);
}

TEST(FaultConfig, AThousandEventsAndAHundredInsDropsLoad) {
  std::string doc;
  for (int i = 0; i < static_cast<int>(kMaxFaultEvents); ++i) {
    doc += event("time_s = " + std::to_string(0.01 * i) + "\nkind = \"can_drop\"\nid = 0x100\n");
  }
  auto c = load_config_string(doc);
  ASSERT_TRUE(c.has_value()) << c.error().substr(0, 400);
  EXPECT_EQ(c->faults.events.size(), kMaxFaultEvents);
  const std::string more = doc + event("time_s = 20\nkind = \"dtg_crc\"\n");
  EXPECT_NE(error_of(more).find("faults.event (line 1): at most 1024 events (got 1025)"),
            std::string::npos)
      << error_of(more);
}

TEST(FaultConfig, DescribeNamesEveryKeyOfTheKind) {
  FaultEvent e;
  e.kind = FaultKind::kEncoderGlitch;
  e.time_s = 1.5;
  e.joint = FaultJoint::kElevation;
  EXPECT_EQ(describe(e),
            "1.5 s encoder_glitch joint=\"elevation\" line=\"a\" count=1 width_us=2.0");
}

}  // namespace
}  // namespace gimbal::sim
