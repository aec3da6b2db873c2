// The DTG temperature model through the firmware (issue 16, deliverable 5; docs/estimator.md,
// "Temperature"): a DTG whose bias moves 100 deg/h with its warm-up over 10 minutes (20 to 46
// degC, time constant 200 s, +4 deg/h/K on y and -4 on z; in-run instability 3 deg/h), run after
// run from power-on with one bias store; the firmware's filter is tuned to the DTG's in-run
// instability (3 deg/h, its data sheet's, which leaves the temperature out). A campaign with the
// model against one without, run for run: the sight line's drift and the bias error, and how
// many runs the model needs.
//
// Under GIMBAL_TEST_REDUCED (sanitizers, qemu) the warm-up is five times faster (2 minutes, the
// same 100 deg/h) and each campaign two runs (one to learn, one to apply); else three.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <future>
#include <vector>

#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/platform/sim/flash_slots.hpp"
#include "lockstep_test_support.hpp"

namespace gimbal::sim::lockstep {
namespace {

using est::units::kDegPerHour;
using test::reduced;

constexpr double kSlopeY_deg_h_per_k = 4.0;
constexpr double kSlopeZ_deg_h_per_k = -4.0;

double warmup_s() { return reduced() ? 120.0 : 600.0; }

sim::SimConfig warming_dtg(std::uint64_t seed) {
  sim::SimConfig c = test::paper(seed, warmup_s());
  sim::DtgConfig& d = c.sensors.dtg;
  d.bias_instability_rad_s = 3.0 * kDegPerHour;
  d.bias_temperature_rad_s_per_k =
      Eigen::Vector2d(kSlopeY_deg_h_per_k, kSlopeZ_deg_h_per_k) * kDegPerHour;
  d.temperature_start_c = 20.0;
  d.temperature_end_c = 46.0;
  d.warmup_tau_s = warmup_s() / 3.0;
  c.estimator.bias_instability_rad_s = est::Vec3(1.0, 3.0, 3.0) * kDegPerHour;
  return c;
}

/// The time of day, an hour on between runs (the DTG has cooled down again).
class CampaignClock final : public hal::WallClock {
 public:
  double now_s = 1.8e9;

 private:
  gimbal::Result<double, hal::Error> DoUnixTimeS() override { return now_s; }
};

struct RunFigures {
  double drift_deg = 0.0;             ///< the sight line's total drift at the run's end
  double bias_error_rms_deg_h = 0.0;  ///< both DTG axes, from 30 s on
  bool model_active = false;
  double slope_y_deg_h_per_k = 0.0;  ///< the fit the run applied
  double slope_z_deg_h_per_k = 0.0;
};

std::vector<RunFigures> campaign(bool compensate, int runs) {
  sim::FlashSlots bias_store;
  CampaignClock wall;
  std::vector<RunFigures> out;
  for (int run = 0; run < runs; ++run) {
    sim::closed_loop::RunOptions o;
    o.record_series = true;
    FirmwareSetup setup{
        .bias_store = &bias_store,
        .wall_clock = &wall,
        .edit = [compensate](fw::FirmwareConfig& f) { f.temperature.compensate = compensate; },
        .save_bias_at_end = true};
    auto r = run_closed_loop_through_firmware(warming_dtg(10 + static_cast<std::uint64_t>(run)), o,
                                              {}, {}, {}, {}, setup);
    EXPECT_TRUE(r.has_value()) << (r ? "" : r.error());
    if (!r) {
      return out;
    }
    RunFigures f;
    f.drift_deg = r->run.summary.los_drift_total_deg;
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& rec : r->run.series) {
      if (rec.t_s >= 30.0) {
        const double ey = rec.bias_est_y_deg_h - rec.bias_true_y_deg_h;
        const double ez = rec.bias_est_z_deg_h - rec.bias_true_z_deg_h;
        sum += ey * ey + ez * ez;
        n += 2;
      }
    }
    f.bias_error_rms_deg_h = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    f.model_active = r->temperature_fit.active;
    f.slope_y_deg_h_per_k = r->temperature_fit.slope_rad_s_per_k.x() / kDegPerHour;
    f.slope_z_deg_h_per_k = r->temperature_fit.slope_rad_s_per_k.y() / kDegPerHour;
    out.push_back(f);
    wall.now_s += 3600.0;
  }
  return out;
}

TEST(TemperatureCompensation, HalvesTheWarmUpsDriftAndBiasErrorAfterOneRunToLearn) {
  const int runs = reduced() ? 2 : 3;
  auto with_job = std::async(std::launch::async, [runs] { return campaign(true, runs); });
  const std::vector<RunFigures> without = campaign(false, runs);
  const std::vector<RunFigures> with = with_job.get();
  ASSERT_EQ(with.size(), static_cast<std::size_t>(runs));
  ASSERT_EQ(without.size(), static_cast<std::size_t>(runs));
  std::printf("warm-up over %.0f s: 20 to 46 degC, bias +%.0f / %.0f deg/h per K\n", warmup_s(),
              kSlopeY_deg_h_per_k, kSlopeZ_deg_h_per_k);
  for (int i = 0; i < runs; ++i) {
    const RunFigures& w = with[static_cast<std::size_t>(i)];
    const RunFigures& o = without[static_cast<std::size_t>(i)];
    std::printf(
        "run %d: drift without %.4f deg, with %.4f deg; bias error RMS without %.2f, with %.2f "
        "deg/h; model %s (slope y %.2f z %.2f deg/h/K)\n",
        i + 1, o.drift_deg, w.drift_deg, o.bias_error_rms_deg_h, w.bias_error_rms_deg_h,
        w.model_active ? "applied" : "not yet", w.slope_y_deg_h_per_k, w.slope_z_deg_h_per_k);
  }
  // Run 1 learns (nothing to apply); from run 2 on the model is applied, within 10 % of the
  // DTG's own slopes, and the warm-up costs at most half the drift and half the bias error.
  EXPECT_FALSE(with[0].model_active);
  for (int i = 1; i < runs; ++i) {
    const RunFigures& w = with[static_cast<std::size_t>(i)];
    const RunFigures& o = without[static_cast<std::size_t>(i)];
    ASSERT_TRUE(w.model_active) << "run " << i + 1;
    EXPECT_NEAR(w.slope_y_deg_h_per_k, kSlopeY_deg_h_per_k, 0.1 * std::abs(kSlopeY_deg_h_per_k));
    EXPECT_NEAR(w.slope_z_deg_h_per_k, kSlopeZ_deg_h_per_k, 0.1 * std::abs(kSlopeZ_deg_h_per_k));
    EXPECT_LE(std::abs(w.drift_deg), 0.5 * std::abs(o.drift_deg)) << "run " << i + 1;
    EXPECT_LE(w.bias_error_rms_deg_h, 0.5 * o.bias_error_rms_deg_h) << "run " << i + 1;
    EXPECT_FALSE(without[static_cast<std::size_t>(i)].model_active);
  }
}

}  // namespace
}  // namespace gimbal::sim::lockstep
