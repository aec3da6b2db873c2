// CaptureRecorder: the consumer side of a recording (firmware/recording): takes the frames a
// RecordingCanBus queued and writes them as candump log lines (CaptureWriter), received frames
// with the direction ` R`, sent ones with ` T`. It runs outside the real-time tasks: either on a
// thread of its own (start()/stop(): gimbal-fw, gimbal-sim --can) or called between ticks
// (drain(): the lock-step runs). Host-only.
//
// Time: each line's timestamp is the frame's time in microseconds (the firmware's clock), made
// monotonic: a frame read after a later one was sent (a receive time a few microseconds before
// the previous line's send time) is written at the previous line's time and counted in
// clamped(), so that the capture reads back without a "timestamp backwards" rejection.
// Metadata (what a replay needs to know of the run: the scenario epoch, the tool, its config)
// goes through comment() into the capture's sidecar (metadata.hpp: `run.log.meta`), so that
// the capture holds only candump lines and python-can reads it. A recorder built without a
// sidecar stream writes it as `# ...` comment lines into the capture instead (the legacy form:
// canplayer, log2asc and the project's reader skip them, python-can 4.1 stops on them).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>
#include <thread>

#include "gimbal/capture/writer.hpp"
#include "gimbal/firmware/recording/frame_queue.hpp"

namespace gimbal::capture {

struct RecorderStats {
  std::uint64_t written = 0;     ///< frame lines written
  std::uint64_t refused = 0;     ///< frames the writer could not write (stream failed)
  std::uint64_t clamped = 0;     ///< frames written at the previous line's time (see above)
  std::uint64_t overflows = 0;   ///< frames the queue dropped (the writer fell behind)
  std::uint64_t max_queued = 0;  ///< the deepest the queue was seen at a drain
  std::uint64_t comments = 0;
};

class CaptureRecorder {
 public:
  /// `metadata`: the sidecar stream (metadata_path() of the capture's); nullptr: the legacy
  /// comment lines in `out`.
  CaptureRecorder(std::ostream& out, std::string iface, fw::RecordQueue& queue,
                  std::ostream* metadata = nullptr);
  ~CaptureRecorder();
  CaptureRecorder(const CaptureRecorder&) = delete;
  CaptureRecorder& operator=(const CaptureRecorder&) = delete;

  /// Writes every frame queued now; returns how many. Not to be called while the thread runs.
  std::size_t drain();
  /// With a sidecar: "gimbal: k=v ..." as the sidecar line "k=v ...", other text as a "# text"
  /// comment there (metadata_line()), flushed at once. Without: `# text` into the capture. One
  /// line either way (newlines in text become spaces). Thread-safe.
  void comment(std::string_view text);
  /// Starts a thread that drains every `period` until stop().
  void start(std::chrono::milliseconds period = std::chrono::milliseconds(10));
  /// Stops the thread (if any), drains what is left and flushes.
  void stop();

  [[nodiscard]] RecorderStats stats() const;
  /// One line for a report: "capture: 123 frames written, 0 dropped (queue full), ...".
  [[nodiscard]] std::string summary() const;

 private:
  std::size_t drain_locked();

  std::ostream& out_;
  std::ostream* metadata_;
  CaptureWriter writer_;
  fw::RecordQueue& queue_;
  mutable std::mutex mutex_;  ///< the stream: drains and comments
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::uint64_t last_time_us_ = 0;
  RecorderStats stats_;
};

}  // namespace gimbal::capture
