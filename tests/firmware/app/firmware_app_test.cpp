// The firmware application on a simulated board: start-up checks, the mode path, commands
// (good and bad), health reactions, CAN floods and the telemetry it sends.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware_fixture.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/estimator/ekf_config.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using testing::FirmwareOnBoard;

constexpr std::uint64_t kTicksPerS = 2000;

// ---- start-up ---------------------------------------------------------------------------

struct Refusal {
  const char* name;
  void (*edit)(FirmwareConfig&);
  const char* field;
};

TEST(FirmwareStart, RefusesImpossibleRatesNamingTheField) {
  const Refusal cases[] = {
      {"estimator not dividing inner", [](FirmwareConfig& c) { c.rates.estimator_hz = 300; },
       "rates.estimator_hz"},
      {"telemetry zero", [](FirmwareConfig& c) { c.rates.telemetry_hz = 0; }, "rates.telemetry_hz"},
      {"health above inner", [](FirmwareConfig& c) { c.rates.health_hz = 4000; },
       "rates.health_hz"},
      {"inner not a whole ns period", [](FirmwareConfig& c) { c.rates.inner_hz = 3000; },
       "rates.inner_hz"},
      {"DTG rate not dividing the inner rate",
       [](FirmwareConfig& c) {
         c.rates.inner_hz = 2500;
         c.rates.estimator_hz = 250;
         c.rates.telemetry_hz = 50;
       },
       "dtg.odr"},
      {"DTG filter wider than ODR / 4",
       [](FirmwareConfig& c) {
         c.rates.inner_hz = 1000;
         c.dtg.odr = drivers::dtg::Odr::k1000Hz;
         c.dtg.filter = drivers::dtg::Filter::k500Hz;
       },
       "dtg.filter"},
      {"CAN budget zero", [](FirmwareConfig& c) { c.can_rx_budget_per_tick = 0; },
       "can_rx_budget_per_tick"},
      {"stall acceleration NaN",
       [](FirmwareConfig& c) { c.missed_tick_accel_rad_s2 = std::nan(""); },
       "missed_tick_accel_rad_s2"},
      {"stall time constant zero",
       [](FirmwareConfig& c) { c.missed_tick_accel_time_constant_s = 0.0; },
       "missed_tick_accel_time_constant_s"},
      {"stall time constant infinite",
       [](FirmwareConfig& c) {
         c.missed_tick_accel_time_constant_s = std::numeric_limits<double>::infinity();
       },
       "missed_tick_accel_time_constant_s"},
  };
  for (const Refusal& r : cases) {
    FirmwareConfig c;
    r.edit(c);
    apply_derived(c);
    auto ok = validate(c, 1);
    ASSERT_FALSE(ok.has_value()) << r.name;
    EXPECT_STREQ(ok.error().field, r.field) << r.name << ": " << ok.error().message;
  }
}

