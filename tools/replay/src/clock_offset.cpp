// find_clock_offset() and ClockFinder: the capture-minus-gimbal clock of a capture, in
// segments, with the GMB_EstTime frames that agree with no segment flagged (capture_input.hpp,
// "Time"), found frame by frame (streaming: docs/tools/replay.md, "Streaming").
#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <iterator>
#include <optional>
#include <span>
#include <utility>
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

}  // namespace

// Named, not anonymous: ClockFinder::State (declared in the header) holds them.
namespace clock_detail {

/// One CRC-valid GMB_EstTime frame: its index and line, and capture - step time (modulo
/// 2^32 us, to the nearest: the step time is 32 bits).
struct Sample {
  std::size_t frame = 0;
  std::uint64_t line = 0;
  std::int64_t d_us = 0;
};

bool agrees(std::int64_t d_us, std::int64_t offset_us, const ClockRules& r) {
  return d_us >= offset_us - r.early_us && d_us <= offset_us + r.late_us;
}

/// The lowest capture - step times of a segment, kept sorted, with their frames: its offset is
/// the kOffsetRank-th lowest (the highest kept while it has fewer frames). The fastest frame
/// alone would let one frame with a wrong step time (0.5 s ahead, inside late_us) set the clock
/// of all the others, and every INS frame would read 0.5 s stale.
class LowestTimes {
 public:
  static constexpr std::size_t kOffsetRank = 3;

  explicit LowestTimes(const Sample& first) { add(first); }
  void add(const Sample& s) {
    std::size_t i = n_ < kOffsetRank ? n_++ : kOffsetRank;
    if (i == kOffsetRank) {
      if (s.d_us >= v_[kOffsetRank - 1].d_us) {
        return;
      }
      i = kOffsetRank - 1;
    }
    for (; i > 0 && v_[i - 1].d_us > s.d_us; --i) {
      v_[i] = v_[i - 1];
    }
    v_[i] = s;
  }
  [[nodiscard]] std::int64_t offset_us() const { return v_[n_ - 1].d_us; }
  [[nodiscard]] std::span<const Sample> kept() const { return {v_.data(), n_}; }

 private:
  std::array<Sample, kOffsetRank> v_{};
  std::size_t n_ = 0;
};

}  // namespace clock_detail

namespace {

using clock_detail::agrees;
using clock_detail::LowestTimes;
using clock_detail::Sample;

/// The segment frame `index` is on: the last that starts at or before it (the first one for
/// frames before it). `s` is not empty.
std::size_t segment_of(const std::vector<ClockSegment>& s, std::size_t index) {
  const auto it =
      std::upper_bound(s.begin(), s.end(), index,
                       [](std::size_t i, const ClockSegment& g) { return i < g.first_frame; });
  return it == s.begin() ? 0 : static_cast<std::size_t>(std::prev(it) - s.begin());
}

}  // namespace

/// The GMB_EstTime frames are taken in order. A frame that agrees with the current segment
/// joins it. One that does not starts a new segment when confirm_frames frames (it included)
/// agree with it before one agrees with the current segment's offset again, skipping those
/// that agree with neither (all of the rest, when fewer remain); else it is a clock outlier.
/// That look-ahead is the only thing held: the frames from the first undecided one on, until
/// the decision (`pending`; a frame that agrees with the current segment is decided at once).
/// The look-ahead of the first pending frame is kept between frames (`scan`), so each frame is
/// looked at once per pending frame before it, as a batch pass over all of them would.
struct ClockFinder::State {
  using Sample = clock_detail::Sample;
  using LowestTimes = clock_detail::LowestTimes;
  ClockRules rules;
  std::deque<Sample> pending;
  std::optional<LowestTimes> times;  ///< the current segment's
  /// The look-ahead of pending.front(): the new clock's lowest times so far, how many agree
  /// with it, the next pending frame to look at.
  struct Scan {
    LowestTimes times;
    std::size_t agreeing = 1;
    std::size_t next = 1;
  };
  std::optional<Scan> scan;
  std::vector<ClockSegment> segments;
  std::vector<LowestTimes> segment_times;  ///< of the segments before the current one
  std::vector<std::size_t> outliers;       ///< frame indices, in order
  std::uint64_t outlier_count = 0;
  std::uint64_t outlier_first_line = 0;
  /// Without GMB_EstTime: the first INS_Attitude1 frame's capture time and time tag.
  std::optional<std::pair<std::uint64_t, std::uint32_t>> first_ins;

