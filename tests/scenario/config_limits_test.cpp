// Values no gimbal run can mean, refused with their key before anything runs (docs/config.md,
// "Limits"): durations that give no estimator step or more output than memory holds, absurd
// masses, inertias, lengths and sensor errors, quantizations below a float's resolution or
// above any signal; and a document of many bad keys, whose report is bounded.
#include <gtest/gtest.h>

#include <string>

#include "config_expect.hpp"
#include "gimbal/config/toml_reader.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim {
namespace {

using testing::error_of;
using testing::RangeCase;
using testing::reports;

void expect_refused(const RangeCase& c) {
  const std::string e = error_of(c.doc);
  EXPECT_TRUE(reports(e, c.key, c.reason))
      << "expected " << c.key << ": " << c.reason << "\ngot: " << e;
}

void expect_accepted(const std::string& doc) {
  const auto r = load_config_string(doc);
  EXPECT_TRUE(r.has_value()) << doc << "\n" << (r ? std::string() : r.error());
}

TEST(ConfigLimits, DurationsWithoutAStepOrBeyondTheSeriesAreRefused) {
  // 1e12 s failed later with std::bad_alloc (the series reserve); 1e-300 s ran 0 steps and
  // printed figures.
  expect_refused({"[scenario]\nduration_s = 1e12", "scenario.duration_s", "must be <= "});
  expect_refused({"[scenario]\nduration_s = 1e-300", "scenario.duration_s", "estimator step"});
  expect_refused({"[scenario]\nduration_s = 0.004", "scenario.duration_s", "estimator step"});
  // 20 000 s at 2 kHz, one record every 20 steps: 2 000 001 records.
  expect_refused({"[scenario]\nduration_s = 20000", "scenario.duration_s", "output_decimation"});
  expect_accepted("[scenario]\nduration_s = 20000\noutput_decimation = 200");
  expect_accepted("[scenario]\nduration_s = 0.005");
  expect_accepted("[scenario]\nduration_s = 600");
}

TEST(ConfigLimits, AbsurdRatesAreRefused) {
  expect_refused({"[scenario]\ninner_rate_hz = 1e300", "scenario.inner_rate_hz", "must be <= "});
  expect_refused({"[scenario]\nestimator_rate_hz = 1e300\ninner_rate_hz = 1e300",
                  "scenario.estimator_rate_hz", "must be <= "});
}

TEST(ConfigLimits, WhatTheStabilizerRefusesIsRefusedAsAConfig) {
  // 400 Hz is below half the inner rate but 2 pi wn T = 1.26: the run's stabilizer refused it
  // after the config was accepted ("controller: configuration refused", exit 1).
  expect_refused({"[controller]\nwn_hz = 400", "controller.wn_hz", "refused by the stabilizer"});
  expect_accepted("[controller]\nwn_hz = 300");
  // An axis's own natural frequency by the same rules (0 is wn_hz's).
  expect_refused({"[controller]\nwn_elevation_hz = 400", "controller.wn_hz", "wn_elevation_hz"});
  expect_refused({"[controller]\nwn_azimuth_hz = 1500", "controller.wn_azimuth_hz",
                  "below half of scenario.inner_rate_hz"});
  expect_refused({"[controller]\nwn_elevation_hz = -1", "controller.wn_elevation_hz", ">= 0"});
  expect_refused({"[controller]\nwn_azimuth_hz = nan", "controller.wn_azimuth_hz", ""});
  expect_accepted("[controller]\nwn_elevation_hz = 30\nwn_azimuth_hz = 0");
}

TEST(ConfigLimits, AbsurdPlantParametersAreRefused) {
  const RangeCase cases[] = {
      {"[plant]\nm_a_kg = 1e300", "plant.m_a_kg", "must be in [0.01, 10000]"},
      {"[plant]\nm_m_kg = 1e-300", "plant.m_m_kg", "must be in [0.01, 10000]"},
      {"[plant]\nJ_Ga_a_kg_m2 = [[1e300, 0, 0], [0, 1e300, 0], [0, 0, 1e300]]",
       "plant.J_Ga_a_kg_m2", "principal moments must be in [1e-06, 10000]"},
      {"[plant]\nJ_Gm_m_kg_m2 = [[1e-30, 0, 0], [0, 1e-30, 0], [0, 0, 1e-30]]",
       "plant.J_Gm_m_kg_m2", "principal moments must be in [1e-06, 10000]"},
      {"[plant]\nr_m_a_a_m = [0, 0, 1e300]", "plant.r_m_a_a_m[2]", "must be in [-10, 10]"},
      {"[plant]\ng_m_s2 = 1e300", "plant.g_m_s2", "must be <= 100"},
      {"[plant]\nb_e_N_m_s_rad = 1e300", "plant.b_e_N_m_s_rad", "must be <= 10000"},
  };
  for (const RangeCase& c : cases) {
    expect_refused(c);
  }
}

TEST(ConfigLimits, AbsurdSensorErrorsAndQuantizationsAreRefused) {
  const RangeCase cases[] = {
      // 1e-300 deg/s: the reading divided by it overflows; 1e300: every reading rounds to 0.
      {"[sensors.dtg]\nquantization_deg_s = 1e-300", "sensors.dtg.quantization_deg_s",
       "0 (off) or >= 1e-09"},
      {"[sensors.dtg]\nquantization_deg_s = 1e300", "sensors.dtg.quantization_deg_s",
       "must be <= 10"},
      {"[sensors.encoders]\ncounts_per_rev = [1, 4096, 0]", "sensors.encoders.counts_per_rev[0]",
       "0 (off) or >= 360"},
      {"[sensors.dtg]\narw_deg_sqrt_h = 1e300", "sensors.dtg.arw_deg_sqrt_h", "must be <= 1000"},
      {"[sensors.dtg]\nfixed_bias_deg_h = [1e300, 0]", "sensors.dtg.fixed_bias_deg_h[0]",
       "must be in [-100000, 100000]"},
      {"[sensors.ins]\nlatency_s = 1e300", "sensors.ins.latency_s", "must be <= 10"},
      {"[sensors.encoders]\nsigma_deg = [1e300, 0, 0]", "sensors.encoders.sigma_deg[0]",
       "must be <= 10"},
  };
  for (const RangeCase& c : cases) {
    expect_refused(c);
  }
  expect_accepted("[sensors.dtg]\nquantization_deg_s = 0.0");
  expect_accepted("[sensors.dtg]\nquantization_deg_s = 1e-4");
  expect_accepted("[sensors.encoders]\ncounts_per_rev = [0, 360, 4294967295]");
}

std::size_t line_count(const std::string& s) {
  std::size_t n = s.empty() ? 0 : 1;
  for (const char c : s) {
    n += c == '\n' ? 1 : 0;
  }
  return n;
}

TEST(ConfigLimits, ThousandsOfBadKeysGiveABoundedReport) {
  // 52 MB of bad keys gave 4 M lines of errors and 1.5 GB of memory.
  std::string doc;
  constexpr int kBad = 100'000;
  for (int i = 0; i < kBad; ++i) {
    doc += "bad_key_" + std::to_string(i) + " = 1\n";
  }
  const std::string e = error_of(doc);
  EXPECT_LE(line_count(e), config::kMaxReportedConfigProblems + 1) << e.substr(0, 2000);
  EXPECT_TRUE(reports(e, "bad_key_0", "unknown key")) << e.substr(0, 2000);
  EXPECT_CONTAINS(
      e, "... and " + std::to_string(kBad - config::kMaxReportedConfigProblems) + " more problems");
}

TEST(ConfigLimits, ADocumentLargerThanAnyConfigIsRefusedUnread) {
  const std::string big(config::kMaxConfigBytes + 1, '\n');
  EXPECT_CONTAINS(error_of(big), "larger than");
  expect_accepted(std::string(1000, '\n'));
}

TEST(ConfigLimits, ListsOfTermsAreBounded) {
  std::string doc = "[scenario.motion.roll]\nterms = [\n";
  for (int i = 0; i < 300; ++i) {
    doc += "  { amplitude_deg = 0.001, omega_rad_s = 1.0, phase_rad = 0.0 },\n";
  }
  doc += "]\n";
  expect_refused({doc.c_str(), "scenario.motion.roll.terms", "at most 256"});
}

}  // namespace
}  // namespace gimbal::sim
