// find_clock_offset(): the capture-minus-gimbal clock of a capture, in segments, with the
// GMB_EstTime frames that agree with no segment flagged (capture_input.hpp, "Time").
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/replay/capture_input.hpp"

namespace gimbal::replay {

namespace can = drivers::can;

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

/// One CRC-valid GMB_EstTime frame: its index and capture - step time (modulo 2^32 us, to the
/// nearest: the step time is 32 bits).
struct Sample {
  std::size_t frame = 0;
  std::int64_t d_us = 0;
};

bool agrees(std::int64_t d_us, std::int64_t offset_us, const ClockRules& r) {
  return d_us >= offset_us - r.early_us && d_us <= offset_us + r.late_us;
}

/// Whether samples from i on hold a new clock: confirm_frames of them agree with it (its
/// offset the fastest of them) before one agrees with the current segment's offset again;
/// samples that agree with neither are skipped. With fewer left, all of them must agree.
std::optional<std::int64_t> confirmed_offset(const std::vector<Sample>& s, std::size_t i,
                                             std::optional<std::int64_t> current,
                                             const ClockRules& r) {
  const std::size_t need = std::min(r.confirm_frames, s.size() - i);
  std::int64_t offset = s[i].d_us;
  std::size_t agreeing = 1;
  for (std::size_t j = i + 1; j < s.size() && agreeing < need; ++j) {
    if (agrees(s[j].d_us, offset, r)) {
      offset = std::min(offset, s[j].d_us);
      ++agreeing;
    } else if (current && agrees(s[j].d_us, *current, r)) {
      break;
    }
  }
  if (agreeing < need) {
    return std::nullopt;
  }
  return offset;
}

void segments_from_est_time(LoadedCapture& c, const std::vector<Sample>& s, const ClockRules& r) {
  std::optional<std::int64_t> current;
  for (std::size_t i = 0; i < s.size(); ++i) {
    LoadedCapture::Frame& f = c.frames[s[i].frame];
    if (current && agrees(s[i].d_us, *current, r)) {
      // Only ever lowered: the fastest frame of the segment is the closest to its step.
      current = std::min(*current, s[i].d_us);
      c.report.clock_segments.back().offset_us = *current;
      ++c.report.clock_segments.back().est_frames;
      continue;
    }
    if (const auto offset = confirmed_offset(s, i, current, r)) {
      current = offset;
      c.report.clock_segments.push_back(
          {.first_frame = s[i].frame, .first_line = f.line, .offset_us = *offset, .est_frames = 1});
      continue;
    }
    f.clock_outlier = true;
    if (c.report.clock_outliers++ == 0) {
      c.report.clock_outlier_first_line = f.line;
    }
  }
  if (!c.report.clock_segments.empty()) {
    // Frames before the first segment's first GMB_EstTime are on its clock too.
    c.report.clock_segments.front().first_frame = 0;
  }
}

}  // namespace

void find_clock_offset(LoadedCapture& c, const ClockRules& rules) {
  c.report.clock_segments.clear();
  c.report.clock_outliers = 0;
  c.report.clock_outlier_first_line = 0;
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    LoadedCapture::Frame& f = c.frames[i];
    f.clock_outlier = false;
    can::EstTime t;
    if (f.id == can::EstTime::kId && unpack_checked(f, t)) {
      const auto d = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(f.time_us & 0xFFFF'FFFFU) - t.step_time_us);
      samples.push_back({i, d});
    }
  }
  segments_from_est_time(c, samples, rules);
  if (!c.report.clock_segments.empty()) {
    c.report.clock_offset_us = c.report.clock_segments.front().offset_us;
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

std::int64_t clock_offset_at(const InputReport& report, std::size_t index) {
  const std::vector<ClockSegment>& s = report.clock_segments;
  if (s.empty()) {
    return report.clock_offset_us;
  }
  // The last segment that starts at or before index.
  const auto it =
      std::upper_bound(s.begin(), s.end(), index,
                       [](std::size_t i, const ClockSegment& g) { return i < g.first_frame; });
  return it == s.begin() ? s.front().offset_us : std::prev(it)->offset_us;
}

}  // namespace gimbal::replay
