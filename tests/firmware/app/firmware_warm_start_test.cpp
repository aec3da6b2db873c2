// The bias warm start through the whole firmware on the simulated board (docs/firmware/app.md,
// "Warm start"; docs/firmware/store.md, "The bias store"): a converged run saves its bias
// estimate, the next start begins from it; without a wall clock, with a corrupt store, or with a
// record of another version it starts cold and says why; with a platform writer no task writes
// the medium.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "firmware_fixture.hpp"
#include "gimbal/drivers/can/param_messages.hpp"
#include "gimbal/firmware/estimation/bias_record.hpp"
#include "gimbal/firmware/store/param_store.hpp"
#include "gimbal/platform/sim/flash_slots.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using est::units::kDegPerHour;
using testing::FirmwareOnBoard;

constexpr std::uint64_t kWarmTicksPerS = 2000;

/// The time of day a test sets (hal::WallClock).
class TestWallClock final : public hal::WallClock {
 public:
  double now_s = 1.8e9;
  bool set = true;

 private:
  gimbal::Result<double, hal::Error> DoUnixTimeS() override {
    if (!set) {
      return std::unexpected(hal::Error::kUnavailable);
    }
    return now_s;
  }
};

/// A DTG whose fixed bias dominates (in-run instability 3 deg/h, the filter told so).
sim::SimConfig warm_stable_dtg() {
  sim::SimConfig c = sim::default_config();
  c.sensors.dtg.bias_instability_rad_s = 3.0 * kDegPerHour;
  c.estimator.bias_instability_rad_s = est::Vec3(1.0, 3.0, 3.0) * kDegPerHour;
  return c;
}

/// Ticks until the firmware wrote a bias record (at most `seconds`); true when it did.
bool run_until_bias_saved(FirmwareOnBoard& f, double seconds) {
  const auto ticks = static_cast<std::uint64_t>(seconds * kWarmTicksPerS);
  for (std::uint64_t i = 0; i < ticks && f.firmware->warm_start().saves == 0; ++i) {
    f.tick();
  }
  return f.firmware->warm_start().saves > 0;
}

bool run_until_warm_aligned(FirmwareOnBoard& f) {
  for (std::uint64_t i = 0; i < 5 * kWarmTicksPerS && !f.firmware->aligned(); ++i) {
    f.tick();
  }
  return f.firmware->aligned();
}

