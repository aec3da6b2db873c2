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
// Host-only.
#pragma once

#include <cstdint>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gimbal/capture/reader.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace gimbal::replay {

/// `# gimbal: key=value ...` comment lines of a capture recorded by the project.
struct CaptureHeader {
  std::map<std::string, std::string> values;
  [[nodiscard]] std::optional<double> number(const std::string& key) const;
};

/// Parses the key=value pairs of one comment line into `header` (other comments: ignored).
void parse_header_comment(const std::string& line, CaptureHeader& header);

/// What one pass over a capture found, besides the frames.
struct InputReport {
  capture::ReaderStats lines;        ///< every line, by kind (reader.hpp)
  std::uint64_t data_frames = 0;     ///< classic data frames decoded
  std::uint64_t unknown_ids = 0;     ///< data frames with an identifier the DBC does not have
  std::uint64_t not_classic = 0;     ///< remote, error and CAN FD frames (carried, not used)
  drivers::can::RxCounters ins_rx;   ///< the INS and command frames, by verdict
  drivers::can::RxCounters host_rx;  ///< the telemetry and estimator-input frames, by verdict
  std::int64_t clock_offset_us = 0;  ///< capture time - gimbal time
  std::string clock_source;          ///< "capture" (none), "GMB_EstTime" or "INS time tag"
  /// The report's lines: line kinds, frame verdicts, the clock; for a summary.
  [[nodiscard]] std::string text() const;
};

/// Reads a whole capture (one pass) into memory: the classic data frames in order and the
/// header. Lines that carry no usable frame are counted in report.lines.
struct LoadedCapture {
  struct Frame {
    std::uint64_t time_us = 0;  ///< capture time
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

/// The capture-minus-gimbal clock offset (see the file comment), also set in report.
void find_clock_offset(LoadedCapture& c);

/// Routes a frame to the receiver that knows its identifier; false for an unknown identifier.
[[nodiscard]] bool is_gimbal_rx_id(std::uint32_t id);
[[nodiscard]] bool is_host_rx_id(std::uint32_t id);

}  // namespace gimbal::replay
