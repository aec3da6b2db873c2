#include "gimbal/capture/writer.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>

#include "gimbal/capture/frame.hpp"

namespace gimbal::capture {

CaptureFrame from_hal(const hal::CanFrame& f, std::string iface, Direction direction) {
  CaptureFrame c;
  c.time_us = f.rx_time_ns / 1000U;
  c.iface = std::move(iface);
  c.id = f.id;
  c.extended = f.extended;
  c.dlc = f.dlc;
  c.direction = direction;
  std::copy(f.data.begin(), f.data.end(), c.data.begin());
  return c;
}

CaptureWriter::CaptureWriter(std::ostream& out, std::string iface)
    : out_(out), iface_(std::move(iface)) {}

bool CaptureWriter::write(const CaptureFrame& frame) {
  CaptureFrame with_iface;
  const CaptureFrame* fp = &frame;
  if (frame.iface.empty()) {
    with_iface = frame;
    with_iface.iface = iface_;
    fp = &with_iface;
  }
  const CaptureFrame& f = *fp;
  last_error_ = check_frame(f);
  if (last_error_ != FormatError::kNone || !out_) {
    ++refused_;
    return false;
  }
  std::string line = format_frame(f);
  line.push_back('\n');
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  if (!out_) {
    ++refused_;
    return false;
  }
  ++written_;
  return true;
}

bool CaptureWriter::write(const hal::CanFrame& f, Direction direction) {
  return write(from_hal(f, iface_, direction));
}

}  // namespace gimbal::capture