TEST(FirmwareStart, RefusesAnInnerRateAboveWhatTheClockKeeps) {
  FirmwareConfig c;
  c.rates.inner_hz = 8000;
  apply_derived(c);
  c.dtg.odr = drivers::dtg::Odr::k4000Hz;
  EXPECT_TRUE(validate(c, 100'000).has_value());  // 125 us period against a 100 us clock
  auto ok = validate(c, 200'000);
  ASSERT_FALSE(ok.has_value());
  EXPECT_STREQ(ok.error().field, "rates.inner_hz");
}

TEST(FirmwareStart, AcceptsTheDefaultsAndAnEightKilohertzInnerLoop) {
  FirmwareConfig c;
  apply_derived(c);
  EXPECT_TRUE(validate(c, 1).has_value());
  c.rates.inner_hz = 8000;
  c.dtg.odr = drivers::dtg::Odr::k4000Hz;  // read every second tick
  apply_derived(c);
  EXPECT_TRUE(validate(c, 1).has_value());
  EXPECT_EQ(dtg_poll_divider(c), 2U);
}

// ---- modes ------------------------------------------------------------------------------

TEST(FirmwareModes, BootsAlignsAndStabilizesWithinTensOfMilliseconds) {
  FirmwareOnBoard f;
  EXPECT_EQ(f.firmware->mode(), Mode::kBoot);
  EXPECT_FALSE(f.board->torque().enabled());
  ASSERT_TRUE(f.run_until(Mode::kAlign, 200));
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 200));
  EXPECT_TRUE(f.firmware->aligned());
  f.run_ticks(10);
  EXPECT_TRUE(f.board->torque().enabled());
  // Telemetry says so.
  f.run_ticks(kTicksPerS / 10);
  const auto& st = f.host_rx.latest<can::TlmStatus>();
  ASSERT_TRUE(st.valid);
  EXPECT_EQ(st.value.mode, static_cast<std::uint32_t>(Mode::kStabilize));
  EXPECT_TRUE(st.value.aligned);
  EXPECT_FALSE(st.value.health.ins_silent);
}

TEST(FirmwareModes, SlewCommandIsFollowedAndStillStabilized) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  can::CmdMode cmd;
  cmd.mode_req = static_cast<std::uint32_t>(Mode::kSlew);
  cmd.slew_r_rad_s = 0.1;
  for (int i = 0; i < 20; ++i) {  // 1 s of commands at 20 Hz
    f.send_from_host(cmd);
    f.run_ticks(kTicksPerS / 20);
  }
  EXPECT_EQ(f.firmware->mode(), Mode::kSlew);
  // The command's LSB is 0.0078125 deg/s.
  EXPECT_NEAR(f.firmware->inner().setpoint.r_md_rad_s, 0.1, 0.5 * 0.0078125 * est::units::kDeg);
  EXPECT_EQ(f.firmware->last_command_result(), can::CmdResult::kAccepted);
}

TEST(FirmwareModes, BiasResetCommandForgetsTheBiasOnItsRisingEdge) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(10 * kTicksPerS);
  ASSERT_GT(f.firmware->estimator().ekf().bias_rad_s().tail<2>().norm(),
            50.0 * est::units::kDegPerHour);
  can::CmdMode cmd;
  cmd.bias_reset = true;
  f.send_from_host(cmd);
  f.run_ticks(3);
  EXPECT_EQ(f.firmware->counters().bias_resets, 1U);
  EXPECT_LT(f.firmware->estimator().ekf().bias_rad_s().tail<2>().norm(),
            10.0 * est::units::kDegPerHour);  // forgotten, then a few fusions of relearning
  f.send_from_host(cmd);                      // the level held: no second reset
  f.run_ticks(3);
  EXPECT_EQ(f.firmware->counters().bias_resets, 1U);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

// ---- bad commands -----------------------------------------------------------------------

TEST(FirmwareCommands, BadCrcIsRejectedCountedAnsweredAndNotActedOn) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  can::CmdMode cmd;
  cmd.mode_req = static_cast<std::uint32_t>(Mode::kSlew);
  can::RawFrame raw = f.host_tx.encode_next(cmd);
  raw.data[0] ^= 0x5A;  // the CRC byte
  ASSERT_TRUE(f.board->host_can().send(can::to_hal(raw)).has_value());
  const std::uint64_t rejected0 = f.firmware->counters().commands_rejected;
  f.run_ticks(kTicksPerS / 10);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_EQ(f.firmware->counters().commands_rejected, rejected0 + 1);
  EXPECT_EQ(f.firmware->last_command_result(), can::CmdResult::kRejectedE2e);
  const auto& st = f.host_rx.latest<can::TlmStatus>();
  ASSERT_TRUE(st.valid);
  EXPECT_EQ(st.value.last_cmd_result, static_cast<std::uint32_t>(can::CmdResult::kRejectedE2e));
  EXPECT_EQ(st.value.cmd_reject_count, 1U);
}

