// What the lock-step tuning tests share: a parked vehicle with the paper's gimbal and sensors,
// a tuning run commanded over the simulated CAN as a host does (GMB_CmdTune at kTuneAt),
// recorded as a candump capture in memory and read back as gimbal-tune reads a file, and its
// identification.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/drivers/can/can_port.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/scenario/motion.hpp"
#include "identify.hpp"
#include "tune_capture.hpp"

namespace gimbal::tunecli::test {

namespace can = drivers::can;
namespace lockstep = sim::lockstep;

inline constexpr double kTuneAt = 1.0;
inline constexpr double kSweep = 24.0;

/// A parked vehicle (a tuning run's setting), the paper's gimbal and sensors (tuning_capture()
/// sets the duration from its run).
inline sim::SimConfig parked() {
  sim::SimConfig c = sim::default_config();
  c.scenario.motion_preset = "static";
  c.scenario.motion = sim::motion_preset("static").value();
  c.scenario.seed = 7;
  return c;
}

/// The capture of a run with one GMB_CmdTune at kTuneAt: the tuning runs in it, read as
/// gimbal-tune reads them (with the inner period). skipped_ticks: the scheduler's count.
inline TuneCapture tuning_capture(sim::SimConfig c, const can::CmdTune& cmd,
                                  std::uint64_t* skipped_ticks = nullptr) {
  c.scenario.duration_s = kTuneAt + cmd.duration_s + 0.5;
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
    if (skipped_ticks != nullptr) {
      *skipped_ticks = run->scheduler.skipped_ticks;
    }
  }
  auto capture = read_tune_capture(text, {.sample_period_s = 1.0 / c.scenario.inner_rate_hz});
  EXPECT_TRUE(capture.has_value()) << (capture ? "" : capture.error());
  return capture ? *capture : TuneCapture{};
}

inline can::CmdTune elevation_sweep(double amplitude_N_m) {
  return {.axis = 1,
          .kind = 0,
          .start = true,
          .amplitude_N_m = amplitude_N_m,
          .f_start_hz = 1.0,
          .f_end_hz = 300.0,
          .duration_s = kSweep};
}

/// The true elevation inertia of the simulated gimbal (its mass matrix at theta_m = 0).
inline double true_elevation_inertia(const sim::SimConfig& c) {
  return sim::plant::GimbalDynamics(sim::true_plant(c)).mass_matrix_kg_m2(0.0)(1, 1);
}

inline AxisIdentification identified(const TuneCapture& capture, double duration_s = kSweep,
                                     std::uint64_t lost = 0) {
  EXPECT_EQ(capture.runs.size(), 1U);
  if (capture.runs.empty()) {
    return {};
  }
  const TuneSeries& run = capture.runs.front();
  EXPECT_EQ(run.axis, TuneAxisName::kElevation);
  EXPECT_EQ(run.lost, lost);
  EXPECT_NEAR(static_cast<double>(run.size()), duration_s * 2000.0, 2.0);
  auto id = identify_run(run, {});
  EXPECT_TRUE(id.has_value()) << (id ? "" : id.error());
  return id ? *id : AxisIdentification{};
}

}  // namespace gimbal::tunecli::test
