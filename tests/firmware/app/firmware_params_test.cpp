// The parameter service on the running firmware (docs/firmware/parameters.md): a live set is
// applied at the next inner tick and the loop runs on; a set that is not live waits for CAGE
// or SAFE; a restart key runs from the next start; a group is applied together; the config
// file's rules, and what the parts would refuse at start, refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../params/param_blob_builder.hpp"
#include "firmware_fixture.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/firmware/params/param_blob.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/firmware/store/param_store.hpp"
#include "gimbal/platform/sim/flash_slots.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using params::ParamError;
using testing::FirmwareOnBoard;

constexpr std::uint64_t kParamTicksPerS = 2000;

std::uint16_t id_of(std::string_view name) { return params::find(name).value(); }

void param_test_command_mode(FirmwareOnBoard& f, Mode m) {
  can::CmdMode cmd;
  cmd.mode_req = static_cast<std::uint32_t>(m);
  for (int i = 0; i < 4 && f.firmware->mode() != m; ++i) {
    f.send_from_host(cmd);
    f.run_ticks(kParamTicksPerS / 20);
  }
}

/// A set of id refused in STABILIZE as unsafe, then the firmware commanded to CAGE.
void expect_unsafe_then_cage(FirmwareOnBoard& f, std::uint16_t id, double value) {
  const auto refused = f.firmware->set_param(id, value, true);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error(), ParamError::kUnsafeMode);
  param_test_command_mode(f, Mode::kCage);
  ASSERT_EQ(f.firmware->mode(), Mode::kCage);
}

TEST(FirmwareParams, ALiveGainChangeInStabilizeTakesEffectAtTheNextTickAndTheLoopRunsOn) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(2 * kParamTicksPerS);
  ASSERT_TRUE(f.firmware->set_param(id_of("controller.wn_elevation_hz"), 60.0, true));
  // Staged, not yet running.
  EXPECT_EQ(f.firmware->params().get(id_of("controller.wn_elevation_hz")).value(), 60.0);
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 0.0);
  f.tick();
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 60.0);
  EXPECT_EQ(f.firmware->params().counters().applied, 1U);
  // The integrators are kept (rescaled, bumpless: StabilizerRetune in tests/control).
  f.run_ticks(5 * kParamTicksPerS);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_TRUE(f.firmware->aligned());
  EXPECT_EQ(f.firmware->counters().param_apply_failures, 0U);
}

TEST(FirmwareParams, AKeyThatIsNotLiveWaitsForCageOrSafe) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint16_t mass = id_of("plant.m_m_kg");
  const auto refused = f.firmware->set_param(mass, 15.0, true);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error(), ParamError::kUnsafeMode);
  EXPECT_EQ(f.firmware->params().counters().refused_unsafe_mode, 1U);
  EXPECT_EQ(f.firmware->params().get(mass).value(), 14.0);
  // The value it has is no change: accepted in STABILIZE (a whole dump loaded back).
  EXPECT_TRUE(f.firmware->set_param(mass, 14.0, true));
  EXPECT_EQ(f.firmware->params().counters().refused_unsafe_mode, 1U);
  f.tick();
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_EQ(f.firmware->params().counters().dropped_at_apply, 0U);

  param_test_command_mode(f, Mode::kCage);
  ASSERT_EQ(f.firmware->mode(), Mode::kCage);
  ASSERT_TRUE(f.firmware->set_param(mass, 15.0, true));
  f.tick();
  EXPECT_EQ(f.firmware->config().model.m_m_kg, 15.0);
  f.run_ticks(kParamTicksPerS);
  EXPECT_EQ(f.firmware->mode(), Mode::kCage);
  // Staged in CAGE, not applied: in STABILIZE the same value is a change, not "no change".
  ASSERT_TRUE(f.firmware->set_param(mass, 16.0, false));
  param_test_command_mode(f, Mode::kStabilize);
  ASSERT_EQ(f.firmware->mode(), Mode::kStabilize);
  const auto again = f.firmware->set_param(mass, 16.0, true);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error(), ParamError::kUnsafeMode);
}

TEST(FirmwareParams, AGroupIsAppliedTogetherAtItsCommit) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  ASSERT_TRUE(f.firmware->set_param(id_of("controller.wn_azimuth_hz"), 70.0, false));
  f.run_ticks(10);
  EXPECT_EQ(f.firmware->config().controller.wn_a_hz, 0.0);  // staged, no commit yet
  ASSERT_TRUE(f.firmware->set_param(id_of("controller.xi"), 0.8, true));
  f.tick();
  EXPECT_EQ(f.firmware->config().controller.wn_a_hz, 70.0);
  EXPECT_EQ(f.firmware->config().controller.xi, 0.8);
}