TEST(FirmwareWarmStart, AConvergedRunSavesItsBiasAndTheNextStartBeginsFromIt) {
  sim::FlashSlots bias_store;
  TestWallClock wall;
  est::SavedBias saved;
  {
    FirmwareOnBoard f(warm_stable_dtg(), nullptr, nullptr,
                      {.bias_store = &bias_store, .wall_clock = &wall});
    EXPECT_EQ(f.firmware->bias_store_status(), StoreStatus::kEmpty);
    ASSERT_TRUE(run_until_bias_saved(f, 30.0));
    // What was saved: the filter's own estimate, below the policy's sigma, at the wall time.
    std::array<std::uint8_t, Firmware::kStoreSlotBytes> scratch{};
    std::array<std::uint8_t, kBiasRecordBytes> payload{};
    ParamStore store(bias_store);
    const auto loaded = store.load(scratch, payload);
    ASSERT_TRUE(loaded.has_value() && loaded->loaded);
    EXPECT_EQ(loaded->schema_version, kBiasRecordVersion);
    const auto record = decode_bias_record(
        loaded->schema_version, std::span<const std::uint8_t>(payload).first(loaded->length));
    ASSERT_TRUE(record.has_value());
    saved = record->saved;
    EXPECT_EQ(saved.time_s, wall.now_s);
    EXPECT_LT(saved.sigma_rad_s.y(), f.firmware->config().warm_start.converged_sigma_rad_s);
    EXPECT_LT(saved.sigma_rad_s.z(), f.firmware->config().warm_start.converged_sigma_rad_s);
    std::printf("saved after %.2f s: bias y %.1f z %.1f, sigma y %.1f z %.1f deg/h, %.1f degC\n",
                static_cast<double>(f.firmware->counters().inner_runs) / kWarmTicksPerS,
                saved.bias_rad_s.y() / kDegPerHour, saved.bias_rad_s.z() / kDegPerHour,
                saved.sigma_rad_s.y() / kDegPerHour, saved.sigma_rad_s.z() / kDegPerHour,
                saved.temperature_c);
  }
  wall.now_s += 600.0;  // ten minutes off
  FirmwareOnBoard f(warm_stable_dtg(), nullptr, nullptr,
                    {.bias_store = &bias_store, .wall_clock = &wall});
  EXPECT_EQ(f.firmware->bias_store_status(), StoreStatus::kLoaded);
  ASSERT_TRUE(run_until_warm_aligned(f));
  EXPECT_TRUE(f.firmware->warm_start().prior_used);
  EXPECT_EQ(f.firmware->warm_start().warm_axes, 2U);
  EXPECT_EQ(f.firmware->estimator().counters().warm_priors, 1U);
  // At the alignment the filter holds the saved bias with the aged prior's sigma.
  const est::BiasPrior prior =
      est::warm_start_prior(saved, wall.now_s, saved.temperature_c, f.firmware->config().estimator);
  const est::AttitudeBiasEkf& ekf = f.firmware->estimator().ekf();
  EXPECT_NEAR(ekf.bias_rad_s().y(), saved.bias_rad_s.y(), 0.5 * kDegPerHour);
  EXPECT_NEAR(ekf.bias_rad_s().z(), saved.bias_rad_s.z(), 0.5 * kDegPerHour);
  EXPECT_NEAR(ekf.bias_sigma_rad_s().y(), prior.sigma_rad_s.y(), 0.2 * kDegPerHour);
  EXPECT_EQ(ekf.bias_sigma_rad_s().x(), f.firmware->config().estimator.bias_prior_rad_s.x());
}

TEST(FirmwareWarmStart, WithoutAWallClockTimeItStartsColdAndSavesNothing) {
  sim::FlashSlots bias_store;
  TestWallClock wall;
  {
    FirmwareOnBoard f(warm_stable_dtg(), nullptr, nullptr,
                      {.bias_store = &bias_store, .wall_clock = &wall});
    ASSERT_TRUE(run_until_bias_saved(f, 30.0));
  }
  wall.set = false;  // the RTC lost its battery
  FirmwareOnBoard f(warm_stable_dtg(), nullptr, nullptr,
                    {.bias_store = &bias_store, .wall_clock = &wall});
  EXPECT_EQ(f.firmware->bias_store_status(), StoreStatus::kLoaded);
  ASSERT_TRUE(run_until_warm_aligned(f));
  EXPECT_FALSE(f.firmware->warm_start().prior_used);
  EXPECT_TRUE(f.firmware->warm_start().no_time);
  EXPECT_EQ(f.firmware->estimator().ekf().bias_sigma_rad_s(),
            f.firmware->config().estimator.bias_prior_rad_s);
  EXPECT_FALSE(run_until_bias_saved(f, 20.0));
  EXPECT_EQ(f.firmware->save_bias().error(), SaveError::kNoTime);
}

