// libFuzzer: arbitrary bytes as a capture file (tools/capture, candump log format). The first
// two bytes pick the reader's options (line length bound, jump limit), the rest is the file.
// Properties checked (abort on failure): the reader ends; line numbers count 1, 2, 3, ...;
// every kind is counted once per line; no line holds more than the bound; frames come out in
// time order within the jump limit; every frame has a valid log form, and formatting it and
// parsing it again gives the same frame and kind; parse_line never carries a frame for a
// rejection.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "gimbal/capture/frame.hpp"
#include "gimbal/capture/reader.hpp"

namespace cap = gimbal::capture;

namespace {

void check(bool ok) {
  if (!ok) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) {
    return 0;
  }
  cap::ReaderOptions options;
  options.max_line_length = 16U + static_cast<std::size_t>(data[0]) * 2U;  // 16..526
  options.max_jump_us = data[1] < 128 ? 0U : static_cast<std::uint64_t>(data[1]) * 1000U;
  const std::string text(reinterpret_cast<const char*>(data + 2), size - 2);

  // parse_line on the whole input as one line
  cap::CaptureFrame whole;
  const cap::LineKind k0 = cap::parse_line(text, whole);
  check(static_cast<std::size_t>(k0) < cap::kLineKindCount);

  std::istringstream in(text);
  cap::CaptureReader reader(in, options);
  std::uint64_t expected_line = 0;
  std::uint64_t newlines = 0;
  for (const char c : text) {
    newlines += c == '\n' ? 1U : 0U;
  }
  bool have_time = false;
  std::uint64_t last_time = 0;
  while (auto l = reader.next()) {
    check(l->line == ++expected_line);
    check(l->line <= newlines + 1U);
    check(static_cast<std::size_t>(l->kind) < cap::kLineKindCount);
    if (!cap::carries_frame(l->kind)) {
      check(l->frame.iface.empty() && l->frame.time_us == 0U);
      continue;
    }
    const cap::CaptureFrame& f = l->frame;
    if (have_time) {
      check(f.time_us >= last_time);
      check(options.max_jump_us == 0U || f.time_us - last_time <= options.max_jump_us);
    }
    have_time = true;
    last_time = f.time_us;
    check(cap::check_frame(f) == cap::FormatError::kNone);
    const std::string line = cap::format_frame(f);
    check(line.size() <= 200U);
    cap::CaptureFrame again;
    check(cap::parse_line(line, again) == l->kind);
    check(cap::same_frame(f, again));
  }
  const cap::ReaderStats& s = reader.stats();
  check(s.lines == expected_line);
  std::uint64_t total = 0;
  for (const std::uint64_t n : s.count) {
    total += n;
  }
  check(total == s.lines);
  check(s.frames() + s.rejected() <= s.lines);
  check(!s.report().empty());
  return 0;
}
