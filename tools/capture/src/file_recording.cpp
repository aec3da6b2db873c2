#include "gimbal/capture/file_recording.hpp"

#include <chrono>

#include "gimbal/capture/metadata.hpp"

namespace gimbal::capture {

std::expected<hal::CanBus*, std::string> FileRecording::open(const std::string& path,
                                                             const std::string& iface,
                                                             hal::CanBus& bus,
                                                             hal::MonotonicClock& clock) {
  if (path.empty()) {
    return &bus;
  }
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) {
    return std::unexpected("cannot write the capture file " + path);
  }
  metadata_.open(metadata_path(path), std::ios::binary | std::ios::trunc);
  if (!metadata_) {
    return std::unexpected("cannot write the capture's metadata file " + metadata_path(path));
  }
  path_ = path;
  queue_ = std::make_unique<fw::RecordQueue>();
  recorder_.emplace(file_, iface, *queue_, &metadata_);
  tap_.emplace(bus, clock, *queue_);
  recorder_->start(std::chrono::milliseconds(10));
  return &*tap_;
}

void FileRecording::comment(const std::string& text) {
  if (recorder_) {
    recorder_->comment(text);
  }
}

bool FileRecording::close() {
  if (!recorder_) {
    return true;
  }
  recorder_->stop();
  file_.flush();
  metadata_.flush();
  return static_cast<bool>(file_) && static_cast<bool>(metadata_) &&
         recorder_->stats().refused == 0;
}

RecorderStats FileRecording::stats() const {
  return recorder_ ? recorder_->stats() : RecorderStats{};
}

}  // namespace gimbal::capture
