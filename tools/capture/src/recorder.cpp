#include "gimbal/capture/recorder.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <utility>

#include "gimbal/capture/metadata.hpp"

namespace gimbal::capture {

CaptureRecorder::CaptureRecorder(std::ostream& out, std::string iface, fw::RecordQueue& queue,
                                 std::ostream* metadata)
    : out_(out), metadata_(metadata), writer_(out, std::move(iface)), queue_(queue) {}

CaptureRecorder::~CaptureRecorder() { stop(); }

std::size_t CaptureRecorder::drain() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return drain_locked();
}

std::size_t CaptureRecorder::drain_locked() {
  stats_.max_queued = std::max<std::uint64_t>(stats_.max_queued, queue_.size());
  std::size_t n = 0;
  fw::RecordedFrame r;
  while (queue_.pop(r)) {
    hal::CanFrame f = r.frame;
    std::uint64_t t_us = r.time_ns / 1000U;
    if (t_us < last_time_us_) {
      t_us = last_time_us_;
      ++stats_.clamped;
    }
    f.rx_time_ns = t_us * 1000U;
    if (writer_.write(f,
                      r.direction == fw::FrameDirection::kTx ? Direction::kTx : Direction::kRx)) {
      last_time_us_ = t_us;
      ++stats_.written;
    } else {
      ++stats_.refused;
    }
    ++n;
  }
  stats_.overflows = queue_.overflows();
  return n;
}

void CaptureRecorder::comment(std::string_view text) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (metadata_ != nullptr) {
    if (stats_.comments == 0) {
      *metadata_ << kMetadataBanner;
    }
    *metadata_ << metadata_line(text);
    metadata_->flush();  // a run cut short keeps what it knew
  } else {
    std::string line = "# ";
    line += text;
    std::replace(line.begin(), line.end(), '\n', ' ');
    line.push_back('\n');
    out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  ++stats_.comments;
}

void CaptureRecorder::start(std::chrono::milliseconds period) {
  if (running_.exchange(true)) {
    return;
  }
  thread_ = std::thread([this, period] {
    while (running_.load()) {
      (void)drain();
      std::this_thread::sleep_for(period);
    }
  });
}

void CaptureRecorder::stop() {
  if (running_.exchange(false) && thread_.joinable()) {
    thread_.join();
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  (void)drain_locked();
  out_.flush();
}

RecorderStats CaptureRecorder::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  RecorderStats s = stats_;
  s.overflows = queue_.overflows();
  return s;
}

std::string CaptureRecorder::summary() const {
  const RecorderStats s = stats();
  return fmt::format(
      "capture: {} frames written, {} dropped (queue full), {} refused, {} at the previous "
      "line's time; queue depth max {} of {}",
      s.written, s.overflows, s.refused, s.clamped, s.max_queued, fw::RecordQueue::kCapacity);
}

}  // namespace gimbal::capture
