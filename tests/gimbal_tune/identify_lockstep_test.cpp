// Issue 15's identification figures against known truth: a tuning run commanded over the
// simulated CAN as a host would (GMB_CmdTune), through the firmware in lock-step with the
// paper's sensor noise, recorded as a candump capture and identified from it, on gimbals that
// differ from the firmware's model ([truth]: inertia at -40 % and +60 %, a torsional mode).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/plant/drive_train.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/scenario/motion.hpp"
#include "identify.hpp"
#include "tune_capture.hpp"

namespace gimbal::tunecli {
namespace {

namespace can = drivers::can;
namespace lockstep = sim::lockstep;

constexpr double kTuneAt = 1.0;
constexpr double kSweep = 24.0;

/// A parked vehicle (a tuning run's setting), the paper's gimbal and sensors, for one sweep.
sim::SimConfig parked() {
  sim::SimConfig c = sim::default_config();
  c.scenario.motion_preset = "static";
  c.scenario.motion = sim::motion_preset("static").value();
  c.scenario.seed = 7;
  c.scenario.duration_s = kTuneAt + kSweep + 0.5;
  return c;
}

/// The capture of a run with one GMB_CmdTune at kTuneAt: the tuning runs in it.
TuneCapture tuning_capture(const sim::SimConfig& c, const can::CmdTune& cmd) {
  auto queue = std::make_unique<fw::RecordQueue>();
  std::stringstream text;
  capture::CaptureRecorder recorder(text, "can0", *queue);
  lockstep::CanRecording rec{.queue = queue.get(), .after_tick = [&](const lockstep::SimBoard&) {
                               (void)recorder.drain();
                             }};
  can::HostTransmitter tx;
  bool sent = false;
  auto hook = [&](double t, const fw::Firmware&, lockstep::SimBoard& b) {
    if (!sent && t >= kTuneAt) {
      sent = b.host_can().send(can::to_hal(tx.encode_next(cmd))).has_value();
    }
  };
  auto run = lockstep::run_closed_loop_through_firmware(c, {}, {}, hook, rec);
  recorder.stop();
  EXPECT_TRUE(run.has_value()) << (run ? "" : run.error());
  EXPECT_TRUE(sent);
  if (run) {
    EXPECT_EQ(run->counters.tune_runs, 1U);
    EXPECT_EQ(run->counters.tune_aborts, 0U);
  }
  auto capture = read_tune_capture(text);
  EXPECT_TRUE(capture.has_value()) << (capture ? "" : capture.error());
  return capture ? *capture : TuneCapture{};
}

can::CmdTune elevation_sweep(double amplitude_N_m) {
  return {.axis = 1,
          .kind = 0,
          .start = true,
          .amplitude_N_m = amplitude_N_m,
          .f_start_hz = 1.0,
          .f_end_hz = 300.0,
          .duration_s = kSweep};
}

/// The true elevation inertia of the simulated gimbal (its mass matrix at theta_m = 0).
double true_elevation_inertia(const sim::SimConfig& c) {
  return sim::plant::GimbalDynamics(sim::true_plant(c)).mass_matrix_kg_m2(0.0)(1, 1);
}

AxisIdentification identified(const TuneCapture& capture) {
  EXPECT_EQ(capture.runs.size(), 1U);
  if (capture.runs.empty()) {
    return {};
  }
  const TuneSeries& run = capture.runs.front();
  EXPECT_EQ(run.axis, TuneAxisName::kElevation);
  EXPECT_EQ(run.lost, 0U);
  EXPECT_NEAR(static_cast<double>(run.size()), kSweep * 2000.0, 2.0);
  auto id = identify_run(run, {});
  EXPECT_TRUE(id.has_value()) << (id ? "" : id.error());
  return id ? *id : AxisIdentification{};
}

TEST(IdentifyThroughFirmware, RecoversTheElevationInertiaWithinFivePercent) {
  const sim::SimConfig c = parked();
  const AxisIdentification id = identified(tuning_capture(c, elevation_sweep(0.5)));
  const double truth = true_elevation_inertia(c);
  EXPECT_NEAR(id.fit.inertia_kg_m2 / truth, 1.0, 0.05) << id.fit.inertia_kg_m2 << " vs " << truth;
  EXPECT_TRUE(id.fit.resonances.empty());
}

TEST(IdentifyThroughFirmware, RecoversALighterAndAHeavierGimbal) {
  for (double scale : {0.6, 1.6}) {
    sim::SimConfig c = parked();
    c.truth.inertia_scale = scale;
    const AxisIdentification id = identified(tuning_capture(c, elevation_sweep(0.5 * scale)));
    const double truth = true_elevation_inertia(c);
    EXPECT_NEAR(id.fit.inertia_kg_m2 / truth, 1.0, 0.05)
        << "scale " << scale << ": " << id.fit.inertia_kg_m2 << " vs " << truth;
  }
}

// The paper's loop shakes on this gimbal (tests/closed_loop/truth_plant_test.cpp), and so does
// one at 30 Hz: the first run on a new gimbal is made at a bring-up bandwidth of 2 Hz
// (docs/tuning.md), where the loop's gain at the mode's peak stays below 1.
TEST(IdentifyThroughFirmware, FindsA150HzModeWithinThreePercentAtABringUpBandwidth) {
  sim::SimConfig c = parked();
  const double j_payload = true_elevation_inertia(c);
  constexpr double kRotor = 0.02;
  c.truth.drive.elevation = sim::plant::for_mode(150.0, 0.02, kRotor, j_payload);
  c.controller.wn_hz = 2.0;
  can::CmdTune sweep = elevation_sweep(0.2);
  sweep.f_start_hz = 5.0;
  const AxisIdentification id = identified(tuning_capture(c, sweep));
  ASSERT_EQ(id.fit.resonances.size(), 1U);
  EXPECT_NEAR(id.fit.resonances[0].frequency_hz / 150.0, 1.0, 0.03)
      << id.fit.resonances[0].frequency_hz;
  EXPECT_NEAR(id.fit.resonances[0].damping, 0.02, 0.01);
  // Below the mode the rotor and the payload turn together: the rigid inertia is their sum.
  EXPECT_NEAR(id.fit.inertia_kg_m2 / (j_payload + kRotor), 1.0, 0.05) << id.fit.inertia_kg_m2;
}

}  // namespace
}  // namespace gimbal::tunecli
