// Base-motion replay (gimbal-replay motion): the INS frames of a capture (a drive recorded on
// the vehicle) become the simulated vehicle's motion in the closed-loop simulation, with the
// simulated DTG, encoders, INS and loop (platform/sim/closed_loop): a recorded drive over rough
// terrain tried against the stabilization and the filter (docs/tools/replay.md).
//
// The INS samples (through the firmware's decoders and checks) give the Euler angles at their
// validity times; sim::MotionTrack smooths and interpolates them into a motion whose angles,
// rates and accelerations agree (docs/config.md, "Recorded motion"); the simulation's own INS
// model then measures that motion again, with its noise and latency. The revolving base keeps
// the config's psi_t profile (the INS does not see it). Scenario t = 0 is the capture's
// scenario_epoch_us header when it has one, else the first sample's validity time; the run
// lasts to the track's end unless the duration is shorter. Host-only.
#pragma once

#include <expected>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/motion_track.hpp"

namespace gimbal::replay {

struct MotionInput {
  std::vector<sim::TrackSample> samples;
  /// The recorded INS rates (w_b_0_b) at the samples, for the consistency figure.
  std::vector<std::array<double, 3>> rates_rad_s;
  std::uint64_t unusable = 0;   ///< INS samples with invalid attitude or heading
  double epoch_s = 0.0;         ///< capture time of scenario t = 0 (gimbal clock)
  drivers::can::RxCounters rx;  ///< the INS frames, by verdict
};

/// The INS samples of a capture, in scenario time.
[[nodiscard]] MotionInput motion_input(const LoadedCapture& capture);

/// The same, streaming (docs/tools/replay.md, "Streaming"): pass 2 over the capture `scan` was
/// made of, frame by frame; only the INS samples are kept (the track needs them all).
[[nodiscard]] MotionInput motion_input(std::istream& in, const CaptureScan& scan);

struct MotionReplayResult {
  std::shared_ptr<const sim::MotionTrack> track;
  sim::closed_loop::RunOutput filter_on;
  sim::closed_loop::RunOutput filter_off;
  double duration_s = 0.0;
  /// RMS of (recorded INS body rate - the track's w_b_0_b) per axis (deg/s): how well the
  /// smoothed Euler angles agree with what the INS gyros measured.
  double rate_consistency_rms_deg_s[3] = {0, 0, 0};
  std::uint64_t samples = 0;
  std::uint64_t unusable = 0;
  drivers::can::RxCounters ins_rx;
};

[[nodiscard]] std::expected<MotionReplayResult, std::string> replay_motion(
    const LoadedCapture& capture, sim::SimConfig config, double max_duration_s,
    const sim::TrackOptions& track_options = {});

/// The replay of a capture's samples (motion_input()).
[[nodiscard]] std::expected<MotionReplayResult, std::string> replay_motion(
    const MotionInput& input, sim::SimConfig config, double max_duration_s,
    const sim::TrackOptions& track_options = {});

}  // namespace gimbal::replay