TEST(FirmwareParams, TheFilesRulesRefuseAndNothingChanges) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const FirmwareConfig before = f.firmware->config();
  struct Case {
    const char* name;
    double value;
    ParamError error;
  };
  for (const Case& c :
       {Case{"controller.wn_hz", 1500.0, ParamError::kRefused},  // above half the inner rate
        Case{"controller.wn_hz", 400.0, ParamError::kRefused},   // 2 pi wn T >= 1
        Case{"controller.xi", -1.0, ParamError::kOutOfRange},
        Case{"controller.xi", std::nan(""), ParamError::kOutOfRange},
        Case{"estimator.innovation_gate_nis", 1e9, ParamError::kOutOfRange}}) {
    const auto r = f.firmware->set_param(id_of(c.name), c.value, true);
    ASSERT_FALSE(r) << c.name << " = " << c.value;
    EXPECT_EQ(r.error(), c.error) << c.name << " = " << c.value;
  }
  EXPECT_EQ(f.firmware->set_param(params::param_count(), 1.0, true).error(),
            ParamError::kUnknownId);
  f.run_ticks(10);
  EXPECT_EQ(f.firmware->config().controller, before.controller);
  EXPECT_EQ(f.firmware->config().estimator, before.estimator);
  EXPECT_FALSE(f.firmware->params().pending());
  const ParamServiceCounters& n = f.firmware->params().counters();
  EXPECT_EQ(n.refused_by_rules, 2U);
  EXPECT_EQ(n.refused_out_of_range, 3U);
  EXPECT_EQ(n.refused_unknown_id, 1U);
  EXPECT_EQ(n.sets_accepted, 0U);
}

TEST(FirmwareParams, ALiveNoiseChangeKeepsTheEstimate) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(5 * kParamTicksPerS);
  const est::Vec3 bias = f.firmware->estimator().ekf().bias_rad_s();
  const std::uint64_t aligns = f.firmware->counters().aligns;
  ASSERT_TRUE(f.firmware->set_param(id_of("estimator.ins_euler_sigma_deg[2]"), 0.3, true));
  f.tick();
  EXPECT_NEAR(f.firmware->estimator().ekf().config().ins_euler_sigma_rad.z(),
              0.3 * est::units::kDeg, 1e-15);
  EXPECT_TRUE(f.firmware->aligned());
  EXPECT_NEAR((f.firmware->estimator().ekf().bias_rad_s() - bias).norm(), 0.0,
              1.0 * est::units::kDegPerHour);
  f.run_ticks(kParamTicksPerS);
  EXPECT_EQ(f.firmware->counters().aligns, aligns);
}

// The INS error model switched on the running firmware (docs/estimator.md, "A correlated
// INS"): the three INS-error states come from their prior, correlated with the attitude as at
// an alignment; the estimate and the alignment stay, and the updates reach the new states.
TEST(FirmwareParams, TheInsErrorModelSwitchesOnTheRunningEstimator) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(5 * kParamTicksPerS);
  const std::uint64_t aligns = f.firmware->counters().aligns;
  ASSERT_FALSE(f.firmware->estimator().ekf().ins_error_states());
  ASSERT_TRUE(f.firmware->set_param(id_of("estimator.ins_error_model"), 1.0, true));  // GM
  f.tick();
  const est::AttitudeBiasEkf& ekf = f.firmware->estimator().ekf();
  EXPECT_TRUE(ekf.ins_error_states());
  EXPECT_TRUE(ekf.ins_error_rad().isZero(0.0));
  EXPECT_FALSE((ekf.full_covariance().block<3, 3>(0, 6).isZero(0.0)));
  f.run_ticks(2 * kParamTicksPerS);
  EXPECT_TRUE(ekf.covariance_healthy());
  EXPECT_FALSE(ekf.ins_error_rad().isZero(0.0));
  EXPECT_TRUE(f.firmware->aligned());
  EXPECT_EQ(f.firmware->counters().aligns, aligns);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareParams, RevertReturnsToTheStartingConfig) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const FirmwareConfig start = f.firmware->config();
  ASSERT_TRUE(f.firmware->set_param(id_of("controller.tau_max_a_N_m"), 12.0, true));
  f.tick();
  ASSERT_EQ(f.firmware->config().controller.tau_max_a_N_m, 12.0);
  ASSERT_TRUE(f.firmware->revert_params());
  f.tick();
  EXPECT_EQ(f.firmware->config().controller, start.controller);
  EXPECT_EQ(f.firmware->params().default_value(id_of("controller.tau_max_a_N_m")).value(),
            start.controller.tau_max_a_N_m);
}

