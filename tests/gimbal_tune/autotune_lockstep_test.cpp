// Issue 15's auto-tune figures against known truth, through the firmware in lock-step: a
// bring-up tuning run, gimbal-tune's identification and design, the design's overlay loaded on
// the config (as `--config gimbal.toml --config overlay.toml` does), a second run on the tuned
// loop, and its measured closed loop: the natural frequency within 10 % of the target the
// design reports, the margins met. The simulated gimbal is [truth.plant] (own_plant), so the
// overlay's [plant] changes the firmware's model and not the gimbal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "design_command.hpp"
#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/control/stabilizer.hpp"
#include "gimbal/plant/drive_train.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/tune/design.hpp"
#include "lockstep_tuning.hpp"

namespace gimbal::tunecli {
namespace {

namespace can = drivers::can;

/// The gimbal of a test: the paper's, parked, simulated from its own [truth.plant].
sim::SimConfig own_gimbal(double inertia_scale) {
  sim::SimConfig c = test::parked();
  c.truth.own_plant = true;
  c.truth.plant = c.plant;
  c.truth.inertia_scale = inertia_scale;
  return c;
}

struct Tuned {
  tune::LoopDesign design;
  sim::SimConfig config;      ///< with the overlay
  AxisIdentification second;  ///< the run on the tuned loop
};

/// The second run: 60 s of sweep from a third of the designed natural frequency to 300 Hz, so
/// that the crossover region is measured with enough averages (a 24-s sweep from 1 Hz put the
/// measured phase margin 10 deg off either way).
constexpr double kSecondSweep = 60.0;

/// Bring-up run, identify, design, overlay, second run, identify.
std::optional<Tuned> auto_tune(const sim::SimConfig& bring_up, const can::CmdTune& first,
                               double second_amplitude_N_m) {
  const AxisIdentification id = test::identified(test::tuning_capture(bring_up, first));
  auto design = tune::design_loop(std::nullopt, id.fit, with_allowances({}));
  EXPECT_TRUE(design.has_value()) << (design ? "" : design.error());
  if (!design) {
    return std::nullopt;
  }
  auto overlay = tune::overlay_toml(*design, sim::gimbal_part(bring_up));
  EXPECT_TRUE(overlay.has_value()) << (overlay ? "" : overlay.error());
  if (!overlay) {
    return std::nullopt;
  }
  auto tuned = sim::load_config_string(*overlay, "overlay.toml", bring_up);
  EXPECT_TRUE(tuned.has_value()) << (tuned ? "" : tuned.error());
  if (!tuned) {
    return std::nullopt;
  }
  EXPECT_EQ(ctl::axis_wn_hz(tuned->controller, 1), design->elevation->wn_hz);
  EXPECT_EQ(design->elevation->wn_hz, design->wn_hz);
  can::CmdTune second = test::elevation_sweep(second_amplitude_N_m);
  second.f_start_hz = design->natural_frequency_hz / 3.0;
  second.duration_s = kSecondSweep;
  return Tuned{*design, *tuned,
               test::identified(test::tuning_capture(*tuned, second), kSecondSweep)};
}

/// The measured loop of the second run meets the figures against the design: its
/// natural frequency within 10 % of the one the design reports, its margins met (measured from
/// its sensitivity; the gain margin where the coherent bins reach the phase crossover, and
/// always on the plant identified from that run with the designed controller).
void expect_tuned(const Tuned& t, const char* what) {
  const double target = t.design.natural_frequency_hz;
  EXPECT_NEAR(t.second.natural_frequency_hz / target, 1.0, 0.10)
      << what << ": measured " << t.second.natural_frequency_hz << " Hz, target " << target;
  ASSERT_TRUE(t.second.margins.phase_margin_found) << what;
  EXPECT_GE(t.second.margins.phase_margin_deg, 45.0) << what;
  if (t.second.margins.gain_margin_found) {
    EXPECT_GE(t.second.margins.gain_margin_db, 6.0) << what;
  }
  tune::PlantFit second_fit = t.second.fit;
  second_fit.friction_N_m_s_rad = std::max(0.0, second_fit.friction_N_m_s_rad);  // as designed
  const tune::AxisDesign& el = *t.design.elevation;
  auto on_second = tune::evaluate_loop(second_fit, {.sample_rate_hz = t.design.sample_rate_hz,
                                                    .inertia_kg_m2 = el.inertia_kg_m2,
                                                    .wn_hz = t.design.wn_hz,
                                                    .xi = t.design.xi,
                                                    .notches = el.notches});
  ASSERT_TRUE(on_second.has_value()) << on_second.error();
  EXPECT_TRUE(tune::margins_met(*on_second, {}))
      << what << ": " << on_second->worst_gain_margin_db << " dB, "
      << on_second->worst_phase_margin_deg << " deg";
  std::printf(
      "[ figures  ] %s: target %.2f Hz (PI wn %.2f Hz%s), measured %.2f Hz, phase margin "
      "%.1f deg, gain margin %s; on the re-identified plant %.1f dB, %.1f deg\n",
      what, target, t.design.wn_hz, t.design.lowered ? ", lowered" : "",
      t.second.natural_frequency_hz, t.second.margins.phase_margin_deg,
      t.second.margins.gain_margin_found
          ? (std::to_string(t.second.margins.gain_margin_db) + " dB").c_str()
          : "beyond the coherent bins",
      on_second->worst_gain_margin_db, on_second->worst_phase_margin_deg);
}

TEST(AutoTuneThroughFirmware, ALighterAndAHeavierGimbalLandOnTheTarget) {
  for (double scale : {0.6, 1.6}) {
    const auto t = auto_tune(own_gimbal(scale), test::elevation_sweep(0.5 * scale), 1.0 * scale);
    ASSERT_TRUE(t.has_value());
    const double truth = test::true_elevation_inertia(t->config);
    EXPECT_NEAR(t->design.elevation->inertia_kg_m2 / truth, 1.0, 0.05) << scale;
    expect_tuned(*t, scale < 1.0 ? "0.6x" : "1.6x");
  }
}

TEST(AutoTuneThroughFirmware, AGimbalWithA150HzModeLandsOnTheLoweredTarget) {
  sim::SimConfig c = own_gimbal(1.0);
  const double j_payload = test::true_elevation_inertia(c);
  c.truth.drive.elevation = sim::plant::for_mode(150.0, 0.02, 0.02, j_payload);
  c.controller.wn_hz = 2.0;  // bring-up bandwidth
  can::CmdTune first = test::elevation_sweep(0.2);
  first.f_start_hz = 5.0;
  const auto t = auto_tune(c, first, 0.5);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->design.lowered);
  ASSERT_EQ(t->design.elevation->notches.size(), 1U);
  EXPECT_NEAR(t->design.elevation->notches[0].center_hz, 150.0, 4.5);
  expect_tuned(*t, "150-Hz mode");
}

}  // namespace
}  // namespace gimbal::tunecli