TEST(FirmwareCommands, UnknownModeIsRejectedAsOutOfRange) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  can::CmdMode cmd;
  can::RawFrame raw = f.host_tx.encode_next(cmd);
  // ModeReq is bits 12..15 (byte 1 high nibble): 7 is no mode. Protect it again so that only
  // the range check can refuse it.
  raw.data[1] = static_cast<std::uint8_t>((raw.data[1] & 0x0F) | (7U << 4));
  can::e2e_p11_protect(can::CmdMode::kId, can::e2e_p11_counter(raw.data), raw.data);
  ASSERT_TRUE(f.board->host_can().send(can::to_hal(raw)).has_value());
  f.run_ticks(kTicksPerS / 10);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_EQ(f.firmware->last_command_result(), can::CmdResult::kRejectedRange);
}

TEST(FirmwareCommands, SlewBeforeAlignmentIsRefusedAsATransition) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kAlign, 200));
  can::CmdMode cmd;
  cmd.mode_req = static_cast<std::uint32_t>(Mode::kSlew);
  f.send_from_host(cmd);
  f.run_ticks(2);
  EXPECT_NE(f.firmware->mode(), Mode::kSlew);
  EXPECT_EQ(f.firmware->last_command_result(), can::CmdResult::kRejectedTransition);
}

// ---- health reactions -------------------------------------------------------------------

TEST(FirmwareHealth, StuckDtgGoesToSafeWithTheTorquesOff) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(100);
  f.board->dtg_spi().set_stuck(true);
  ASSERT_TRUE(f.run_until(Mode::kSafe, 200));
  f.run_ticks(2);
  EXPECT_FALSE(f.board->torque().enabled());
  EXPECT_TRUE(f.firmware->health().flags().dtg_fault);
  EXPECT_GE(f.firmware->health().counters().dtg_fatal_events, 1U);
}

TEST(FirmwareHealth, InsSilenceCoastsWithBiasesFrozenAndResumesWithoutAJump) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(20 * kTicksPerS);  // the biases converge
  const est::Vec3 b_before = f.firmware->estimator().ekf().bias_rad_s();
  const std::uint64_t fused_before = f.firmware->estimator().counters().fused;
  f.board->set_ins_silent(true);
  f.run_ticks(10 * kTicksPerS);
  EXPECT_TRUE(f.firmware->health().flags().ins_silent);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);  // stabilization goes on
  EXPECT_TRUE(f.board->torque().enabled());
  EXPECT_EQ(f.firmware->estimator().counters().fused, fused_before);
  EXPECT_EQ(f.firmware->estimator().ekf().bias_rad_s(), b_before);  // frozen
  const auto& st = f.host_rx.latest<can::TlmStatus>();
  EXPECT_TRUE(st.value.health.ins_silent);

  f.board->set_ins_silent(false);
  // The first fusion after the gap re-anchors the attitude only: the bias does not move.
  for (int i = 0; i < 200 && f.firmware->estimator().counters().fused == fused_before; ++i) {
    f.tick();
  }
  ASSERT_EQ(f.firmware->estimator().counters().fused, fused_before + 1);
  EXPECT_EQ(f.firmware->estimator().ekf().bias_rad_s(), b_before);
  EXPECT_EQ(f.firmware->estimator().counters().gated, 0U);
  // Then bias estimation resumes: it moves by less than twice the sigma it reports on return
  // (the in-run bias may really have drifted during the silence), never by a step.
  const est::Vec3 sigma_return = f.firmware->estimator().ekf().bias_sigma_rad_s();
  f.run_ticks(2 * kTicksPerS);
  const est::Vec3 moved = f.firmware->estimator().ekf().bias_rad_s() - b_before;
  EXPECT_LT(std::abs(moved.y()), 2.0 * sigma_return.y());
  EXPECT_LT(std::abs(moved.z()), 2.0 * sigma_return.z());
  EXPECT_FALSE(f.firmware->health().flags().ins_silent);
  EXPECT_EQ(f.firmware->counters().aligns, 1U);  // no re-alignment
}

