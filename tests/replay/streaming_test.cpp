// The streaming replay (docs/tools/replay.md, "Streaming"): scan_capture() (pass 1) and
// replay_estimator_stream() (pass 2) give the in-memory replay's states, byte for byte, however
// the input arrives (one byte at a time, odd chunks, all at once); the streaming clock finder
// decides as the batch rules did (a copy of them here, on random clocks with steps, outliers and
// frames ahead); what the replay keeps does not grow with the capture (the heap in use during
// the replay, measured at every step, for a 4 s and a 16 s capture); the golden comparison row
// by row says what the whole-file comparison says; a capture changed between the two readings
// is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <expected>
#include <fstream>
#include <malloc.h>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "gimbal/capture/recorder.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/lockstep/firmware_loop.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "gimbal/replay/state_history.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

/// A stream that hands its text out `chunk` bytes at a time (each underflow), as a pipe or a
/// file read in blocks would.
class ChunkedBuf : public std::streambuf {
 public:
  ChunkedBuf(const std::string& text, std::size_t chunk) : text_(text), chunk_(chunk) {}

 protected:
  int_type underflow() override {
    if (pos_ >= text_.size()) {
      return traits_type::eof();
    }
    const std::size_t n = std::min(chunk_, text_.size() - pos_);
    char* b = const_cast<char*>(text_.data()) + pos_;  // NOLINT: read-only get area
    setg(b, b, b + n);
    pos_ += n;
    return traits_type::to_int_type(*b);
  }

 private:
  const std::string& text_;
  std::size_t chunk_;
  std::size_t pos_ = 0;
};

std::string file_text(const std::string& name) {
  std::ifstream f(kData + "/" + name, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Streamed {
  CaptureScan scan;
  std::expected<EstimatorReplayResult, std::string> result;
  std::vector<StateRecord> states;
  std::vector<RecordedEstimate> recorded;
};

Streamed stream_replay(const std::string& text, std::size_t chunk) {
  ChunkedBuf b1(text, chunk);
  std::istream in1(&b1);
  Streamed s{.scan = scan_capture(in1),
             .result = std::unexpected(std::string("not run")),
             .states = {},
             .recorded = {}};
  ChunkedBuf b2(text, chunk);
  std::istream in2(&b2);
  s.result = replay_estimator_stream(
      in2, s.scan, default_firmware_config(),
      {.state = [&](const StateRecord& r) { s.states.push_back(r); },
       .recorded = [&](const RecordedEstimate& e) { s.recorded.push_back(e); }});
  return s;
}

bool same_recorded(const std::vector<RecordedEstimate>& a, const std::vector<RecordedEstimate>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const RecordedEstimate& x, const RecordedEstimate& y) {
                      return x.t_s == y.t_s && x.bias_deg_h[0] == y.bias_deg_h[0] &&
                             x.bias_deg_h[1] == y.bias_deg_h[1] &&
                             x.bias_deg_h[2] == y.bias_deg_h[2];
                    });
}

TEST(StreamingReplay, AnyChunkingGivesTheInMemoryReplayByteForByte) {
  for (const char* name : {"paper_seed1_10s.log", "damaged_paper_4s.log"}) {
    const std::string text = file_text(name);
    ASSERT_FALSE(text.empty()) << name;
    LoadedCapture c = load_text(text);
    auto want = replay_estimator(c, default_firmware_config());
    ASSERT_TRUE(want) << want.error();
    const std::string want_states = states_csv(want->states);
    for (const std::size_t chunk :
         {std::size_t{1}, std::size_t{7}, std::size_t{4096}, text.size()}) {
      Streamed s = stream_replay(text, chunk);
      ASSERT_TRUE(s.result) << name << " chunk " << chunk << ": " << s.result.error();
      const EstimatorReplayResult& r = *s.result;
      EXPECT_TRUE(r.states.empty());  // handed to the sinks, not kept
      EXPECT_EQ(states_csv(s.states), want_states) << name << " chunk " << chunk;
      EXPECT_TRUE(same_recorded(s.recorded, want->recorded)) << name;
      EXPECT_EQ(r.recorded_frames, want->recorded.size());
      EXPECT_EQ(s.scan.report.text(), c.report.text()) << name << " chunk " << chunk;
      EXPECT_EQ(s.scan.header.values, c.header.values);
      EXPECT_EQ(r.steps, want->steps);
      EXPECT_EQ(r.incomplete_steps, want->incomplete_steps);
      EXPECT_EQ(r.fused, want->fused);
      EXPECT_EQ(r.gated, want->gated);
      EXPECT_EQ(r.fused_agree, want->fused_agree);
      EXPECT_EQ(r.vs_recorded_count, want->vs_recorded_count);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r.vs_recorded_rms_deg_h[i], want->vs_recorded_rms_deg_h[i]);
      }
      ASSERT_TRUE(r.last_state);
      EXPECT_EQ(r.last_state->step_time_us, want->states.back().step_time_us);
      EXPECT_EQ(r.problems, want->problems);
    }
  }
}

