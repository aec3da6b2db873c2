// find_clock_offset(): the capture-minus-gimbal clock of a capture, in segments, with the
// GMB_EstTime frames that agree with no segment flagged (capture_input.hpp, "Time").
#include <algorithm>
#include <array>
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

/// The lowest capture - step times of a segment, kept sorted: its offset is the
/// kOffsetRank-th lowest (the highest kept while it has fewer frames). The fastest frame alone
/// would let one frame with a wrong step time (0.5 s ahead, inside late_us) set the clock of
/// all the others, and every INS frame would read 0.5 s stale.
class LowestTimes {
 public:
  static constexpr std::size_t kOffsetRank = 3;

  explicit LowestTimes(std::int64_t first_us) { add(first_us); }
  void add(std::int64_t d_us) {
    std::size_t i = n_ < kOffsetRank ? n_++ : kOffsetRank;
    if (i == kOffsetRank) {
      if (d_us >= v_[kOffsetRank - 1]) {
        return;
      }
      i = kOffsetRank - 1;
    }
    for (; i > 0 && v_[i - 1] > d_us; --i) {
      v_[i] = v_[i - 1];
    }
    v_[i] = d_us;
  }
  [[nodiscard]] std::int64_t offset_us() const { return v_[n_ - 1]; }

 private:
  std::array<std::int64_t, kOffsetRank> v_{};
  std::size_t n_ = 0;
};

/// Whether samples from i on hold a new clock: confirm_frames of them agree with it before one
/// agrees with the current segment's offset again; samples that agree with neither are
/// skipped. With fewer left, all of them must agree. The lowest times of the agreeing frames.
std::optional<LowestTimes> confirmed_clock(const std::vector<Sample>& s, std::size_t i,
                                           std::optional<std::int64_t> current,
                                           const ClockRules& r) {
  const std::size_t need = std::min(r.confirm_frames, s.size() - i);
  LowestTimes times(s[i].d_us);
  std::size_t agreeing = 1;
  for (std::size_t j = i + 1; j < s.size() && agreeing < need; ++j) {
    if (current && agrees(s[j].d_us, *current, r)) {
      break;  // the old clock goes on: s[i] was an outlier
    }
    if (agrees(s[j].d_us, times.offset_us(), r)) {
      times.add(s[j].d_us);
      ++agreeing;
    }
  }
  if (agreeing < need) {
    return std::nullopt;
  }
  return times;
}

/// The segment frame `index` is on: the last that starts at or before it (the first one for
/// frames before it). `s` is not empty.
std::size_t segment_of(const std::vector<ClockSegment>& s, std::size_t index) {
  const auto it =
      std::upper_bound(s.begin(), s.end(), index,
                       [](std::size_t i, const ClockSegment& g) { return i < g.first_frame; });
  return it == s.begin() ? 0 : static_cast<std::size_t>(std::prev(it) - s.begin());
}

void flag_outlier(LoadedCapture& c, LoadedCapture::Frame& f) {
  f.clock_outlier = true;
  if (c.report.clock_outliers++ == 0 || f.line < c.report.clock_outlier_first_line) {
    c.report.clock_outlier_first_line = f.line;
  }
}

void segments_from_est_time(LoadedCapture& c, const std::vector<Sample>& s, const ClockRules& r) {
  std::optional<LowestTimes> times;
  for (std::size_t i = 0; i < s.size(); ++i) {
    LoadedCapture::Frame& f = c.frames[s[i].frame];
    if (times && agrees(s[i].d_us, times->offset_us(), r)) {
      times->add(s[i].d_us);
      c.report.clock_segments.back().offset_us = times->offset_us();
      ++c.report.clock_segments.back().est_frames;
      continue;
    }
    const std::optional<std::int64_t> current =
        times ? std::optional<std::int64_t>(times->offset_us()) : std::nullopt;
    if (auto found = confirmed_clock(s, i, current, r)) {
      times = found;
      c.report.clock_segments.push_back({.first_frame = s[i].frame,
                                         .first_line = f.line,
                                         .offset_us = times->offset_us(),
                                         .est_frames = 1});
      continue;
    }
    flag_outlier(c, f);
  }
  if (c.report.clock_segments.empty()) {
    return;
  }
  // Frames before the first segment's first GMB_EstTime are on its clock too.
  c.report.clock_segments.front().first_frame = 0;
  // A frame that joined a segment before its offset settled and lies early of it is on no
  // segment's clock after all (a step time ahead of the truth).
  for (const Sample& x : s) {
    LoadedCapture::Frame& f = c.frames[x.frame];
    ClockSegment& seg = c.report.clock_segments[segment_of(c.report.clock_segments, x.frame)];
    if (!f.clock_outlier && x.d_us < seg.offset_us - r.early_us) {
      flag_outlier(c, f);
      if (seg.est_frames > 0) {
        --seg.est_frames;
      }
    }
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
  return s[segment_of(s, index)].offset_us;
}

}  // namespace gimbal::replay
