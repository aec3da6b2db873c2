// CaptureInput: the frames of an untrusted capture file, checked and decoded for a replay.
// Every line goes through the capture reader (tools/capture: bad lines are classified with
// their line numbers, never fatal); every classic data frame through the firmware's own CAN
// decoders and checks (drivers/can: the GimbalReceiver for the INS and the commands, the
// HostReceiver for the gimbal's telemetry and estimator inputs, each with its CRC, counter,
// length, range and time-tag checks). What was skipped, and why, is counted for the report.
//
// Time: replays run on the gimbal's clock. A capture recorded by the project (gimbal-fw,
// gimbal-sim --record) is on it already. A capture from candump is on the wall clock: the
// offset is taken from the gimbal's GMB_EstTime frames (their step time is the gimbal clock)
// or, without them, from the first INS frame's time tag (docs/tools/replay.md, "Time").
// The GMB_EstTime frames are untrusted like every other: one frame does not set the offset.
// find_clock_offset() splits the capture into clock segments, each a run of GMB_EstTime frames
// that agree on capture - gimbal time, and flags the frames that agree with no segment as
// clock outliers (counted; the estimator replay skips them). A clock that steps (the capture's
// wall clock set back or forward, an NTP step) starts a new segment: the replay follows it.
//
// Streaming (docs/tools/replay.md, "Streaming"): CaptureStream gives the same frames as
// load_capture() one at a time, keeping none; ClockFinder is find_clock_offset() fed frame by
// frame (it keeps the clock segments, their three lowest times, the outliers' indices and the
// few GMB_EstTime frames a clock step leaves undecided, never the frames); scan_capture() is
// both, pass 1 of a streaming replay, and ClockCursor walks its result in pass 2.
// Host-only.
#pragma once

#include <cstdint>
#include <expected>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gimbal/capture/reader.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace gimbal::replay {

/// What the project recorded of the run (capture/metadata.hpp): the sidecar's pairs, or the
/// legacy `# gimbal: key=value ...` comment lines of the capture.
struct CaptureHeader {
  std::map<std::string, std::string> values;
  [[nodiscard]] std::optional<double> number(const std::string& key) const;
};

/// Parses the key=value pairs of one legacy comment line into `header` (other comments:
/// ignored).
void parse_header_comment(const std::string& line, CaptureHeader& header);

/// A stretch of the capture on one clock offset (see the file comment).
struct ClockSegment {
  std::size_t first_frame = 0;   ///< index in LoadedCapture::frames where it starts
  std::uint64_t first_line = 0;  ///< its line in the capture file
  std::int64_t offset_us = 0;    ///< capture time - gimbal time, from first_frame on
  std::uint64_t est_frames = 0;  ///< the GMB_EstTime frames that agree with it
};

/// The clock rules of find_clock_offset() (docs/tools/replay.md, "Time").
struct ClockRules {
  /// A GMB_EstTime frame belongs to a segment when its capture - step time lies between the
  /// segment's offset (its fastest frame) minus early_us and plus late_us: a frame is sent at
  /// or after its step, so late is the send delay (a stalled sender: up to late_us) and early
  /// the little a frame may beat the fastest one seen so far.
  std::int64_t early_us = 20'000;
  std::int64_t late_us = 1'000'000;
  /// A new offset (a clock step) needs this many GMB_EstTime frames that agree with it before
  /// any that agrees with the old one again (or all of the rest, when fewer remain); fewer are
  /// clock outliers.
  std::size_t confirm_frames = 8;
};

/// What one pass over a capture found, besides the frames.
struct InputReport {
  capture::ReaderStats lines;        ///< every line, by kind (reader.hpp)
  std::uint64_t data_frames = 0;     ///< classic data frames decoded
  std::uint64_t unknown_ids = 0;     ///< data frames with an identifier the DBC does not have
  std::uint64_t not_classic = 0;     ///< remote, error and CAN FD frames (carried, not used)
  drivers::can::RxCounters ins_rx;   ///< the INS and command frames, by verdict
  drivers::can::RxCounters host_rx;  ///< the telemetry and estimator-input frames, by verdict
  std::int64_t clock_offset_us = 0;  ///< capture time - gimbal time (the first segment's)
  std::string clock_source;          ///< "capture" (none), "GMB_EstTime" or "INS time tag"
  /// Where the header came from: "<path>.meta" (the sidecar), "capture comments (legacy)",
  /// both, or "none"; the sidecar's lines that are not key=value pairs.
  std::string metadata_source = "none";
  std::uint64_t metadata_bad_lines = 0;
  std::uint64_t metadata_first_bad_line = 0;
  std::vector<ClockSegment> clock_segments;  ///< GMB_EstTime: one per clock step, in order
  std::uint64_t clock_outliers = 0;          ///< GMB_EstTime frames on no segment's clock
  std::uint64_t clock_outlier_first_line = 0;
  /// The report's lines: line kinds, frame verdicts, the clock; for a summary.
  [[nodiscard]] std::string text() const;
};

