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

LoadedCapture load_capture(std::istream& in, const capture::ReaderOptions& options) {
  LoadedCapture c;
  capture::CaptureReader reader(in, options);
  while (auto line = reader.next()) {
    if (line->kind == capture::LineKind::kComment) {
      if (capture::parse_legacy_header(reader.text(), c.header.values)) {
        c.report.metadata_source = "capture comments (legacy)";
      }
      continue;
    }
    if (line->kind == capture::LineKind::kDataFrame) {
      const capture::CaptureFrame& f = line->frame;
      if (f.extended || !(is_gimbal_rx_id(f.id) || is_host_rx_id(f.id))) {
        ++c.report.unknown_ids;
        continue;
      }
      LoadedCapture::Frame out;
      out.time_us = f.time_us;
      out.line = line->line;
      out.id = f.id;
      out.dlc = f.dlc;
      std::copy_n(f.data.begin(), 8, out.data.begin());
      c.frames.push_back(out);
      ++c.report.data_frames;
    } else if (capture::carries_frame(line->kind)) {
      ++c.report.not_classic;
    }
  }
  c.report.lines = reader.stats();
  return c;
}

std::expected<LoadedCapture, std::string> load_capture_file(const std::string& path,
                                                            const capture::ReaderOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected("cannot read " + path);
  }
  LoadedCapture c = load_capture(in, options);
  const std::string meta_path = capture::metadata_path(path);
  std::ifstream meta(meta_path, std::ios::binary);
  if (meta) {
    const capture::CaptureMetadata m = capture::read_metadata(meta);
    for (const auto& [k, v] : m.values) {
      c.header.values[k] = v;
    }
    c.report.metadata_source = c.report.metadata_source == "none"
                                   ? meta_path
                                   : meta_path + " and " + c.report.metadata_source;
    c.report.metadata_bad_lines = m.bad_lines;
    c.report.metadata_first_bad_line = m.first_bad_line;
  }
  return c;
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
