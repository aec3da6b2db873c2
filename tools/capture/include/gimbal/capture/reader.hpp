// CaptureReader: reads a candump log file line by line from a std::istream. Every line comes
// back classified: a frame (data, remote, error, CAN FD: the caller decides what to use) or
// the reason it carries none, with its line number; the counts of every kind are kept for the
// end-of-run report. The input is untrusted: lines are bounded (an over-long line is
// skipped, not buffered), any byte sequence is classified, nothing throws on bad input.
//
// Accepted frames keep time: each has a timestamp >= the previous accepted frame's and at
// most max_jump_us later (when set). A line breaking that rule is rejected; the reference
// stays the last accepted frame (docs/protocols/capture.md, "Time").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

#include "gimbal/capture/frame.hpp"

namespace gimbal::capture {

enum class LineKind : std::uint8_t {
  // Lines that carry a frame (CaptureLine::frame is valid).
  kDataFrame,    ///< classic data frame
  kRemoteFrame,  ///< `ID#R[dlc]`: valid for can-utils, returned flagged
  kErrorFrame,   ///< CAN_ERR_FLAG in an 8-digit identifier: valid, returned flagged
  kCanFdFrame,   ///< `ID##<flags><data>`: valid for can-utils, the gimbal is classic CAN
  // Lines that carry no frame and are no error (can-utils skips them too).
  kEmpty,    ///< empty or only whitespace
  kComment,  ///< does not start with '(' (canplayer and log2asc skip such lines)
  // Rejections.
  kOverlongLine,        ///< longer than ReaderOptions::max_line_length (rest skipped)
  kTruncatedLine,       ///< the input ends inside the line (no final newline)
  kNotText,             ///< a byte that is not printable ASCII, tab or CR (e.g. a binary file)
  kNotCaptureLine,      ///< starts with '(' but is not `(time) iface frame [R|T]`
  kBadTimestamp,        ///< not `(<1-12 digits>.<6 digits>)`
  kBadInterface,        ///< interface name longer than 15 characters
  kBadId,               ///< identifier not 3 or 8 hex digits, above 0x7FF / 0x1FFFFFFF
  kBadHex,              ///< a data character that is not a hex digit
  kOddDataDigits,       ///< an odd number of data digits
  kDataTooLong,         ///< more than 8 data bytes (64 for CAN FD)
  kBadDlc,              ///< remote DLC above 8, bad `_<len8_dlc>` suffix
  kTimestampBackwards,  ///< earlier than the previous accepted frame
  kTimestampJump,       ///< later than the previous accepted frame by more than max_jump_us
};
inline constexpr std::size_t kLineKindCount = 19;

[[nodiscard]] std::string_view to_string(LineKind k);
[[nodiscard]] constexpr bool carries_frame(LineKind k) { return k <= LineKind::kCanFdFrame; }
[[nodiscard]] constexpr bool is_rejection(LineKind k) { return k >= LineKind::kOverlongLine; }

struct ReaderOptions {
  /// Longest line accepted, without the newline. candump's longest line (CAN FD, 64 bytes,
  /// 15-character interface, direction) is under 200 characters.
  std::size_t max_line_length = 512;
  /// Largest step between accepted frames' timestamps; 0: no limit.
  std::uint64_t max_jump_us = 10'000'000;
};

struct CaptureLine {
  std::uint64_t line = 0;  ///< 1-based line number
  LineKind kind = LineKind::kEmpty;
  CaptureFrame frame;  ///< valid when carries_frame(kind)
};

struct ReaderStats {
  std::uint64_t lines = 0;
  std::array<std::uint64_t, kLineKindCount> count{};
  std::array<std::uint64_t, kLineKindCount> first_line{};  ///< 0: kind not seen

  [[nodiscard]] std::uint64_t of(LineKind k) const { return count[static_cast<std::size_t>(k)]; }
  [[nodiscard]] std::uint64_t frames() const;    ///< lines that carried a frame
  [[nodiscard]] std::uint64_t rejected() const;  ///< lines rejected (is_rejection)
  /// One line per kind seen: "  bad hex: 3 (first at line 12)", frames first.
  [[nodiscard]] std::string report() const;
};

class CaptureReader {
 public:
  explicit CaptureReader(std::istream& in, ReaderOptions options = {});

  /// The next line, classified; std::nullopt at the end of the input.
  [[nodiscard]] std::optional<CaptureLine> next();
  /// The next line that carries a classic data frame, counting everything skipped on the way;
  /// std::nullopt at the end of the input.
  [[nodiscard]] std::optional<CaptureLine> next_data_frame();

  [[nodiscard]] const ReaderStats& stats() const { return stats_; }
  /// The text of the line next() returned last, without the newline (at most max_line_length
  /// characters); valid until the next call. A comment's text, for instance.
  [[nodiscard]] std::string_view text() const { return buffer_; }

 private:
  std::istream& in_;
  ReaderOptions options_;
  ReaderStats stats_;
  std::string buffer_;
  std::uint64_t line_ = 0;
  std::optional<std::uint64_t> last_time_us_;
};

/// Classifies one line's text (no newline) without the time checks: the parser the reader
/// uses, exposed for tests and the fuzzer. `frame` is filled when carries_frame(result).
[[nodiscard]] LineKind parse_line(std::string_view text, CaptureFrame& frame);

}  // namespace gimbal::capture
