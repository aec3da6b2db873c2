// Issue 15's identification figures against known truth: a tuning run commanded over the
// simulated CAN as a host would (GMB_CmdTune), through the firmware in lock-step with the
// paper's sensor noise, recorded as a candump capture and identified from it, on gimbals that
// differ from the firmware's model ([truth]: inertia at -40 % and +60 %, a torsional mode).
#include <gtest/gtest.h>

#include "gimbal/plant/drive_train.hpp"
#include "lockstep_tuning.hpp"

namespace gimbal::tunecli {
namespace {

namespace can = drivers::can;

TEST(IdentifyThroughFirmware, RecoversTheElevationInertiaWithinFivePercent) {
  const sim::SimConfig c = test::parked();
  const AxisIdentification id =
      test::identified(test::tuning_capture(c, test::elevation_sweep(0.5)));
  const double truth = test::true_elevation_inertia(c);
  EXPECT_NEAR(id.fit.inertia_kg_m2 / truth, 1.0, 0.05) << id.fit.inertia_kg_m2 << " vs " << truth;
  EXPECT_TRUE(id.fit.resonances.empty());
}

TEST(IdentifyThroughFirmware, RecoversALighterAndAHeavierGimbal) {
  for (double scale : {0.6, 1.6}) {
    sim::SimConfig c = test::parked();
    c.truth.inertia_scale = scale;
    const AxisIdentification id =
        test::identified(test::tuning_capture(c, test::elevation_sweep(0.5 * scale)));
    const double truth = test::true_elevation_inertia(c);
    EXPECT_NEAR(id.fit.inertia_kg_m2 / truth, 1.0, 0.05)
        << "scale " << scale << ": " << id.fit.inertia_kg_m2 << " vs " << truth;
  }
}

// Overruns during a run: three ticks stalled 2 ms (each makes the grid skip its missed ticks)
// and one stalled 12 ms (24 ticks skipped at 2 kHz, past the counter's modulus of 15). The
// samples' counters are their ticks' grid indices, so every skipped tick is a sample missing
// from its place, filled and counted as one lost on the bus is; the run keeps its length in
// time and the inertia is not biased by the compressed time a run without them would show.
TEST(IdentifyThroughFirmware, TicksTheSchedulerSkippedAreMissingSamplesOnTheGrid) {
  sim::SimConfig c = test::parked();
  using sim::FaultKind;
  c.faults.events = {
      {.time_s = test::kTuneAt + 5.0, .kind = FaultKind::kCpuStall, .count = 3, .stall_s = 0.002},
      {.time_s = test::kTuneAt + 12.0, .kind = FaultKind::kCpuStall, .count = 1, .stall_s = 0.012}};
  std::uint64_t skipped = 0;
  const TuneCapture capture = test::tuning_capture(c, test::elevation_sweep(0.5), &skipped);
  EXPECT_GE(skipped, 30U);
  const double excitation_samples = test::kSweep * 2000.0;
  // The excitation advances once per tick that ran: the run spans its samples plus the skipped.
  const AxisIdentification id = test::identified(
      capture, (excitation_samples + static_cast<double>(skipped)) / 2000.0, skipped);
  const double truth = test::true_elevation_inertia(c);
  EXPECT_NEAR(id.fit.inertia_kg_m2 / truth, 1.0, 0.05) << id.fit.inertia_kg_m2 << " vs " << truth;
}

// The paper's loop shakes on this gimbal (tests/closed_loop/truth_plant_test.cpp), and so does
// one at 30 Hz: the first run on a new gimbal is made at a bring-up bandwidth of 2 Hz
// (docs/tuning.md), where the loop's gain at the mode's peak stays below 1.
TEST(IdentifyThroughFirmware, FindsA150HzModeWithinThreePercentAtABringUpBandwidth) {
  sim::SimConfig c = test::parked();
  const double j_payload = test::true_elevation_inertia(c);
  constexpr double kRotor = 0.02;
  c.truth.drive.elevation = sim::plant::for_mode(150.0, 0.02, kRotor, j_payload);
  c.controller.wn_hz = 2.0;
  can::CmdTune sweep = test::elevation_sweep(0.2);
  sweep.f_start_hz = 5.0;
  const AxisIdentification id = test::identified(test::tuning_capture(c, sweep));
  ASSERT_EQ(id.fit.resonances.size(), 1U);
  EXPECT_NEAR(id.fit.resonances[0].frequency_hz / 150.0, 1.0, 0.03)
      << id.fit.resonances[0].frequency_hz;
  EXPECT_NEAR(id.fit.resonances[0].damping, 0.02, 0.01);
  // Below the mode the rotor and the payload turn together: the rigid inertia is their sum.
  EXPECT_NEAR(id.fit.inertia_kg_m2 / (j_payload + kRotor), 1.0, 0.05) << id.fit.inertia_kg_m2;
}

}  // namespace
}  // namespace gimbal::tunecli