TEST(FirmwareWarmStart, ACorruptOrForeignRecordStartsColdWithTheStatusSaidAndIsReplaced) {
  TestWallClock wall;
  // A slot of bytes that are no record.
  sim::FlashSlots corrupt;
  const std::array<std::uint8_t, 40> junk{0x47, 0x4D, 0x42, 0x53, 1, 0, 1, 0, 9, 9};
  ASSERT_TRUE(corrupt.write(0, junk).has_value());
  // A whole record of another version, and one whose bias is NaN.
  sim::FlashSlots foreign;
  sim::FlashSlots nan_record;
  std::array<std::uint8_t, Firmware::kStoreSlotBytes> scratch{};
  est::SavedBias nan_bias;
  nan_bias.sigma_rad_s = est::Vec3::Constant(1e-5);
  nan_bias.bias_rad_s.y() = std::nan("");
  {
    ParamStore store(foreign);
    ASSERT_TRUE(store.save(kBiasRecordVersion + 1, encode_bias_record({}), scratch).has_value());
    ParamStore nan_store(nan_record);
    ASSERT_TRUE(
        nan_store.save(kBiasRecordVersion, encode_bias_record({.saved = nan_bias}), scratch));
  }
  struct Case {
    sim::FlashSlots* slots;
    StoreStatus status;
  };
  for (const Case& c :
       {Case{&corrupt, StoreStatus::kCorrupt}, Case{&foreign, StoreStatus::kRefused},
        Case{&nan_record, StoreStatus::kRefused}}) {
    FirmwareOnBoard f(warm_stable_dtg(), nullptr, nullptr,
                      {.bias_store = c.slots, .wall_clock = &wall});
    EXPECT_EQ(f.firmware->bias_store_status(), c.status);
    ASSERT_TRUE(run_until_warm_aligned(f));
    EXPECT_FALSE(f.firmware->warm_start().prior_used);
    // Converged, it saves a good record over it.
    ASSERT_TRUE(run_until_bias_saved(f, 30.0));
    std::array<std::uint8_t, kBiasRecordBytes> payload{};
    ParamStore store(*c.slots);
    const auto loaded = store.load(scratch, payload);
    ASSERT_TRUE(loaded.has_value() && loaded->loaded);
    EXPECT_TRUE(decode_bias_record(loaded->schema_version,
                                   std::span<const std::uint8_t>(payload).first(loaded->length))
                    .has_value());
  }
}

TEST(FirmwareWarmStart, WithAPlatformWriterNoTaskWritesAndASaveWaitsForTheWriter) {
  sim::FlashSlots params;
  sim::FlashSlots bias_store;
  TestWallClock wall;
  FirmwareOnBoard f(warm_stable_dtg(), nullptr, &params,
                    {.bias_store = &bias_store, .wall_clock = &wall, .store_writer = true});
  // Converged, the periodic save is asked for; nothing is written until the writer runs.
  for (std::uint64_t i = 0; i < 30 * kWarmTicksPerS && f.firmware->warm_start().saves == 0; ++i) {
    f.tick();
    if (i % 200 == 0 && i > 0 && f.firmware->aligned() &&
        f.firmware->estimator().ekf().bias_sigma_rad_s().z() <
            0.5 * f.firmware->config().warm_start.converged_sigma_rad_s) {
      break;  // well converged: the health task has asked by now
    }
  }
  EXPECT_EQ(f.firmware->warm_start().saves, 0U);
  std::array<std::uint8_t, Firmware::kStoreSlotBytes> scratch{};
  std::array<std::uint8_t, kBiasRecordBytes> payload{};
  {
    ParamStore store(bias_store);
    const auto loaded = store.load(scratch, payload);
    ASSERT_TRUE(loaded.has_value());
    EXPECT_FALSE(loaded->loaded);
  }
  f.firmware->service_store();
  f.run_ticks(kWarmTicksPerS / 5);  // the health task takes the result
  EXPECT_EQ(f.firmware->warm_start().saves, 1U);
  // A Save on CAN: not answered until the writer has written it.
  f.param_responses.clear();
  f.send_from_host(can::param_request(can::ParamOp::kSave));
  f.run_ticks(kWarmTicksPerS / 2);
  EXPECT_TRUE(f.param_responses.empty());
  f.firmware->service_store();
  f.run_ticks(kWarmTicksPerS / 5);
  ASSERT_EQ(f.param_responses.size(), 1U);
  EXPECT_EQ(f.param_responses.front().op, static_cast<std::uint32_t>(can::ParamOp::kSave));
  EXPECT_EQ(f.param_responses.front().status, 0U);
  EXPECT_EQ(f.firmware->warm_start().saves, 2U);  // a Save writes the bias record too
}

}  // namespace
}  // namespace gimbal::fw