TEST(FirmwareParams, ARestartKeyIsTakenInAnyModeAndRunsFromTheNextStart) {
  sim::FlashSlots flash;
  const std::uint16_t telemetry = id_of("firmware.telemetry_hz");
  constexpr std::size_t kTelemetryTask = 2;  // inner, estimator, telemetry, health
  {
    FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
    ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
    ASSERT_STREQ(f.firmware->scheduler().task_name(kTelemetryTask), "telemetry");
    EXPECT_EQ(f.firmware->scheduler().task_divider(kTelemetryTask), 2000U / 50U);
    ASSERT_TRUE(f.firmware->set_param(telemetry, 25.0, true));  // in STABILIZE
    f.tick();
    // The config's value (get and a save show it); the scheduler keeps its grid.
    EXPECT_EQ(f.firmware->config().rates.telemetry_hz, 25U);
    EXPECT_EQ(f.firmware->params().get(telemetry).value(), 25.0);
    EXPECT_EQ(f.firmware->scheduler().task_divider(kTelemetryTask), 2000U / 50U);
    f.run_ticks(kParamTicksPerS);
    EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
    EXPECT_EQ(f.firmware->counters().param_apply_failures, 0U);
    ASSERT_TRUE(f.firmware->save_params().has_value());
  }
  FirmwareOnBoard g(sim::default_config(), nullptr, &flash);
  EXPECT_EQ(g.firmware->store_status(), StoreStatus::kLoaded);
  EXPECT_EQ(g.firmware->config().rates.telemetry_hz, 25U);
  EXPECT_EQ(g.firmware->scheduler().task_divider(kTelemetryTask), 2000U / 25U);
  EXPECT_TRUE(g.run_until(Mode::kStabilize, 400));
}

TEST(FirmwareParams, AHealthThresholdIsTakenWithItsDerivedCopyAndRunsFromTheNextStart) {
  // health.dtg_fatal_consecutive feeds the DTG driver's reset threshold (apply_derived): a set
  // and a saved set carry both, and the running driver keeps the one it started with.
  sim::FlashSlots flash;
  const std::uint16_t id = id_of("firmware.health.dtg_fatal_consecutive");
  {
    FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
    ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
    const auto r = f.firmware->set_param(id, 25.0, true);
    ASSERT_TRUE(r.has_value()) << static_cast<int>(r.error());
    f.tick();
    EXPECT_EQ(f.firmware->config().health.dtg_fatal_consecutive, 25U);
    EXPECT_EQ(f.firmware->config().dtg.max_consecutive_faults, 25U);
    ASSERT_TRUE(f.firmware->save_params().has_value());
  }
  FirmwareOnBoard g(sim::default_config(), nullptr, &flash);
  EXPECT_EQ(g.firmware->store_status(), StoreStatus::kLoaded);
  EXPECT_EQ(g.firmware->config().health.dtg_fatal_consecutive, 25U);
  EXPECT_EQ(g.firmware->config().dtg.max_consecutive_faults, 25U);
  EXPECT_TRUE(g.run_until(Mode::kStabilize, 400));
}

TEST(FirmwareParams, ATuningLimitWaitsForCageAndThenRuns) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint16_t torque = id_of("firmware.tune.max_torque_N_m");
  expect_unsafe_then_cage(f, torque, 4.5);
  ASSERT_TRUE(f.firmware->set_param(torque, 4.5, true));
  f.tick();
  EXPECT_EQ(f.firmware->config().tune.max_torque_N_m, 4.5);
  EXPECT_EQ(f.firmware->tuning().limits().max_torque_N_m, 4.5);
  EXPECT_EQ(f.firmware->counters().param_apply_failures, 0U);
}

