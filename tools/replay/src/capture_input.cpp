#include "gimbal/replay/capture_input.hpp"

#include <algorithm>
#include <charconv>
#include <fmt/format.h>
#include <limits>
#include <sstream>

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
  std::string_view s(line);
  while (!s.empty() && (s.front() == '#' || s.front() == ' ')) {
    s.remove_prefix(1);
  }
  constexpr std::string_view kTag = "gimbal:";
  if (!s.starts_with(kTag)) {
    return;
  }
  std::istringstream words{std::string(s.substr(kTag.size()))};
  std::string w;
  while (words >> w) {
    const auto eq = w.find('=');
    if (eq != std::string::npos && eq > 0) {
      header.values[w.substr(0, eq)] = w.substr(eq + 1);
    }
  }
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
      parse_header_comment(std::string(reader.text()), c.header);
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

namespace {

template <class Msg>
bool unpack_checked(const LoadedCapture::Frame& f, Msg& out) {
  if (f.dlc != can::kFrameDlc) {
    return false;
  }
  can::Payload p{};
  std::copy_n(f.data.begin(), p.size(), p.begin());
  return can::check_e2e_crc(Msg::kId, p) && can::unpack(p, out) == can::DecodeStatus::kOk;
}

}  // namespace

void find_clock_offset(LoadedCapture& c) {
  // The gimbal's step times: the smallest (capture - step) is the send delay of the fastest
  // step, i.e. the clock offset plus a few microseconds at most.
  std::optional<std::int64_t> best;
  for (const LoadedCapture::Frame& f : c.frames) {
    can::EstTime t;
    if (f.id == can::EstTime::kId && unpack_checked(f, t)) {
      const auto d = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(f.time_us & 0xFFFF'FFFFU) - t.step_time_us);
      best = best ? std::min<std::int64_t>(*best, d) : d;
    }
  }
  if (best) {
    c.report.clock_offset_us = *best;
    c.report.clock_source = "GMB_EstTime";
    return;
  }
  for (const LoadedCapture::Frame& f : c.frames) {
    can::InsAttitude1 a;
    if (f.id == can::InsAttitude1::kId && unpack_checked(f, a)) {
      const std::int32_t age = can::time_tag_age_us(f.time_us, a.time_tag_us);
      const can::RxConfig rx;
      if (age <= static_cast<std::int32_t>(rx.max_age_us) &&
          age >= -static_cast<std::int32_t>(rx.max_future_us)) {
        c.report.clock_offset_us = 0;
        c.report.clock_source = "capture (INS time tags agree)";
      } else {
        c.report.clock_offset_us = age;  // the first INS frame taken as received on time
        c.report.clock_source = "INS time tag";
      }
      return;
    }
  }
  c.report.clock_offset_us = 0;
  c.report.clock_source = "capture";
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
  s += fmt::format("  clock: capture - gimbal = {} us ({})\n", clock_offset_us, clock_source);
  return s;
}

}  // namespace gimbal::replay
