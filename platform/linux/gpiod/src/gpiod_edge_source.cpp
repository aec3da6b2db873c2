// The only file that includes <gpiod.h> (libgpiod 1.6, C API: no exceptions).
#include "gimbal/platform/linux/gpiod_edge_source.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <gpiod.h>
#include <utility>

#include "gimbal/platform/linux/monotonic_clock.hpp"

namespace gimbal::platform::gpiod {
namespace {

std::string where(const GpiodLineConfig& l) {
  return "chip '" + l.chip + "' line " + std::to_string(l.offset);
}

}  // namespace

GpiodEdgeSource::GpiodEdgeSource(GpiodConfig config) : config_(std::move(config)) {}

GpiodEdgeSource::~GpiodEdgeSource() { close(); }

hal::Status GpiodEdgeSource::fail(hal::Error e, const std::string& what) {
  message_ = "gpiod: " + what;
  close();
  return std::unexpected(e);
}

hal::Status GpiodEdgeSource::open() {
  close();
  message_.clear();
  if (config_.lines.empty() || config_.lines.size() > kMaxLines) {
    return fail(hal::Error::kInvalidArgument, "line count " + std::to_string(config_.lines.size()) +
                                                  " not in 1.." + std::to_string(kMaxLines));
  }
  std::vector<std::string> names;
  for (const GpiodLineConfig& l : config_.lines) {
    auto it = std::find(names.begin(), names.end(), l.chip);
    std::size_t idx = static_cast<std::size_t>(it - names.begin());
    if (it == names.end()) {
      ::gpiod_chip* chip = ::gpiod_chip_open_lookup(l.chip.c_str());
      if (chip == nullptr) {
        const int err = errno;
        return fail(hal::Error::kUnavailable,
                    "cannot open chip '" + l.chip + "': " + std::strerror(err != 0 ? err : ENODEV));
      }
      names.push_back(l.chip);
      chips_.push_back(chip);
      idx = chips_.size() - 1;
    }
    ::gpiod_line* line = ::gpiod_chip_get_line(chips_[idx], l.offset);
    if (line == nullptr) {
      return fail(hal::Error::kUnavailable, "no " + where(l) + ": " + std::strerror(errno));
    }
    if (::gpiod_line_request_both_edges_events(line, config_.consumer.c_str()) != 0) {
      return fail(hal::Error::kUnavailable,
                  "cannot request " + where(l) + " for both-edge events: " + std::strerror(errno));
    }
    lines_.push_back(line);
  }
  open_ = true;
  merged_ = 0;
  return {};
}

void GpiodEdgeSource::close() {
  for (::gpiod_line* line : lines_) {
    ::gpiod_line_release(line);
  }
  lines_.clear();
  for (::gpiod_chip* chip : chips_) {
    ::gpiod_chip_close(chip);
  }
  chips_.clear();
  open_ = false;
}

std::uint8_t GpiodEdgeSource::DoLineCount() const {
  return static_cast<std::uint8_t>(config_.lines.size());
}

gimbal::Result<std::size_t, hal::Error> GpiodEdgeSource::DoReadEvents(
    std::span<hal::EdgeEvent> out) {
  if (!open_) {
    return std::unexpected(hal::Error::kNotConfigured);
  }
  // Everything stamped up to now is in the kernel's queues once we read them.
  const std::uint64_t cutoff_ns = linux_os::monotonic_ns();
  const timespec zero{0, 0};
  std::array<::gpiod_line_event, kKernelQueue> buf{};
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    while (merged_ + kKernelQueue <= kMergeCapacity) {
      const int ready = ::gpiod_line_event_wait(lines_[i], &zero);
      if (ready < 0) {
        message_ = "gpiod: wait on " + where(config_.lines[i]) + ": " + std::strerror(errno);
        return std::unexpected(hal::Error::kIo);
      }
      if (ready == 0) {
        break;
      }
      const int n = ::gpiod_line_event_read_multiple(lines_[i], buf.data(), kKernelQueue);
      if (n < 0) {
        message_ = "gpiod: read on " + where(config_.lines[i]) + ": " + std::strerror(errno);
        return std::unexpected(hal::Error::kIo);
      }
      if (static_cast<std::size_t>(n) == kKernelQueue) {
        ++overflows_;  // the kernel FIFO was full: it may have dropped events
      }
      for (int k = 0; k < n; ++k) {
        const auto& e = buf[static_cast<std::size_t>(k)];
        merge_[merged_++] =
            hal::EdgeEvent{linux_os::ns_of(e.ts), static_cast<std::uint8_t>(i),
                           e.event_type == GPIOD_LINE_EVENT_RISING_EDGE ? hal::Edge::kRising
                                                                        : hal::Edge::kFalling};
      }
    }
  }
  std::stable_sort(
      merge_.begin(), merge_.begin() + static_cast<std::ptrdiff_t>(merged_),
      [](const hal::EdgeEvent& a, const hal::EdgeEvent& b) { return a.time_ns < b.time_ns; });
  std::size_t n = 0;
  while (n < out.size() && n < merged_ && merge_[n].time_ns <= cutoff_ns) {
    out[n] = merge_[n];
    out[n].time_ns = std::max(out[n].time_ns, last_time_ns_);  // never decreasing
    last_time_ns_ = out[n].time_ns;
    ++n;
  }
  std::move(merge_.begin() + static_cast<std::ptrdiff_t>(n),
            merge_.begin() + static_cast<std::ptrdiff_t>(merged_), merge_.begin());
  merged_ -= n;
  return n;
}

gimbal::Result<bool, hal::Error> GpiodEdgeSource::DoReadLine(std::uint8_t line) {
  if (!open_) {
    return std::unexpected(hal::Error::kNotConfigured);
  }
  const int v = ::gpiod_line_get_value(lines_[line]);
  if (v < 0) {
    message_ = "gpiod: get value of " + where(config_.lines[line]) + ": " + std::strerror(errno);
    return std::unexpected(hal::Error::kIo);
  }
  return v != 0;
}

}  // namespace gimbal::platform::gpiod
