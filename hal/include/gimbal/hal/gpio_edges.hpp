// Timestamped edge events and line reads of a small set of GPIO input lines (the encoders'
// A, B and index lines).
//
// Contract:
// - Lines are numbered 0..line_count()-1 within the set, in the order the platform's config
//   lists them; the platform maps them to chips and offsets.
// - read_events(out) is non-blocking: it moves up to out.size() pending events, oldest first,
//   into out and returns how many (0 when none). Timestamps are from the platform's monotonic
//   clock (CLOCK_MONOTONIC on Linux, the same epoch as MonotonicClock) in nanoseconds, never
//   decreasing. When the platform's event queue overflowed since the last call, the events
//   that were kept are still returned and overflows() grows; nothing already read is lost.
// - read_line(line) returns the line's current level; kInvalidArgument for a line out of range.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>

#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

enum class Edge : std::uint8_t { kRising, kFalling };

struct EdgeEvent {
  std::uint64_t time_ns = 0;
  std::uint8_t line = 0;
  Edge edge = Edge::kRising;
};

class GpioEdgeSource {
 public:
  virtual ~GpioEdgeSource() = default;

  [[nodiscard]] gimbal::Result<std::size_t, Error> read_events(std::span<EdgeEvent> out) {
    return DoReadEvents(out);
  }
  [[nodiscard]] gimbal::Result<bool, Error> read_line(std::uint8_t line) {
    if (line >= line_count()) {
      return std::unexpected(Error::kInvalidArgument);
    }
    return DoReadLine(line);
  }
  [[nodiscard]] std::uint8_t line_count() const { return DoLineCount(); }
  [[nodiscard]] std::uint64_t overflows() const { return DoOverflows(); }

 private:
  virtual gimbal::Result<std::size_t, Error> DoReadEvents(std::span<EdgeEvent> out) = 0;
  virtual gimbal::Result<bool, Error> DoReadLine(std::uint8_t line) = 0;
  [[nodiscard]] virtual std::uint8_t DoLineCount() const = 0;
  [[nodiscard]] virtual std::uint64_t DoOverflows() const = 0;
};

}  // namespace gimbal::hal