TEST(StreamingReplay, AClockStepAndOutliersStreamAsTheyLoad) {
  // The 10-s capture with its clock stepped 5 s forward half-way and one GMB_EstTime frame
  // 10 minutes ahead: segments and outliers found in pass 1, applied in pass 2.
  LoadedCapture c = load_file("paper_seed1_10s.log");
  for (std::size_t i = c.frames.size() / 2; i < c.frames.size(); ++i) {
    c.frames[i].time_us += 5'000'000U;
  }
  std::size_t seen = 0;
  for (LoadedCapture::Frame& f : c.frames) {
    can::EstTime t;
    if (decode(f, t) && seen++ == 300) {
      t.step_time_us += 600'000'000U;
      encode_into(f, t);
    }
  }
  const std::string text = capture_text(c);
  LoadedCapture loaded = load_text(text);
  ASSERT_EQ(loaded.report.clock_segments.size(), 2U);
  ASSERT_EQ(loaded.report.clock_outliers, 1U);
  auto want = replay_estimator(loaded, default_firmware_config());
  ASSERT_TRUE(want) << want.error();
  Streamed s = stream_replay(text, 333);
  ASSERT_TRUE(s.result) << s.result.error();
  EXPECT_EQ(s.scan.report.text(), loaded.report.text());
  EXPECT_EQ(s.scan.clock_outlier_frames.size(), 1U);
  EXPECT_EQ(states_csv(s.states), states_csv(want->states));
}

TEST(StreamingReplay, ACaptureThatChangedBetweenTheReadingsIsRefused) {
  const std::string text = file_text("paper_seed1_10s.log");
  std::istringstream in1(text);
  CaptureScan scan = scan_capture(in1);
  std::istringstream in2(text.substr(0, text.size() / 2));
  auto r = replay_estimator_stream(in2, scan, default_firmware_config());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("changed between its two readings"), std::string::npos) << r.error();
}

TEST(StreamingReplay, TheGoldenComparisonRowByRowSaysWhatTheWholeFileSays) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r);
  const std::string actual = history_csv(r->states, 0.1);
  std::string changed = actual;
  changed[changed.find('\n', changed.size() / 2) + 1] = '9';  // one row's time
  const std::string shorter = actual.substr(0, actual.rfind('\n', actual.size() - 2) + 1);
  for (const std::string& golden : {actual, changed, shorter, std::string("not,a,history\n")}) {
    HistoryComparer cmp(golden);
    HistorySampler sampler(0.1);
    for (const StateRecord& s : r->states) {
      if (sampler.take(s)) {
        std::string row;
        append_history_csv_row(row, s);
        row.pop_back();
        cmp.row(row);
      }
    }
    const HistoryDiff a = cmp.finish();
    const HistoryDiff b = compare_history(golden, actual);
    EXPECT_EQ(a.same, b.same);
    EXPECT_EQ(a.rows_compared, b.rows_compared);
    EXPECT_EQ(a.message, b.message);
  }
  EXPECT_TRUE(compare_history(actual, actual).same);
  EXPECT_FALSE(compare_history(changed, actual).same);
}