/// Reads a whole capture (one pass) into memory: the classic data frames in order and the
/// header. Lines that carry no usable frame are counted in report.lines.
struct LoadedCapture {
  struct Frame {
    std::uint64_t time_us = 0;   ///< capture time
    std::uint64_t line = 0;      ///< line in the capture file
    bool clock_outlier = false;  ///< a GMB_EstTime frame on no segment's clock
    std::uint32_t id = 0;
    std::uint8_t dlc = 0;
    std::array<std::uint8_t, 8> data{};
  };
  std::vector<Frame> frames;
  CaptureHeader header;
  InputReport report;
};

[[nodiscard]] LoadedCapture load_capture(std::istream& in,
                                         const capture::ReaderOptions& options = {});

/// The capture file at `path` (load_capture) with its metadata sidecar
/// (capture::metadata_path(path)) when there is one: the sidecar's keys replace those of
/// legacy comment lines. An error message when the capture cannot be opened.
[[nodiscard]] std::expected<LoadedCapture, std::string> load_capture_file(
    const std::string& path, const capture::ReaderOptions& options = {});

/// The capture-minus-gimbal clock offset (see the file comment): report.clock_offset_us,
/// clock_source, clock_segments, clock_outliers, and Frame::clock_outlier.
void find_clock_offset(LoadedCapture& c, const ClockRules& rules = {});

/// The offset that applies to frame `index` (its segment's; clock_offset_us without segments).
[[nodiscard]] std::int64_t clock_offset_at(const InputReport& report, std::size_t index);

/// A capture read frame by frame (one pass, nothing kept): the frames load_capture() would
/// hold, in order, and the same header and report (lines, data frames, unknown identifiers).
class CaptureStream {
 public:
  explicit CaptureStream(std::istream& in, const capture::ReaderOptions& options = {});
  /// The next frame (its index is frames() - 1 after the call); false at the end of the input,
  /// when report().lines is complete.
  [[nodiscard]] bool next(LoadedCapture::Frame& out);
  [[nodiscard]] std::uint64_t frames() const { return report_.data_frames; }
  [[nodiscard]] CaptureHeader& header() { return header_; }
  [[nodiscard]] InputReport& report() { return report_; }

 private:
  capture::CaptureReader reader_;
  CaptureHeader header_;
  InputReport report_;
};

/// find_clock_offset() as a stream: add() every frame in order, then finish(). What it keeps
/// does not grow with the capture: per clock segment its three lowest capture - step times,
/// the clock outliers' indices, and the GMB_EstTime frames a possible clock step leaves
/// undecided (at most until confirm_frames agree with the new clock or one with the old).
/// find_clock_offset() is this over a loaded capture's frames.
class ClockFinder {
 public:
  explicit ClockFinder(const ClockRules& rules = {});
  ~ClockFinder();
  ClockFinder(ClockFinder&&) noexcept;
  ClockFinder& operator=(ClockFinder&&) noexcept;

  void add(const LoadedCapture::Frame& f, std::size_t index);
  /// The clock into `report` (clock_offset_us, clock_source, clock_segments, clock_outliers,
  /// clock_outlier_first_line); the outliers' frame indices, in order.
  [[nodiscard]] std::vector<std::size_t> finish(InputReport& report);
  /// GMB_EstTime frames held undecided now (a clock step being confirmed).
  [[nodiscard]] std::size_t undecided() const;
  /// Everything kept, in bytes (undecided frames, segments, outliers): for the tests.
  [[nodiscard]] std::size_t retained_bytes() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Pass 2 of a streaming replay: each frame's clock, from pass 1's segments and outliers.
class ClockCursor {
 public:
  ClockCursor(const InputReport& report, std::span<const std::size_t> outliers)
      : report_(report), outliers_(outliers) {}
  /// Frame `index` (not less than the previous call's): its segment's offset, or nullopt
  /// for a clock outlier. The same as clock_offset_at() and Frame::clock_outlier.
  [[nodiscard]] std::optional<std::int64_t> at(std::size_t index);

 private:
  const InputReport& report_;
  std::span<const std::size_t> outliers_;
  std::size_t segment_ = 0;
  std::size_t outlier_ = 0;
};

/// Pass 1 of a streaming replay (scan_capture): what the whole capture says, without its
/// frames.
struct CaptureScan {
  CaptureHeader header;
  InputReport report;                             ///< lines, frames and the clock
  std::vector<std::size_t> clock_outlier_frames;  ///< indices, in order
  capture::ReaderOptions options;                 ///< pass 2 reads with the same
};

/// Reads the capture once (CaptureStream into a ClockFinder).
[[nodiscard]] CaptureScan scan_capture(std::istream& in, const capture::ReaderOptions& options = {},
                                       const ClockRules& rules = {});

/// scan_capture() of the file at `path`, with its metadata sidecar as load_capture_file()
/// reads it. An error message when the capture cannot be opened.
[[nodiscard]] std::expected<CaptureScan, std::string> scan_capture_file(
    const std::string& path, const capture::ReaderOptions& options = {},
    const ClockRules& rules = {});

/// Routes a frame to the receiver that knows its identifier; false for an unknown identifier.
[[nodiscard]] bool is_gimbal_rx_id(std::uint32_t id);
[[nodiscard]] bool is_host_rx_id(std::uint32_t id);

}  // namespace gimbal::replay
