// [faults] in the TOML config: every bad value is refused with its key, its line and the reason
// (docs/config.md, "[faults]").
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

TEST(FaultConfig, UnknownKeysAreRefusedWithTheirName) {
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"dtg_crc\"\ncuont = 2\n"))
                .find("faults.event[0].cuont (line 4): unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("[faults]\nevents = []\n").find("faults.events (line 2): unknown key"),
            std::string::npos);
  const std::string other = error_of(event("time_s = 1\nkind = \"dtg_crc\"\nwidth_us = 2\n"));
  EXPECT_NE(other.find("faults.event[0].width_us (line 4): not a key of kind \"dtg_crc\" (its "
                       "keys: time_s, kind, count)"),
            std::string::npos)
      << other;
}

TEST(FaultConfig, MissingKeysAndBadNamesAreRefused) {
  EXPECT_NE(error_of(event("kind = \"dtg_crc\"\n"))
                .find("faults.event[0].time_s (line 1): "
                      "missing key"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\n")).find("faults.event[0].kind (line 1): missing key"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"ins_silence\"\n"))
                .find("faults.event[0].duration_s (line 1): missing key (kind \"ins_silence\" "
                      "needs it)"),
            std::string::npos);
  const std::string kind = error_of(event("time_s = 1\nkind = \"dtg_crcc\"\n"));
  EXPECT_NE(kind.find("faults.event[0].kind (line 3): must be one of \"dtg_crc\", "),
            std::string::npos)
      << kind;
  EXPECT_NE(kind.find("(got \"dtg_crcc\")"), std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"encoder_glitch\"\njoint = \"roll\"\n"))
                .find("faults.event[0].joint (line 4): must be one of \"base\", \"azimuth\", "
                      "\"elevation\" (got \"roll\")"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"encoder_illegal\"\n"))
                .find("faults.event[0].joint (line 1): missing key"),
            std::string::npos);
}

TEST(FaultConfig, WrongTypesAndIntegersOutOfRangeAreRefused) {
  EXPECT_NE(error_of(event("time_s = \"1\"\nkind = \"dtg_crc\"\n"))
                .find("faults.event[0].time_s (line 2): expected a number, got a string"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = 3\n")).find("(got an integer)"), std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"dtg_crc\"\ncount = 1.5\n"))
                .find("faults.event[0].count (line 4): expected an integer, got a float"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"dtg_crc\"\ncount = 0\n"))
                .find("faults.event[0].count (line 4): must be in [1, 1000000] (got 0)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"can_drop\"\nid = 0x800\n"))
                .find("faults.event[0].id (line 4): must be in [0, 2047] (got 2048)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"can_flood\"\nduration_s = 1\ne2e = 2\n"))
                .find("faults.event[0].e2e (line 5): must be in [0, 1] (got 2)"),
            std::string::npos);
  EXPECT_NE(error_of("faults = 3\n").find("faults (line 1): expected a table"), std::string::npos);
  EXPECT_NE(error_of("[faults]\nevent = 3\n").find("expected an array of tables"),
            std::string::npos);
}

TEST(FaultConfig, NumbersOutOfRangeAreRefusedInTheirTomlUnit) {
  EXPECT_NE(error_of(event("time_s = -1\nkind = \"dtg_crc\"\n"))
                .find("faults.event[0].time_s: must be in [0, 10000000] (got -1.0)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = nan\nkind = \"dtg_crc\"\n")).find("(got nan)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"ins_silence\"\nduration_s = 0\n"))
                .find("faults.event[0].duration_s: must be in (0, 10000000] (got 0.0)"),
            std::string::npos);
  EXPECT_NE(
      error_of(event("time_s = 1\nkind = \"ins_silence\"\nduration_s = inf\n")).find("(got inf)"),
      std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"encoder_glitch\"\njoint = \"base\"\n"
                           "width_us = 0\n"))
                .find("faults.event[0].width_us: must be in (0, 1000] (got 0.0)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"cpu_stall\"\nstall_ms = 20000\n"))
                .find("faults.event[0].stall_ms: must be in (0, 10000] (got 20000.0)"),
            std::string::npos);
  EXPECT_NE(error_of(event("time_s = 1\nkind = \"ins_stale\"\nduration_s = 1\nage_ms = 600\n"))
                .find("faults.event[0].age_ms: must be in (0, 500]"),
            std::string::npos);
  // A storm of duration 0 is one tick; a bus-off of 0 holds nothing: both are valid.
  EXPECT_TRUE(load_config_string(event("time_s = 1\nkind = \"can_bus_off\"\nduration_s = 0\n"))
                  .has_value());
}

TEST(FaultConfig, AtMostEightFloodsAtOnce) {
  std::string doc;
  for (int i = 0; i < 9; ++i) {
    doc += event("time_s = " + std::to_string(1.0 + 0.01 * i) +
                 "\nkind = \"can_flood\"\nrate_hz = 100\nduration_s = 1\n");
  }
  EXPECT_NE(error_of(doc).find("more than 8 can_flood windows at once (at 1.08 s)"),
            std::string::npos)
      << error_of(doc);
}

TEST(FaultConfig, ValidateConfigChecksAScheduleBuiltInCode) {
  SimConfig c = default_config();
  FaultEvent e;
  e.kind = FaultKind::kCpuStall;
  e.time_s = 1.0;
  e.stall_s = std::nan("");
  c.faults.events.push_back(e);
  auto ok = validate_config(c);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find("faults.event[0].stall_ms: must be in (0, 10000] (got nan)"),
            std::string::npos)
      << ok.error();
}

}  // namespace
}  // namespace gimbal::sim
