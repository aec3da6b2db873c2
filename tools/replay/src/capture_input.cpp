#include "gimbal/replay/capture_input.hpp"

#include <algorithm>
#include <charconv>
#include <fmt/format.h>
#include <fstream>

#include "gimbal/capture/metadata.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

std::optional<double> CaptureHeader::number(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) {
    return std::nullopt;
  }
  double v = 0.0;
  const char* b = it->second.data();
  const char* e = b + it->second.size();
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) {
    return std::nullopt;
  }
  return v;
}

void parse_header_comment(const std::string& line, CaptureHeader& header) {
  (void)capture::parse_legacy_header(line, header.values);
}

bool is_gimbal_rx_id(std::uint32_t id) {
  return (id >= can::InsAttitude1::kId && id <= can::InsRates2::kId) || id == can::CmdMode::kId ||
         id == can::CmdCage::kId;
}

bool is_host_rx_id(std::uint32_t id) {
  return (id >= can::EstDtg::kId && id <= can::EstIns::kId) ||
         (id >= can::TlmAttitude::kId && id <= can::TlmTimingMean::kId);
}

CaptureStream::CaptureStream(std::istream& in, const capture::ReaderOptions& options)
    : reader_(in, options) {}

bool CaptureStream::next(LoadedCapture::Frame& out) {
  while (auto line = reader_.next()) {
    if (line->kind == capture::LineKind::kComment) {
      if (capture::parse_legacy_header(reader_.text(), header_.values)) {
        report_.metadata_source = "capture comments (legacy)";
      }
      continue;
    }
    if (line->kind == capture::LineKind::kDataFrame) {
      const capture::CaptureFrame& f = line->frame;
      if (f.extended || !(is_gimbal_rx_id(f.id) || is_host_rx_id(f.id))) {
        ++report_.unknown_ids;
        continue;
      }
      out.time_us = f.time_us;
      out.line = line->line;
      out.clock_outlier = false;
      out.id = f.id;
      out.dlc = f.dlc;
      std::copy_n(f.data.begin(), 8, out.data.begin());
      ++report_.data_frames;
      return true;
    }
    if (capture::carries_frame(line->kind)) {
      ++report_.not_classic;
    }
  }
  report_.lines = reader_.stats();
  return false;
}

LoadedCapture load_capture(std::istream& in, const capture::ReaderOptions& options) {
  LoadedCapture c;
  CaptureStream s(in, options);
  LoadedCapture::Frame f;
  while (s.next(f)) {
    c.frames.push_back(f);
  }
  c.header = std::move(s.header());
  c.report = std::move(s.report());
  return c;
}

namespace {

/// The capture's metadata sidecar, when there is one: its keys replace those of legacy
/// comment lines.
void read_sidecar(const std::string& path, CaptureHeader& header, InputReport& report) {
  const std::string meta_path = capture::metadata_path(path);
  std::ifstream meta(meta_path, std::ios::binary);
  if (!meta) {
    return;
  }
  const capture::CaptureMetadata m = capture::read_metadata(meta);
  for (const auto& [k, v] : m.values) {
    header.values[k] = v;
  }
  report.metadata_source =
      report.metadata_source == "none" ? meta_path : meta_path + " and " + report.metadata_source;
  report.metadata_bad_lines = m.bad_lines;
  report.metadata_first_bad_line = m.first_bad_line;
}

}  // namespace

std::expected<LoadedCapture, std::string> load_capture_file(const std::string& path,
                                                            const capture::ReaderOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected("cannot read " + path);
  }
  LoadedCapture c = load_capture(in, options);
  read_sidecar(path, c.header, c.report);
  return c;
}

CaptureScan scan_capture(std::istream& in, const capture::ReaderOptions& options,
                         const ClockRules& rules) {
  CaptureScan scan;
  scan.options = options;
  CaptureStream s(in, options);
  ClockFinder clock(rules);
  LoadedCapture::Frame f;
  while (s.next(f)) {
    clock.add(f, s.frames() - 1);
  }
  scan.header = std::move(s.header());
  scan.report = std::move(s.report());
  scan.clock_outlier_frames = clock.finish(scan.report);
  return scan;
}

std::expected<CaptureScan, std::string> scan_capture_file(const std::string& path,
                                                          const capture::ReaderOptions& options,
                                                          const ClockRules& rules) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected("cannot read " + path);
  }
  CaptureScan scan = scan_capture(in, options, rules);
  read_sidecar(path, scan.header, scan.report);
  return scan;
}

std::string InputReport::text() const {
  std::string s = lines.report();
  s += fmt::format("  classic data frames used: {}; unknown identifiers: {}; remote/error/FD: {}\n",
                   data_frames, unknown_ids, not_classic);
  auto rx = [&](const char* what, const can::RxCounters& r) {
    s += fmt::format(
        "  {}: {} accepted, {} rejected (CRC {}, counter {}/{}/{}, length {}, range {}, stale "
        "{}, future {}), {} lost\n",
        what, r.accepted, r.rejected(), r.bad_crc, r.invalid_counter, r.repeated_counter,
        r.counter_jump, r.wrong_length, r.out_of_range, r.stale, r.future, r.frames_lost);
  };
  rx("INS and command frames", ins_rx);
  rx("gimbal frames", host_rx);
  s += fmt::format("  metadata: {}", metadata_source);
  s += metadata_bad_lines == 0 ? std::string("\n")
                               : fmt::format(" ({} lines not key=value pairs, first at line {})\n",
                                             metadata_bad_lines, metadata_first_bad_line);
  s += fmt::format("  clock: capture - gimbal = {} us ({})\n", clock_offset_us, clock_source);
  for (std::size_t i = 1; i < clock_segments.size(); ++i) {
    const ClockSegment& g = clock_segments[i];
    s += fmt::format("  clock step at line {}: capture - gimbal = {} us from there ({:+.6f} s)\n",
                     g.first_line, g.offset_us,
                     static_cast<double>(g.offset_us - clock_segments[i - 1].offset_us) * 1e-6);
  }
  if (clock_outliers > 0) {
    s += fmt::format(
        "  clock outliers: {} GMB_EstTime frames (first at line {}) agree with no clock segment: "
        "not used\n",
        clock_outliers, clock_outlier_first_line);
  }
  return s;
}

}  // namespace gimbal::replay
