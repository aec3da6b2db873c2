// Estimator replay (gimbal-replay estimator): a capture holding the INS frames and the
// gimbal's estimator inputs (GMB_EstDtg, GMB_EstEncoders, GMB_EstTime, GMB_EstIns, sent once
// per estimator step when [firmware] publish_estimator_inputs is on) goes again through the
// firmware's decoders (CaptureInput) and the firmware's estimator (fw::FusionEstimator with the
// config's EKF and fusion settings), step by step on the simulated clock the capture's times
// drive, as fast as the machine allows (docs/tools/replay.md).
//
// Per estimator step k (the four GMB_Est* frames with one step index):
//   - the INS samples completed since step k-1 (in capture order: the firmware reads them
//     before it sends the step's frames) are the step's measurements;
//   - before alignment: align with the newest of them and the step's encoder angles;
//   - after: propagate with the increment [p_m dt, dtheta_q, dtheta_r], p_m from eq. (4) with
//     the latest fresh INS p, q, the step's encoders and r_m = dtheta_r / dt (the firmware
//     integrates eq. (4) at the inner rate with unquantized encoders: the replay's roll
//     channel is that, quantized to the DBC's 0.0055 deg encoder LSB), then fuse each sample
//     at its validity time.
// Each step's state is a StateRecord; the gimbal's own estimates in the capture (GMB_TlmBias,
// GMB_TlmAttitude) are compared with the replay's at their times.
//
// Streaming (docs/tools/replay.md, "Streaming"): replay_estimator_stream() is pass 2 over a
// capture that scan_capture() read once (pass 1): each frame is read, placed on its clock
// segment and replayed, each state and recorded estimate handed to the caller's sinks as it is
// produced; what the replay keeps does not grow with the capture. The in-memory
// replay_estimator() is the same replay over a LoadedCapture, keeping every state.
// Host-only.
#pragma once

#include <cstdint>
#include <expected>
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/replay/capture_input.hpp"

namespace gimbal::replay {

/// The estimator after one step.
struct StateRecord {
  double t_s = 0.0;  ///< step time on the gimbal clock, from the first step
  std::uint64_t step_time_us = 0;
  double roll_deg = 0.0;  ///< Z-Y-X Euler angles of C_n_m
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
  double bias_deg_h[3] = {0, 0, 0};
  double bias_sigma_deg_h[3] = {0, 0, 0};
  double attitude_sigma_deg[3] = {0, 0, 0};
  double nis = 0.0;         ///< of the last fusion in the step (0 if none)
  std::uint32_t fused = 0;  ///< fusions accepted in the step
  std::uint32_t gated = 0;  ///< refused by the innovation gate
  bool aligned = false;
  bool recorded_fused = false;  ///< what GMB_EstIns said the firmware did in this step
};

/// The gimbal's own estimate, as its telemetry carried it.
struct RecordedEstimate {
  double t_s = 0.0;
  double bias_deg_h[3] = {0, 0, 0};
};

struct EstimatorReplayResult {
  /// Every state and GMB_TlmBias frame: filled by replay_estimator() (in memory); empty from
  /// replay_estimator_stream(), which hands them to its sinks.
  std::vector<StateRecord> states;
  std::vector<RecordedEstimate> recorded;  ///< GMB_TlmBias frames, if any
  std::optional<StateRecord> last_state;   ///< the final state (none without a step)
  std::uint64_t recorded_frames = 0;       ///< GMB_TlmBias frames
  InputReport input;
  std::uint64_t steps = 0;
  std::uint64_t incomplete_steps = 0;  ///< a step whose four frames did not all arrive
  std::uint64_t step_time_gaps = 0;    ///< a step time not after the previous one, or a hole
  std::uint64_t lost_steps = 0;        ///< steps missing in the holes (their frames lost)
  std::uint64_t steps_not_after = 0;   ///< of those, not after the previous: not replayed
  std::uint64_t steps_not_after_first_line = 0;
  /// Steps whose propagation the estimator refused at a singular elevation (+-90 deg:
  /// est::kMinCosElevation); as the firmware, the replay then re-aligns.
  std::uint64_t singular_steps = 0;
  std::uint64_t singular_first_line = 0;
  /// Steps with |theta_m| beyond the config's controller.max_elevation_deg: counted and
  /// reported, replayed as the firmware ran them (it only clamps its controller there).
  std::uint64_t beyond_elevation_limit = 0;
  std::uint64_t beyond_elevation_first_line = 0;
  std::uint64_t frames_before_zero = 0;  ///< placed before the gimbal clock's zero: skipped
  std::uint64_t ins_samples = 0;
  std::uint64_t ins_unusable = 0;  ///< attitude/heading invalid or not time-synced
  std::uint64_t fused = 0;
  std::uint64_t gated = 0;
  std::uint64_t too_old = 0;
  std::uint64_t aligns = 0;
  /// Re-alignments the firmware's divergence rule asked for (health.divergence_consecutive
  /// gated or high-NIS fusions in a row, or a sick covariance), as the firmware does them.
  std::uint64_t divergence_realigns = 0;
  std::uint64_t fused_agree = 0;  ///< steps where "fused or not" agrees with GMB_EstIns
  std::uint64_t fused_disagree = 0;
  /// Replay minus recorded bias over the GMB_TlmBias frames after alignment (deg/h): RMS
  /// and max per axis; NaN when the capture has none.
  double vs_recorded_rms_deg_h[3] = {0, 0, 0};
  double vs_recorded_max_deg_h[3] = {0, 0, 0};
  std::uint64_t vs_recorded_count = 0;
  double wall_s = 0.0;
  /// Why the final estimate is not the whole capture's, one sentence each (empty: it is);
  /// gimbal-replay exits 2 when there is any.
  std::vector<std::string> problems;
};

/// Replays `capture` (find_clock_offset() already applied or applied here). The receivers'
/// counters go into capture.report too, also when the replay fails. Fails (a sentence saying
/// why, nothing to report as an estimate) when the capture has no complete estimator step, no
/// usable INS sample, never aligns, or fuses no INS attitude after the alignment.
[[nodiscard]] std::expected<EstimatorReplayResult, std::string> replay_estimator(
    LoadedCapture& capture, const fw::FirmwareConfig& config);

/// Where a streaming replay's outputs go, as they are produced (an empty one: dropped).
struct EstimatorSinks {
  std::function<void(const StateRecord&)> state;          ///< after each step
  std::function<void(const RecordedEstimate&)> recorded;  ///< at each GMB_TlmBias frame
};

/// Pass 2 of the streaming replay: reads `in` (the capture `scan` was made of, from its start)
/// frame by frame and replays it as replay_estimator() does, with the same arithmetic, states
/// and counts; the states and recorded estimates go to `sinks` (result.states and
/// result.recorded stay empty). The receivers' counters go into scan.report, also when the
/// replay fails; it also fails when the input is not the capture pass 1 read (its frames or
/// lines differ: a file changed in between).
[[nodiscard]] std::expected<EstimatorReplayResult, std::string> replay_estimator_stream(
    std::istream& in, CaptureScan& scan, const fw::FirmwareConfig& config,
    const EstimatorSinks& sinks = {});

}  // namespace gimbal::replay
