// Loading: defaults, overlay, unit conversion, and every kind of bad input refused with the
// key path in the message.
#include "gimbal/scenario/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "config_compare.hpp"
#include "config_expect.hpp"

namespace gimbal::sim {
namespace {

using est::units::kDeg;
using est::units::kDegPerHour;

using testing::error_of;
using testing::reports;

TEST(Config, EmptyDocumentGivesTheDefaults) {
  const auto c = load_config_string("");
  ASSERT_TRUE(c.has_value()) << c.error();
  const auto d = testing::diff(*c, default_config());
  EXPECT_TRUE(d.differing.empty()) << testing::join(d.differing);
}

TEST(Config, DefaultsAreThePapersValuesAndValid) {
  const SimConfig c = default_config();
  EXPECT_TRUE(validate_config(c).has_value());
  EXPECT_EQ(c.scenario.duration_s, 120.0);
  EXPECT_EQ(c.scenario.seed, 1U);
  EXPECT_EQ(c.scenario.inner_rate_hz, 2000.0);
  EXPECT_EQ(c.scenario.plant_substeps, 1);
  EXPECT_EQ(c.scenario.estimator_rate_hz, 200.0);
  EXPECT_EQ(c.scenario.latitude_rad, 39.9 * kDeg);
  EXPECT_EQ(c.scenario.motion, paper_motion());
  EXPECT_EQ(c.sensors.dtg.fixed_bias_rad_s, Eigen::Vector2d(100.0, 100.0) * kDegPerHour);
  EXPECT_EQ(c.sensors.ins.euler_sigma_rad, Eigen::Vector3d(0.05, 0.05, 0.2) * kDeg);
  EXPECT_EQ(c.sensors.ins.rate_hz, 200.0);
  EXPECT_EQ(c.sensors.encoders.sigma_rad, Eigen::Vector3d::Constant(0.05 * kDeg));
  EXPECT_EQ(c.controller.wn_hz, 100.0);
  EXPECT_EQ(c.controller.xi, 0.8);
  // Derived copies.
  EXPECT_EQ(c.estimator.rate_hz, 200.0);
  EXPECT_EQ(c.controller.rate_hz, 2000.0);
  EXPECT_EQ(inner_steps_per_estimator_step(c.scenario), 10);
}

TEST(Config, DocumentOverlaysTheDefaultsAndConvertsUnits) {
  const auto c = load_config_string(R"(
[scenario]
duration_s = 600       # an integer is accepted for a float key
inner_rate_hz = 4000.0
[sensors.dtg]
fixed_bias_deg_h = [50.0, -20.0]
arw_deg_sqrt_h = 0.3
[plant]
m_m_kg = 15.5
[estimator]
bias_prior_deg_h = [5.0, 100.0, 100.0]
bias_state_tau_s = [inf, inf, 3600.0]
)");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->scenario.duration_s, 600.0);
  EXPECT_EQ(c->controller.rate_hz, 4000.0);  // derived
  EXPECT_EQ(c->sensors.dtg.fixed_bias_rad_s, Eigen::Vector2d(50.0, -20.0) * kDegPerHour);
  EXPECT_EQ(c->sensors.dtg.arw_rad_sqrt_s, 0.3 * est::units::kDegPerSqrtHour);
  EXPECT_EQ(c->plant.m_m_kg, 15.5);
  EXPECT_EQ(c->estimator.bias_prior_rad_s, Eigen::Vector3d(5.0, 100.0, 100.0) * kDegPerHour);
  EXPECT_TRUE(std::isinf(c->estimator.bias_state_tau_s.x()));
  EXPECT_EQ(c->estimator.bias_state_tau_s.z(), 3600.0);
  // Untouched keys keep their defaults.
  EXPECT_EQ(c->sensors.dtg.bias_instability_tau_s, 100.0);
  EXPECT_EQ(c->plant.m_a_kg, ctl::GimbalParams{}.m_a_kg);
}

TEST(Config, PresetReplacesTheProfileAndLaterKeysOverrideIt) {
  const auto c = load_config_string(R"(
[scenario.motion]
preset = "static"
[scenario.motion.roll]
terms = [ { amplitude_deg = 2.0, omega_rad_s = 1.0, phase_rad = 0.0 } ]
)");
  ASSERT_TRUE(c.has_value()) << c.error();
  MotionProfile expected;
  expected.roll.terms = {SineTerm{2.0 * kDeg, 1.0, 0.0}};
  EXPECT_EQ(c->scenario.motion, expected);
  EXPECT_EQ(c->scenario.motion_preset, "static");
}

TEST(Config, UnknownKeysAreRefusedAtEveryLevel) {
  EXPECT_CONTAINS(error_of("[scenaro]\nduration_s = 1\n"), "scenaro (line 1): unknown key");
  EXPECT_CONTAINS(error_of("[scenario]\ndurations_s = 1\n"),
                  "scenario.durations_s (line 2): unknown key");
  EXPECT_CONTAINS(error_of("[sensors.dtg]\narw = 0.1\n"), "sensors.dtg.arw (line 2): unknown key");
  EXPECT_CONTAINS(error_of("[scenario.motion.roll]\namplitude_deg = 1.0\n"),
                  "scenario.motion.roll.amplitude_deg");
  EXPECT_CONTAINS(error_of("[scenario.motion.roll]\nterms = [ { amplitude_deg = 1.0, omega_rad_s = "
                           "1.0, phase_rad = 0.0, damping = 0.1 } ]\n"),
                  "scenario.motion.roll.terms[0].damping (line 2): unknown key");
}

TEST(Config, WrongTypesAreRefused) {
  EXPECT_CONTAINS(error_of("[scenario]\nduration_s = \"long\"\n"),
                  "scenario.duration_s (line 2): expected a number, got a string");
  EXPECT_CONTAINS(error_of("[scenario]\nearth_rate_enabled = 1\n"),
                  "scenario.earth_rate_enabled (line 2): expected a boolean");
  EXPECT_CONTAINS(error_of("[scenario]\nseed = 1.5\n"),
                  "scenario.seed (line 2): expected an integer, got a float");
  EXPECT_CONTAINS(error_of("scenario = 3\n"),
                  "scenario (line 1): expected a table, got an integer");
  EXPECT_CONTAINS(
      error_of("[sensors.ins]\neuler_error_model = \"pink\"\n"),
      "sensors.ins.euler_error_model (line 2): must be one of \"white\", \"gauss_markov\"");
  EXPECT_CONTAINS(error_of("[sensors.dtg]\nfixed_bias_deg_h = [1.0, \"x\"]\n"),
                  "sensors.dtg.fixed_bias_deg_h[1] (line 2): expected a number, got a string");
  EXPECT_CONTAINS(error_of("[scenario.motion]\npreset = \"bumpy\"\n"),
                  "scenario.motion.preset (line 2): unknown motion preset 'bumpy'");
}

TEST(Config, WrongArrayLengthsAreRefused) {
  EXPECT_CONTAINS(
      error_of("[sensors.dtg]\nfixed_bias_deg_h = [1.0, 2.0, 3.0]\n"),
      "sensors.dtg.fixed_bias_deg_h (line 2): expected an array of 2 numbers, got 3 elements");
  EXPECT_CONTAINS(
      error_of("[estimator]\nbias_prior_deg_h = [1.0]\n"),
      "estimator.bias_prior_deg_h (line 2): expected an array of 3 numbers, got 1 elements");
  EXPECT_CONTAINS(
      error_of("[plant]\nJ_Gm_m_kg_m2 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]\n"),
      "plant.J_Gm_m_kg_m2 (line 2): expected an array of 3 rows of 3 numbers, got 2 elements");
  EXPECT_CONTAINS(error_of("[sensors.encoders]\ncounts_per_rev = [1024, 1024]\n"),
                  "sensors.encoders.counts_per_rev (line 2): expected an array of 3 integers");
}

TEST(Config, MissingKeysOfATermAreRefused) {
  EXPECT_CONTAINS(error_of("[scenario.motion.structural]\nterms = [ { amplitude_deg = 1.0, "
                           "phase_rad = 0.0 } ]\n"),
                  "scenario.motion.structural.terms[0].omega_rad_s (line 2): missing key");
}

using testing::RangeCase;

TEST(Config, OutOfRangeValuesAreRefusedWithTheirKey) {
  const RangeCase cases[] = {
      {"[sensors.dtg]\nbias_instability_tau_s = -5.0", "sensors.dtg.bias_instability_tau_s",
       "must be > 0 (got -5.0)"},
      {"[sensors.ins]\nrate_bias_instability_tau_s = 0", "sensors.ins.rate_bias_instability_tau_s",
       "must be > 0"},
      {"[estimator]\nbias_instability_tau_s = [60.0, -1.0, 100.0]",
       "estimator.bias_instability_tau_s[1]", "must be > 0"},
      {"[scenario]\ninner_rate_hz = 0", "scenario.inner_rate_hz", "must be > 0"},
      {"[sensors.ins]\nrate_hz = -100.0", "sensors.ins.rate_hz", "must be > 0"},
      {"[scenario]\nestimator_rate_hz = 300.0", "scenario.estimator_rate_hz",
       "must be an integer multiple"},
      {"[scenario]\nestimator_rate_hz = 4000.0", "scenario.estimator_rate_hz",
       "must be an integer multiple"},
      {"[sensors.ins]\nrate_hz = 4000.0", "sensors.ins.rate_hz",
       "must not exceed scenario.inner_rate_hz"},
      {"[sensors.encoders]\nsigma_deg = [0.05, -0.1, 0.05]", "sensors.encoders.sigma_deg[1]",
       "must be >= 0"},
      {"[sensors.dtg]\narw_deg_sqrt_h = -0.15", "sensors.dtg.arw_deg_sqrt_h", "must be >= 0"},
      {"[plant]\nJ_Gm_m_kg_m2 = [[0.12, 0.01, 0.0], [0.0, 0.18, 0.0], [0.0, 0.0, 0.16]]",
       "plant.J_Gm_m_kg_m2", "must be symmetric"},
      {"[plant]\nJ_Ga_a_kg_m2 = [[0.25, 0.0, 0.0], [0.0, -0.2, 0.0], [0.0, 0.0, 0.3]]",
       "plant.J_Ga_a_kg_m2", "must be positive definite"},
      {"[plant]\nJ_Ga_a_kg_m2 = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
       "plant.J_Ga_a_kg_m2", "must be positive definite"},
      {"[plant]\nm_m_kg = 0.0", "plant.m_m_kg", "must be > 0"},
      {"[scenario]\nplant_substeps = 0", "scenario.plant_substeps", "must be in [1, 1000]"},
      {"[scenario]\nseed = -1", "scenario.seed", "must be in [0, "},
      {"[scenario]\nlatitude_deg = 95.0", "scenario.latitude_deg", "must be in [-90, 90]"},
      {"[controller]\nmax_elevation_deg = 90.0", "controller.max_elevation_deg",
       "must be in (0, 90)"},
      {"[controller]\nwn_hz = 1500.0", "controller.wn_hz", "below half of scenario.inner_rate_hz"},
      {"[sensors.encoders]\ncounts_per_rev = [1024, -1, 0]", "sensors.encoders.counts_per_rev[1]",
       "must be in [0, 4294967295]"},
      {"[scenario.motion.pitch]\noffset_deg = 88.0", "scenario.motion.pitch",
       "must stay below 90 deg"},
      {"[scenario.motion.roll]\nterms = [ { amplitude_deg = 1.0, omega_rad_s = -2.0, phase_rad = "
       "0.0 } ]",
       "scenario.motion.roll.terms[0].omega_rad_s", "must be >= 0"},
  };
  for (const RangeCase& c : cases) {
    const std::string e = error_of(c.doc);
    EXPECT_TRUE(reports(e, c.key, c.reason))
        << "expected " << c.key << ": " << c.reason << "\ngot: " << e;
  }
}

TEST(Config, NonFiniteNumbersAreRefusedExceptWhereInfinityIsMeaningful) {
  EXPECT_CONTAINS(error_of("[scenario]\nduration_s = inf\n"),
                  "scenario.duration_s: must be a finite number (got inf)");
  EXPECT_CONTAINS(error_of("[sensors.dtg]\narw_deg_sqrt_h = nan\n"),
                  "sensors.dtg.arw_deg_sqrt_h: must be a finite number (got nan)");
  EXPECT_CONTAINS(error_of("[plant]\nr_m_a_a_m = [0.0, -inf, 0.0]\n"),
                  "plant.r_m_a_a_m[1]: must be a finite number (got -inf)");
  EXPECT_CONTAINS(error_of("[estimator]\nbias_state_tau_s = [inf, nan, inf]\n"),
                  "estimator.bias_state_tau_s[1]: must be a finite number (got nan)");
  EXPECT_CONTAINS(error_of("[estimator]\nbias_state_tau_s = [inf, -inf, inf]\n"),
                  "estimator.bias_state_tau_s[1]: must be > 0");
  const auto ok = load_config_string("[estimator]\nbias_state_tau_s = [inf, inf, 100.0]\n");
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(ok->estimator.bias_state_tau_s.x(), std::numeric_limits<double>::infinity());
}

TEST(Config, SyntaxErrorsReportTheLine) {
  const std::string e = error_of("[scenario]\nduration_s = 10\nseed = = 2\n");
  EXPECT_CONTAINS(e, "TOML syntax error at line 3");
  const std::string dup = error_of("[scenario]\nseed = 1\nseed = 2\n");
  EXPECT_CONTAINS(dup, "line 3");
}

TEST(Config, EveryProblemOfADocumentIsReported) {
  const std::string e =
      error_of("[scenario]\nduration_s = -1.0\nfoo = 1\n[sensors.ins]\nrate_hz = 0\n");
  EXPECT_CONTAINS(e, "scenario.foo (line 3): unknown key");
  // Range checks run once the document's shape is right; the shape errors come first.
  const std::string r = error_of("[scenario]\nduration_s = -1.0\n[sensors.ins]\nrate_hz = 0\n");
  EXPECT_CONTAINS(r, "scenario.duration_s: must be > 0");
  EXPECT_CONTAINS(r, "sensors.ins.rate_hz: must be > 0");
}

TEST(Config, LoadsAFileAndNamesAMissingOne) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "gimbal_scenario_config_test.toml";
  {
    std::ofstream out(path);
    out << "[scenario]\nduration_s = 42.0\n";
  }
  const auto c = load_config_file(path);
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->scenario.duration_s, 42.0);
  std::filesystem::remove(path);
  const auto missing = load_config_file(path);
  ASSERT_FALSE(missing.has_value());
  EXPECT_CONTAINS(missing.error(), path.string());
  {
    std::ofstream out(path);
    out << "[scenario]\nduration_s = \n";
  }
  const auto bad = load_config_file(path);
  ASSERT_FALSE(bad.has_value());
  EXPECT_CONTAINS(bad.error(), path.string() + ": TOML syntax error at line 2");
  std::filesystem::remove(path);
}

