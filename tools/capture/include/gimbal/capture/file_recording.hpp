// FileRecording: a program's CAN traffic to a candump log file (gimbal-fw --record, gimbal-sim
// --can --record). The program gets a RecordingCanBus in front of its bus; a CaptureRecorder
// thread, outside the real-time tasks, drains the bounded queue into the file every 10 ms
// (docs/tools/replay.md, "Recording"). comment() goes to the capture's metadata sidecar
// (metadata.hpp: `FILE.meta`), which open() creates beside it. Host-only.
#pragma once

#include <expected>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/firmware/recording/recording_can_bus.hpp"

namespace gimbal::capture {

class FileRecording {
 public:
  /// Opens `path` and its sidecar metadata_path(path) (empty: no recording) and puts the tap
  /// in front of `bus`; the recorder's thread starts at once. Returns the bus the firmware must
  /// use, or an error message.
  [[nodiscard]] std::expected<hal::CanBus*, std::string> open(const std::string& path,
                                                              const std::string& iface,
                                                              hal::CanBus& bus,
                                                              hal::MonotonicClock& clock);
  [[nodiscard]] bool active() const { return recorder_.has_value(); }
  void comment(const std::string& text);
  /// Stops the thread and writes what is left; false when a file could not be written.
  bool close();
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] RecorderStats stats() const;

 private:
  std::string path_;
  std::unique_ptr<fw::RecordQueue> queue_;
  std::ofstream file_;
  std::ofstream metadata_;
  std::optional<CaptureRecorder> recorder_;
  std::optional<fw::RecordingCanBus> tap_;
};

}  // namespace gimbal::capture