// The batch clock rules as find_clock_offset() applied them before it streamed (one pass over
// every GMB_EstTime frame held in memory, with look-ahead): the reference the streaming
// ClockFinder must agree with.
namespace batch {

struct Sample {
  std::size_t frame = 0;
  std::uint64_t line = 0;
  std::int64_t d_us = 0;
};

bool agrees(std::int64_t d, std::int64_t off, const ClockRules& r) {
  return d >= off - r.early_us && d <= off + r.late_us;
}

class Lowest {
 public:
  explicit Lowest(std::int64_t first) { add(first); }
  void add(std::int64_t d) {
    std::size_t i = n_ < 3 ? n_++ : 3;
    if (i == 3) {
      if (d >= v_[2]) {
        return;
      }
      i = 2;
    }
    for (; i > 0 && v_[i - 1] > d; --i) {
      v_[i] = v_[i - 1];
    }
    v_[i] = d;
  }
  [[nodiscard]] std::int64_t offset() const { return v_[n_ - 1]; }

 private:
  std::array<std::int64_t, 3> v_{};
  std::size_t n_ = 0;
};

std::optional<Lowest> confirmed(const std::vector<Sample>& s, std::size_t i,
                                std::optional<std::int64_t> current, const ClockRules& r) {
  const std::size_t need = std::min(r.confirm_frames, s.size() - i);
  Lowest t(s[i].d_us);
  std::size_t agreeing = 1;
  for (std::size_t j = i + 1; j < s.size() && agreeing < need; ++j) {
    if (current && agrees(s[j].d_us, *current, r)) {
      break;
    }
    if (agrees(s[j].d_us, t.offset(), r)) {
      t.add(s[j].d_us);
      ++agreeing;
    }
  }
  if (agreeing < need) {
    return std::nullopt;
  }
  return t;
}

struct Result {
  std::vector<ClockSegment> segments;
  std::vector<std::size_t> outliers;  // sorted
  std::uint64_t first_line = 0;
};

Result run(const std::vector<Sample>& s, const ClockRules& r) {
  Result out;
  std::vector<bool> outlier(s.size(), false);
  auto flag = [&](std::size_t k) {
    outlier[k] = true;
    if (out.outliers.empty() || s[k].line < out.first_line) {
      out.first_line = s[k].line;
    }
    out.outliers.push_back(s[k].frame);
  };
  std::optional<Lowest> times;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (times && agrees(s[i].d_us, times->offset(), r)) {
      times->add(s[i].d_us);
      out.segments.back().offset_us = times->offset();
      ++out.segments.back().est_frames;
      continue;
    }
    std::optional<std::int64_t> current;
    if (times) {
      current = times->offset();
    }
    if (auto found = confirmed(s, i, current, r)) {
      times = found;
      out.segments.push_back({.first_frame = s[i].frame,
                              .first_line = s[i].line,
                              .offset_us = times->offset(),
                              .est_frames = 1});
      continue;
    }
    flag(i);
  }
  if (out.segments.empty()) {
    return out;
  }
  out.segments.front().first_frame = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::size_t g = 0;
    while (g + 1 < out.segments.size() && out.segments[g + 1].first_frame <= s[k].frame) {
      ++g;
    }
    if (!outlier[k] && s[k].d_us < out.segments[g].offset_us - r.early_us) {
      flag(k);
      if (out.segments[g].est_frames > 0) {
        --out.segments[g].est_frames;
      }
    }
  }
  std::sort(out.outliers.begin(), out.outliers.end());
  return out;
}

}  // namespace batch

/// A GMB_EstTime frame with capture - step time `d_us`, at capture time `t_us`.
LoadedCapture::Frame est_time_frame(std::uint64_t t_us, std::int64_t d_us, std::uint32_t step,
                                    std::uint64_t line) {
  can::EstTime m;
  m.step = step & 0xFU;
  m.step_time_us = static_cast<std::uint32_t>(static_cast<std::int64_t>(t_us) - d_us);
  m.step_dt_us = 5000;
  const can::RawFrame r = can::encode(m, static_cast<std::uint8_t>(step % 15U));
  LoadedCapture::Frame f;
  f.time_us = t_us;
  f.line = line;
  f.id = can::EstTime::kId;
  f.dlc = r.dlc;
  std::copy_n(r.data.begin(), 8, f.data.begin());
  return f;
}

