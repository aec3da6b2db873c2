// CaptureWriter: writes frames to a std::ostream in exactly candump -l's format, one line
// each (frame.hpp, format_frame). A frame with no valid log form is refused and counted,
// never written half. Also takes the gimbal's hal::CanFrame (its rx_time_ns, truncated to
// microseconds as SO_TIMESTAMP's timeval is, id, extended, dlc, data).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "gimbal/capture/frame.hpp"
#include "gimbal/hal/can_bus.hpp"

namespace gimbal::capture {

/// The hal frame as a capture frame on `iface`: time_us = rx_time_ns / 1000.
[[nodiscard]] CaptureFrame from_hal(const hal::CanFrame& f, std::string iface,
                                    Direction direction = Direction::kNone);

class CaptureWriter {
 public:
  /// `iface`: the interface name written for hal frames (and for frames without one).
  explicit CaptureWriter(std::ostream& out, std::string iface = "can0");

  /// Writes one line; false (nothing written, counted in refused()) when check_frame()
  /// fails or the stream is in a failed state.
  [[nodiscard]] bool write(const CaptureFrame& f);
  [[nodiscard]] bool write(const hal::CanFrame& f, Direction direction = Direction::kNone);

  [[nodiscard]] std::uint64_t written() const { return written_; }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }
  [[nodiscard]] FormatError last_error() const { return last_error_; }

 private:
  std::ostream& out_;
  std::string iface_;
  std::uint64_t written_ = 0;
  std::uint64_t refused_ = 0;
  FormatError last_error_ = FormatError::kNone;
};

}  // namespace gimbal::capture