TEST(FirmwareParams, AFirmwareKeyAPartWouldRefuseAtStartIsRefused) {
  // Each in its key's range, but the part that reads it at start() would refuse it: saved, it
  // would keep the next start from running.
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  param_test_command_mode(f, Mode::kCage);
  ASSERT_EQ(f.firmware->mode(), Mode::kCage);
  const FirmwareConfig before = f.firmware->config();
  for (const auto& [name, value] :
       {std::pair{"firmware.guidance.cage_gain_1_s", 50.0},  // x 0.1 s > 1
        std::pair{"firmware.tune.multisine_period_samples", 100.0},
        std::pair{"firmware.telemetry_hz", 3.0},               // does not divide 2 kHz
        std::pair{"firmware.fatal_tick_lateness_ms", 0.5}}) {  // below two periods
    const auto r = f.firmware->set_param(id_of(name), value, true);
    ASSERT_FALSE(r) << name;
    EXPECT_EQ(r.error(), ParamError::kRefused) << name;
  }
  f.tick();
  EXPECT_EQ(f.firmware->config().guidance.cage_gain_1_s, before.guidance.cage_gain_1_s);
  EXPECT_EQ(f.firmware->config().rates.telemetry_hz, before.rates.telemetry_hz);
  EXPECT_EQ(f.firmware->config().fatal_tick_lateness_ns, before.fatal_tick_lateness_ns);
}

/// A saved record by hand (another writer's).
void save_by_hand(hal::NvSlots& slots, const std::vector<std::pair<std::string_view, double>>& kv) {
  const std::vector<std::uint8_t> blob = params::testing::blob_of(kv);
  std::vector<std::uint8_t> scratch(slots.capacity());
  ASSERT_TRUE(ParamStore(slots).save(7, blob, scratch).has_value());
}

TEST(FirmwareParamStore, ASavedChangeRunsAtTheNextStartOverTheFilesConfig) {
  sim::FlashSlots flash;
  {
    FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
    EXPECT_EQ(f.firmware->store_status(), StoreStatus::kEmpty);
    ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
    ASSERT_TRUE(f.firmware->set_param(id_of("controller.wn_elevation_hz"), 60.0, true));
    f.tick();
    const auto seq = f.firmware->save_params();
    ASSERT_TRUE(seq.has_value());
  }
  FirmwareOnBoard g(sim::default_config(), nullptr, &flash);
  EXPECT_EQ(g.firmware->store_status(), StoreStatus::kLoaded);
  EXPECT_EQ(g.firmware->store_keys_loaded(), 1U);
  g.run_ticks(100);
  EXPECT_FALSE(g.host_rx.latest<can::TlmStatus>().value.param_store_fault);
  EXPECT_EQ(g.firmware->config().controller.wn_e_hz, 60.0);
  // The defaults stay the file's: revert goes back to them, a save holds only the difference.
  EXPECT_EQ(g.firmware->params().default_value(id_of("controller.wn_elevation_hz")).value(), 0.0);
  ASSERT_TRUE(g.run_until(Mode::kStabilize, 400));
}

TEST(FirmwareParamStore, ACorruptStoreRunsOnTheFilesConfigWithTheStatusSaid) {
  sim::FlashSlots flash;
  const std::array<std::uint8_t, 40> garbage{0x47, 0x4D, 0x42, 0x53, 1, 0, 9, 9};
  ASSERT_TRUE(static_cast<hal::NvSlots&>(flash).write(0, garbage).has_value());
  FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
  EXPECT_EQ(f.firmware->store_status(), StoreStatus::kCorrupt);
  f.run_ticks(100);
  EXPECT_TRUE(f.host_rx.latest<can::TlmStatus>().value.param_store_fault);
  EXPECT_EQ(f.firmware->config().controller, FirmwareOnBoard().firmware->config().controller);
  EXPECT_TRUE(f.run_until(Mode::kStabilize, 400));
}

TEST(FirmwareParamStore, ARecordThisFirmwareRefusesNamesTheKeyAndIsNotApplied) {
  struct Case {
    std::vector<std::pair<std::string_view, double>> kv;
    const char* key;
  };
  const double file_xi = FirmwareOnBoard().firmware->config().controller.xi;
  for (const Case& c : {Case{{{"controller.xi", 0.9}, {"controller.gone_hz", 3.0}},
                             "controller.gone_hz"},                        // another schema's key
                        Case{{{"controller.xi", -0.5}}, "controller.xi"},  // out of range
                        Case{{{"controller.wn_hz", 1500.0}}, "controller.wn_hz"}}) {  // rules
    sim::FlashSlots flash;
    save_by_hand(flash, c.kv);
    FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
    EXPECT_EQ(f.firmware->store_status(), StoreStatus::kRefused) << c.key;
    EXPECT_EQ(f.firmware->store_key(), c.key);
    EXPECT_EQ(f.firmware->config().controller.xi, file_xi) << c.key;
    EXPECT_TRUE(f.run_until(Mode::kStabilize, 400)) << c.key;
  }
}

}  // namespace
}  // namespace gimbal::fw