TEST(Config, ValidationRefusesDerivedFieldsLeftStale) {
  SimConfig c = default_config();
  c.scenario.inner_rate_hz = 1000.0;
  const auto stale = validate_config(c);
  ASSERT_FALSE(stale.has_value());
  EXPECT_CONTAINS(stale.error(), "controller.rate_hz: differs from scenario.inner_rate_hz");
  apply_derived(c);
  EXPECT_TRUE(validate_config(c).has_value());
}

}  // namespace
}  // namespace gimbal::sim

namespace gimbal::sim {
namespace {

// [truth] own_plant: the simulated gimbal is [truth.plant] (scaled as [truth] says), so a
// change of [plant] (a gimbal-tune overlay's inertia) moves the firmware's model only.
TEST(Config, TruthOwnPlantKeepsTheSimulatedGimbalWhenThePlantChanges) {
  const char* base = "[truth]\nown_plant = true\ninertia_scale = 0.6\n";
  auto c = load_config_string(base);
  ASSERT_TRUE(c.has_value()) << c.error();
  auto tuned = load_config_string(
      "[plant]\nJ_Gm_m_kg_m2 = [[0.12, 0.004, 0.0], [0.004, 0.108, 0.002], [0.0, 0.002, 0.16]]\n",
      "overlay", *c);
  ASSERT_TRUE(tuned.has_value()) << tuned.error();
  EXPECT_EQ(tuned->plant.J_Gm_m_kg_m2(1, 1), 0.108);
  EXPECT_EQ(true_plant(*tuned).J_Gm_m_kg_m2, true_plant(*c).J_Gm_m_kg_m2);
  EXPECT_DOUBLE_EQ(true_plant(*c).J_Gm_m_kg_m2(1, 1), 0.6 * 0.18);
  // Without own_plant the truth follows [plant] (the relative [truth] of before).
  auto relative = load_config_string("[truth]\ninertia_scale = 0.6\n[plant]\nm_m_kg = 10.0\n");
  ASSERT_TRUE(relative.has_value()) << relative.error();
  EXPECT_DOUBLE_EQ(true_plant(*relative).m_m_kg, 6.0);
  auto bad = load_config_string(
      "[truth]\nown_plant = true\n[truth.plant]\n"
      "J_Gm_m_kg_m2 = [[0.12, 0.5, 0.0], [0.5, 0.18, 0.0], [0.0, 0.0, 0.16]]\n");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("truth.plant.J_Gm_m_kg_m2"), std::string::npos) << bad.error();
}

}  // namespace
}  // namespace gimbal::sim