TEST(ClockFinder, DecidesAsTheBatchRulesDidOnRandomClocks) {
  std::mt19937_64 rng(20261224);
  const ClockRules rules;
  std::size_t with_steps = 0;
  std::size_t with_outliers = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // A clock that steps now and then (seconds, or tens of ms: near early_us), frames sent
    // 0..3 ms after their step, some late (up to 1.2 s), some ahead, some anywhere.
    const std::size_t n = 1 + rng() % 120;
    std::int64_t base = static_cast<std::int64_t>(rng() % 2'000'000'000ULL) - 1'000'000'000;
    LoadedCapture c;
    std::vector<batch::Sample> samples;
    std::uint64_t t = 1'000'000'000ULL + rng() % 1'000'000'000ULL;
    for (std::size_t i = 0; i < n; ++i) {
      const auto roll = static_cast<unsigned>(rng() % 100);
      if (roll < 4) {
        base += (rng() % 2 == 0 ? 1 : -1) *
                static_cast<std::int64_t>(rng() % 2 == 0 ? 5'000'000 : 15'000 + rng() % 30'000);
      }
      std::int64_t d = base + static_cast<std::int64_t>(rng() % 3000);
      const auto kind = static_cast<unsigned>(rng() % 100);
      if (kind < 3) {
        d = base + 500'000 + static_cast<std::int64_t>(rng() % 700'000);  // late, maybe too late
      } else if (kind < 6) {
        d = base - 10'000 - static_cast<std::int64_t>(rng() % 30'000);  // ahead
      } else if (kind < 8) {
        d = static_cast<std::int64_t>(rng() % 4'000'000'000ULL) - 2'000'000'000;  // anywhere
      }
      d = static_cast<std::int32_t>(static_cast<std::uint32_t>(d));  // as the frames carry it
      t += 5000;
      // Other frames between them: the indices are not the samples'.
      const std::size_t gap = rng() % 3;
      for (std::size_t k = 0; k < gap; ++k) {
        LoadedCapture::Frame other;
        other.id = can::EstDtg::kId;
        other.time_us = t;
        other.line = c.frames.size() + 1;
        c.frames.push_back(other);
      }
      const std::uint64_t line = c.frames.size() + 1;
      samples.push_back({.frame = c.frames.size(), .line = line, .d_us = d});
      c.frames.push_back(est_time_frame(t, d, static_cast<std::uint32_t>(i), line));
    }
    find_clock_offset(c, rules);
    const batch::Result want = batch::run(samples, rules);
    std::vector<std::size_t> got_outliers;
    for (std::size_t i = 0; i < c.frames.size(); ++i) {
      if (c.frames[i].clock_outlier) {
        got_outliers.push_back(i);
      }
    }
    ASSERT_EQ(c.report.clock_segments.size(), want.segments.size()) << "trial " << trial;
    for (std::size_t g = 0; g < want.segments.size(); ++g) {
      const ClockSegment& a = c.report.clock_segments[g];
      const ClockSegment& b = want.segments[g];
      ASSERT_EQ(a.first_frame, b.first_frame) << "trial " << trial << " segment " << g;
      ASSERT_EQ(a.first_line, b.first_line) << "trial " << trial << " segment " << g;
      ASSERT_EQ(a.offset_us, b.offset_us) << "trial " << trial << " segment " << g;
      ASSERT_EQ(a.est_frames, b.est_frames) << "trial " << trial << " segment " << g;
    }
    ASSERT_EQ(got_outliers, want.outliers) << "trial " << trial;
    ASSERT_EQ(c.report.clock_outliers, want.outliers.size()) << "trial " << trial;
    if (!want.outliers.empty()) {
      ASSERT_EQ(c.report.clock_outlier_first_line, want.first_line) << "trial " << trial;
    }
    with_steps += want.segments.size() > 1 ? 1U : 0U;
    with_outliers += want.outliers.empty() ? 0U : 1U;
  }
  // The trials did exercise steps and outliers.
  EXPECT_GT(with_steps, 300U);
  EXPECT_GT(with_outliers, 300U);
}