  void flag_outlier(std::size_t frame, std::uint64_t line) {
    outliers.push_back(frame);
    if (outlier_count++ == 0 || line < outlier_first_line) {
      outlier_first_line = line;
    }
  }

  enum class Decision { kUndecided, kNewClock, kOutlier };

  /// Whether pending.front() starts a new clock. Until the end of the input (`end`), only
  /// confirm_frames agreeing frames or one on the old clock decide; at the end, all of the
  /// rest must agree when fewer than confirm_frames are left.
  Decision look_ahead(bool end) {
    if (!scan) {
      scan.emplace(Scan{.times = LowestTimes(pending.front())});
    }
    const std::optional<std::int64_t> current =
        times ? std::optional<std::int64_t>(times->offset_us()) : std::nullopt;
    const std::size_t need =
        end ? std::min(rules.confirm_frames, pending.size()) : rules.confirm_frames;
    for (; scan->next < pending.size() && scan->agreeing < need; ++scan->next) {
      const Sample& s = pending[scan->next];
      if (current && agrees(s.d_us, *current, rules)) {
        return Decision::kOutlier;  // the old clock goes on: the first was an outlier
      }
      if (agrees(s.d_us, scan->times.offset_us(), rules)) {
        scan->times.add(s);
        ++scan->agreeing;
      }
    }
    if (scan->agreeing >= need) {
      return Decision::kNewClock;
    }
    return end ? Decision::kOutlier : Decision::kUndecided;
  }

  /// Decides the pending frames in order, as far as the input so far allows.
  void decide(bool end) {
    while (!pending.empty()) {
      const Sample x = pending.front();
      if (times && agrees(x.d_us, times->offset_us(), rules)) {
        times->add(x);
        segments.back().offset_us = times->offset_us();
        ++segments.back().est_frames;
      } else {
        const Decision d = look_ahead(end);
        if (d == Decision::kUndecided) {
          return;
        }
        if (d == Decision::kNewClock) {
          if (times) {
            segment_times.push_back(*times);
          }
          times = scan->times;
          segments.push_back({.first_frame = x.frame,
                              .first_line = x.line,
                              .offset_us = times->offset_us(),
                              .est_frames = 1});
        } else {
          flag_outlier(x.frame, x.line);
        }
      }
      pending.pop_front();
      scan.reset();
    }
  }

  /// After the last frame: a frame that joined a segment before its offset settled and lies
  /// early of it is on no segment's clock after all (a step time ahead of the truth). Such a
  /// frame is below its segment's offset, so among the segment's lowest times.
  void flag_early_frames() {
    segments.front().first_frame = 0;  // the frames before it are on its clock too
    std::vector<std::size_t> early;
    for (std::size_t g = 0; g < segments.size(); ++g) {
      ClockSegment& seg = segments[g];
      const std::span<const Sample> kept = segment_times[g].kept();
      for (std::size_t k = 0; k < kept.size(); ++k) {
        const Sample& x = kept[k];
        const bool seen = std::any_of(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(k),
                                      [&](const Sample& y) { return y.frame == x.frame; });
        if (seen || x.d_us >= seg.offset_us - rules.early_us ||
            segment_of(segments, x.frame) != g ||
            std::binary_search(outliers.begin(), outliers.end(), x.frame)) {
          continue;
        }
        early.push_back(x.frame);
        if (outlier_count++ == 0 || x.line < outlier_first_line) {
          outlier_first_line = x.line;
        }
        if (seg.est_frames > 0) {
          --seg.est_frames;
        }
      }
    }
    std::sort(early.begin(), early.end());
    std::vector<std::size_t> all;
    all.reserve(outliers.size() + early.size());
    std::merge(outliers.begin(), outliers.end(), early.begin(), early.end(),
               std::back_inserter(all));
    outliers = std::move(all);
  }
};

