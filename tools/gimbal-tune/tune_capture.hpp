// The tuning runs of a CAN capture (docs/tuning.md): the GMB_TuneSampleAz / El frames, one per
// inner tick of a run, gathered into per-axis series for `gimbal-tune identify`.
//
// A run is a stretch of one axis's sample frames without a gap longer than max_gap_s in the
// capture's time. Within it, the frames' E2E counters (0..14) order the samples: the firmware
// sets a sample's counter to its inner tick's index on the grid (mod 15), so a jump of d > 1 is
// d - 1 samples missing, whether the frames were lost on the bus or the scheduler skipped the
// ticks (an overrun); they are filled by linear interpolation between their neighbours and
// counted (a Welch estimate needs a uniform sampling). A duplicate (the same counter again) is
// dropped. Given the inner period (sample_period_s), the capture's time stamps resolve what the
// counter's modulus hides (a stall of the loop of 15 ticks or more): each frame is placed on
// the run's time grid, at the counter's step plus the multiple of 15 that puts it within two
// periods of its grid time; a frame late by more (the firmware sends a late tick's frame when
// it runs, and skips the missed ticks after it) keeps the counter's step, and the next frame on
// time gets the rest.
//
// Bad input is a value, never an exception: an unreadable file, a capture with no tuning
// samples (the message says how many frames it held and how to record a run).
#pragma once

#include <cstdint>
#include <expected>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace gimbal::tunecli {

enum class TuneAxisName : std::uint8_t { kAzimuth, kElevation };
[[nodiscard]] const char* to_string(TuneAxisName a);

struct TuneSeries {
  TuneAxisName axis = TuneAxisName::kElevation;
  double start_s = 0.0;  ///< the first sample's capture time
  double end_s = 0.0;    ///< the last one's
  std::vector<double> excitation_N_m;
  std::vector<double> torque_N_m;
  std::vector<double> gyro_rate_rad_s;
  std::vector<double> joint_rate_rad_s;
  std::uint64_t lost = 0;        ///< samples filled by interpolation
  std::uint64_t duplicates = 0;  ///< frames dropped as repeats
  std::uint64_t bad_frames = 0;  ///< CRC or range failures (counted as lost)
  [[nodiscard]] std::size_t size() const { return torque_N_m.size(); }
};

struct TuneCapture {
  std::vector<TuneSeries> runs;  ///< in capture order
  std::uint64_t frames = 0;      ///< data frames read
  std::uint64_t sample_frames = 0;
  std::uint64_t rejected_lines = 0;  ///< lines the capture reader rejected
};

struct TuneCaptureOptions {
  double max_gap_s = 0.05;       ///< a longer silence on an axis ends its run
  std::size_t min_samples = 64;  ///< shorter runs are dropped (counted in none)
  double sample_period_s = 0.0;  ///< the inner period; 0: the counters alone place the samples
};

/// Frames lost between two good frames of one message whose E2E counters are `last` and `now`,
/// with `bad_since` frames in between that failed their checks (each one lost at least):
/// std::nullopt for a repeat of the last frame. The report's reader shares it.
[[nodiscard]] std::optional<std::uint64_t> frames_lost_between(std::uint8_t last, std::uint8_t now,
                                                               std::uint64_t bad_since);

[[nodiscard]] std::expected<TuneCapture, std::string> read_tune_capture(
    std::istream& in, const TuneCaptureOptions& o = {});
[[nodiscard]] std::expected<TuneCapture, std::string> read_tune_capture_file(
    const std::string& path, const TuneCaptureOptions& o = {});

}  // namespace gimbal::tunecli