TEST(FirmwareHealth, CanBusOffIsFlaggedAndRecovered) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.board->gimbal_can().force_bus_off();
  f.run_ticks(kTicksPerS / 2);
  EXPECT_GE(f.firmware->health().counters().bus_off_events, 1U);
  EXPECT_GE(f.firmware->counters().can_recoveries, 1U);
  EXPECT_EQ(f.board->gimbal_can().state(), hal::BusState::kErrorActive);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareCan, InsRatesTwoReadATickAfterItsSampleStillReachesTheFirmware) {
  // A budget of 3 frames per tick reads INS_Attitude1, INS_Attitude2 and INS_Rates1 in one tick
  // and INS_Rates2 in the next, as a real bus often delivers them (about 260 us per frame).
  FirmwareOnBoard f(sim::default_config(), [](FirmwareConfig& c) { c.can_rx_budget_per_tick = 3; });
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  int checked = 0;
  for (int i = 0; i < 200; ++i) {  // 100 ms: 20 INS samples
    f.tick();
    const can::InsSample& s = f.firmware->latest_ins();
    const auto& r2 = f.firmware->receiver().latest<can::InsRates2>();
    if (r2.valid && r2.validity_time_us == s.validity_time_us) {
      ++checked;
      ASSERT_TRUE(s.r_valid) << "tick " << i;
      EXPECT_EQ(s.r_rad_s, r2.value.r_rad_s);
    }
  }
  EXPECT_GT(checked, 100);  // about 9 of every 10 ticks
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareCan, AFloodIsReadWithinTheBudgetAndTheLoopKeepsItsTicks) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint64_t inner0 = f.firmware->counters().inner_runs;
  can::CmdCage junk;
  for (int burst = 0; burst < 50; ++burst) {
    // Fill the gimbal's receive queue with command frames with bad CRCs.
    for (int i = 0; i < 128; ++i) {
      can::RawFrame raw = f.host_tx.encode_next(junk);
      raw.data[0] ^= 0xFF;
      (void)f.board->host_can().send(can::to_hal(raw));
    }
    const std::uint64_t read0 = f.firmware->counters().can_frames_read;
    f.tick();
    EXPECT_LE(f.firmware->counters().can_frames_read - read0,
              f.firmware->config().can_rx_budget_per_tick);
  }
  EXPECT_EQ(f.firmware->counters().inner_runs - inner0, 50U);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
  EXPECT_GT(f.firmware->counters().can_budget_exhausted, 0U);
}

// ---- telemetry --------------------------------------------------------------------------

TEST(FirmwareTelemetry, ReportsTheEstimateAndTheEstimatorInputs) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(5 * kTicksPerS);
  const auto& bias = f.host_rx.latest<can::TlmBias>();
  const auto& bias_std = f.host_rx.latest<can::TlmBiasStd>();
  const auto& timing = f.host_rx.latest<can::TlmTiming>();
  const auto& est_time = f.host_rx.latest<can::EstTime>();
  ASSERT_TRUE(bias.valid && bias_std.valid && timing.valid && est_time.valid);
  const est::Vec3 b = f.firmware->estimator().ekf().bias_rad_s();
  const double lsb = 0.02 * est::units::kDegPerHour;
  EXPECT_NEAR(bias.value.by_rad_s, b.y(), lsb);
  EXPECT_NEAR(bias.value.bz_rad_s, b.z(), lsb);
  EXPECT_GT(bias_std.value.by_std_rad_s, 0.0);
  EXPECT_EQ(est_time.value.step_dt_us, 5000U);
  // Rates: 50 Hz telemetry and 200 Hz estimator inputs over 5 s.
  EXPECT_NEAR(static_cast<double>(bias.updates), 5.0 * 50.0, 5.0);
  EXPECT_NEAR(static_cast<double>(f.host_rx.latest<can::EstDtg>().updates), 5.0 * 200.0, 10.0);
}

}  // namespace
}  // namespace gimbal::fw