TEST(ClockFinder, WhatItKeepsDoesNotGrowWithTheFrames) {
  ClockFinder finder;
  std::size_t most = 0;
  std::size_t bytes_at_1000 = 0;
  for (std::size_t i = 0; i < 200'000; ++i) {
    const std::uint64_t t = 1'000'000 + i * 5000;
    finder.add(est_time_frame(t, 123'000 + static_cast<std::int64_t>(i % 7) * 100,
                              static_cast<std::uint32_t>(i), i + 1),
               i);
    most = std::max(most, finder.undecided());
    if (i == 1000) {
      bytes_at_1000 = finder.retained_bytes();
    }
  }
  // The first clock needs confirm_frames frames; after that each frame is decided at once.
  EXPECT_LE(most, ClockRules{}.confirm_frames);
  EXPECT_EQ(finder.retained_bytes(), bytes_at_1000);
  InputReport report;
  EXPECT_TRUE(finder.finish(report).empty());
  EXPECT_EQ(report.clock_offset_us, 123'000);
  EXPECT_EQ(report.clock_segments.size(), 1U);
}

/// A capture of the paper scenario through the firmware in lock-step (as gimbal-sim --record).
std::string lockstep_capture(double duration_s) {
  sim::SimConfig config = sim::default_config();
  config.scenario.duration_s = duration_s;
  auto queue = std::make_unique<fw::RecordQueue>();
  std::ostringstream text;
  capture::CaptureRecorder recorder(text, "can0", *queue);
  sim::lockstep::CanRecording rec;
  rec.queue = queue.get();
  rec.after_tick = [&](const sim::lockstep::SimBoard&) { (void)recorder.drain(); };
  auto run = sim::lockstep::run_closed_loop_through_firmware(config, {}, {}, {}, rec);
  EXPECT_TRUE(run) << run.error();
  recorder.stop();
  return text.str();
}

/// The heap in use (glibc's count of allocated bytes, mmapped blocks included).
std::int64_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<std::int64_t>(m.uordblks + m.hblkhd);  // small blocks and mmapped ones
}

/// The most heap in use beyond what was in use before, at every step of a streaming replay.
std::int64_t streaming_peak(const std::string& text, std::uint64_t& steps) {
  const std::int64_t before = heap_in_use();
  ChunkedBuf b1(text, 1U << 16);  // reads `text` in place (an istringstream copies it)
  std::istream in1(&b1);
  CaptureScan scan = scan_capture(in1);
  ChunkedBuf b2(text, 1U << 16);
  std::istream in2(&b2);
  std::int64_t peak = heap_in_use() - before;
  auto r = replay_estimator_stream(
      in2, scan, default_firmware_config(),
      {.state = [&](const StateRecord&) { peak = std::max(peak, heap_in_use() - before); },
       .recorded = {}});
  EXPECT_TRUE(r) << r.error();
  steps = r ? r->steps : 0;
  return peak;
}

TEST(StreamingReplay, WhatItKeepsDoesNotGrowWithTheCapture) {
  const std::string short_text = lockstep_capture(4.0);
  const std::string long_text = lockstep_capture(16.0);
  // The instrument sees a replay that holds the capture (the in-memory one): its frames.
  const std::int64_t before = heap_in_use();
  std::istringstream in(long_text);
  const LoadedCapture held = load_capture(in);
  const std::int64_t held_bytes = heap_in_use() - before;
  if (held_bytes < 1'000'000) {
    GTEST_SKIP() << "mallinfo2 does not see this build's allocator (a sanitizer build)";
  }
  std::uint64_t short_steps = 0;
  std::uint64_t long_steps = 0;
  const std::int64_t short_peak = streaming_peak(short_text, short_steps);
  const std::int64_t long_peak = streaming_peak(long_text, long_steps);
  RecordProperty("short_peak_bytes", std::to_string(short_peak));
  RecordProperty("long_peak_bytes", std::to_string(long_peak));
  RecordProperty("held_bytes", std::to_string(held_bytes));
  EXPECT_GE(long_steps, 3 * short_steps);
  // Four times the capture, the same memory: within 64 KiB (allocator noise), where holding
  // the long capture's frames takes more than a megabyte.
  EXPECT_LT(long_peak - short_peak, 64 * 1024)
      << "short " << short_peak << " B, long " << long_peak << " B (held: " << held_bytes
      << " B for " << held.frames.size() << " frames)";
  EXPECT_LT(long_peak, 512 * 1024);
}

}  // namespace
}  // namespace gimbal::replay