ClockFinder::ClockFinder(const ClockRules& rules) : s_(std::make_unique<State>()) {
  s_->rules = rules;
}
ClockFinder::~ClockFinder() = default;
ClockFinder::ClockFinder(ClockFinder&&) noexcept = default;
ClockFinder& ClockFinder::operator=(ClockFinder&&) noexcept = default;

void ClockFinder::add(const LoadedCapture::Frame& f, std::size_t index) {
  if (f.id == can::EstTime::kId) {
    can::EstTime t;
    if (unpack_checked(f, t)) {
      const auto d = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(f.time_us & 0xFFFF'FFFFU) - t.step_time_us);
      s_->pending.push_back({.frame = index, .line = f.line, .d_us = d});
      s_->decide(false);
    }
  } else if (f.id == can::InsAttitude1::kId && !s_->first_ins) {
    can::InsAttitude1 a;
    if (unpack_checked(f, a)) {
      s_->first_ins.emplace(f.time_us, a.time_tag_us);
    }
  }
}

std::vector<std::size_t> ClockFinder::finish(InputReport& report) {
  State& s = *s_;
  s.decide(true);
  report.clock_segments.clear();
  if (!s.segments.empty()) {
    s.segment_times.push_back(*s.times);
    s.flag_early_frames();
    report.clock_segments = s.segments;
    report.clock_offset_us = s.segments.front().offset_us;
    report.clock_source = "GMB_EstTime";
  } else if (s.first_ins) {
    const std::int32_t age = can::time_tag_age_us(s.first_ins->first, s.first_ins->second);
    const can::RxConfig rx;
    if (age <= static_cast<std::int32_t>(rx.max_age_us) &&
        age >= -static_cast<std::int32_t>(rx.max_future_us)) {
      report.clock_offset_us = 0;
      report.clock_source = "capture (INS time tags agree)";
    } else {
      report.clock_offset_us = age;  // the first INS frame taken as received on time
      report.clock_source = "INS time tag";
    }
  } else {
    report.clock_offset_us = 0;
    report.clock_source = "capture";
  }
  report.clock_outliers = s.outlier_count;
  report.clock_outlier_first_line = s.outlier_count > 0 ? s.outlier_first_line : 0;
  return s.outliers;
}

std::size_t ClockFinder::undecided() const { return s_->pending.size(); }

std::size_t ClockFinder::retained_bytes() const {
  const State& s = *s_;
  return s.pending.size() * sizeof(Sample) + s.segments.size() * sizeof(ClockSegment) +
         s.segment_times.size() * sizeof(LowestTimes) + s.outliers.size() * sizeof(std::size_t);
}

void find_clock_offset(LoadedCapture& c, const ClockRules& rules) {
  ClockFinder finder(rules);
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    c.frames[i].clock_outlier = false;
    finder.add(c.frames[i], i);
  }
  for (const std::size_t i : finder.finish(c.report)) {
    c.frames[i].clock_outlier = true;
  }
}

std::int64_t clock_offset_at(const InputReport& report, std::size_t index) {
  const std::vector<ClockSegment>& s = report.clock_segments;
  if (s.empty()) {
    return report.clock_offset_us;
  }
  return s[segment_of(s, index)].offset_us;
}

std::optional<std::int64_t> ClockCursor::at(std::size_t index) {
  while (outlier_ < outliers_.size() && outliers_[outlier_] < index) {
    ++outlier_;
  }
  if (outlier_ < outliers_.size() && outliers_[outlier_] == index) {
    return std::nullopt;
  }
  const std::vector<ClockSegment>& s = report_.clock_segments;
  if (s.empty()) {
    return report_.clock_offset_us;
  }
  while (segment_ + 1 < s.size() && s[segment_ + 1].first_frame <= index) {
    ++segment_;
  }
  return s[segment_].offset_us;
}

}  // namespace gimbal::replay
