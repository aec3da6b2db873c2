// What gimbal-fw's start() would refuse (fw::validate(), the guidance and health set-ups) is
// refused when the file is loaded, naming the TOML key: so `gimbal-fw --print-config` refuses
// it too, with exit 2, instead of a start that fails with a firmware field name.
#include <gtest/gtest.h>

#include <string>

#include "gimbal/fw_config/host_config.hpp"

namespace gimbal::hostcfg {
namespace {

struct Case {
  const char* doc;
  const char* key;  ///< the TOML key the message must start with (after the source)
  const char* why;  ///< a part of the reason
};

void expect_refused(const Case& c) {
  const auto r = load_host_config_string(c.doc, "f.toml");
  ASSERT_FALSE(r.has_value()) << c.doc;
  EXPECT_NE(r.error().find(std::string("f.toml: ") + c.key + ": "), std::string::npos)
      << "expected " << c.key << "\ngot: " << r.error();
  EXPECT_NE(r.error().find(c.why), std::string::npos) << r.error();
}

TEST(FirmwareLimits, RatesTheFirmwareCannotRunAreRefusedWithTheirKey) {
  const Case cases[] = {
      // 666 666.67 ns: not a whole number of nanoseconds.
      {"[scenario]\ninner_rate_hz = 1500\nestimator_rate_hz = 300", "scenario.inner_rate_hz",
       "whole number of nanoseconds"},
      // 2.5 ms: no DTG output rate (500 .. 4000 Hz) has a multiple of it as its period.
      {"[scenario]\ninner_rate_hz = 400\nestimator_rate_hz = 200\n[controller]\nwn_hz = 50",
       "scenario.inner_rate_hz", "DTG output rate"},
      // 50 us: below the 100 us the Linux tick waiter keeps.
      {"[scenario]\ninner_rate_hz = 20000\nestimator_rate_hz = 200", "scenario.inner_rate_hz",
       "platform's clock"},
      // The firmware rounds rates to whole Hz: 1000.4 Hz would run at 1000 Hz.
      {"[scenario]\ninner_rate_hz = 1000.4\nestimator_rate_hz = 200.08", "scenario.inner_rate_hz",
       "whole number of Hz"},
      {"[firmware]\ntelemetry_hz = 3", "firmware.telemetry_hz", "divide the inner rate"},
      {"[firmware]\ntelemetry_hz = 4000", "firmware.telemetry_hz", "divide the inner rate"},
      {"[firmware]\nhealth_hz = 7", "firmware.health_hz", "divide the inner rate"},
  };
  for (const Case& c : cases) {
    expect_refused(c);
  }
}

TEST(FirmwareLimits, GuidanceGainsTheGuidanceRefusesAreRefusedWithTheirKey) {
  // cage_gain_1_s * 0.1 s (guidance's longest step) must stay <= 1: 50 /s passed the key's
  // range [0.001, 100] and failed the start.
  expect_refused({"[firmware.guidance]\ncage_gain_1_s = 50", "firmware.guidance.cage_gain_1_s",
                  "refused by the guidance"});
}

TEST(FirmwareLimits, WhatTheFirmwareRunsIsAccepted) {
  for (const char* doc : {"", "[scenario]\ninner_rate_hz = 1000\n[firmware]\ntelemetry_hz = 25",
                          "[scenario]\ninner_rate_hz = 2500\nestimator_rate_hz = 250\n"
                          "[sensors.ins]\nrate_hz = 250",
                          "[scenario]\ninner_rate_hz = 8000\nestimator_rate_hz = 400\n"
                          "[sensors.ins]\nrate_hz = 200",
                          "[firmware.guidance]\ncage_gain_1_s = 10"}) {
    const auto r = load_host_config_string(doc);
    EXPECT_TRUE(r.has_value()) << doc << "\n" << (r ? std::string() : r.error());
  }
}

TEST(FirmwareLimits, AFileLargerThanAnyConfigIsRefusedUnread) {
  // /dev/zero never ends: read whole, it would take all the memory there is.
  const auto r = load_host_config_file("/dev/zero");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("larger than"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace gimbal::hostcfg
