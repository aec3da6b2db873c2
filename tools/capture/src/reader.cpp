#include "gimbal/capture/reader.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <limits>
#include <optional>
#include <streambuf>
#include <string>
#include <string_view>

#include "gimbal/capture/frame.hpp"

namespace gimbal::capture {

namespace {

constexpr std::size_t kMaxSecondDigits = 12;
constexpr std::size_t kMicroDigits = 6;
constexpr std::size_t kMaxFields = 4;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// asc2nibble of can-utils' lib.c: 0..15, or 16 for anything else (a table: the reader reads
/// every capture twice for a streaming replay).
constexpr std::array<std::uint8_t, 256> kNibble = [] {
  std::array<std::uint8_t, 256> t{};
  for (unsigned c = 0; c < 256; ++c) {
    t[c] = c >= '0' && c <= '9'   ? static_cast<std::uint8_t>(c - '0')
           : c >= 'A' && c <= 'F' ? static_cast<std::uint8_t>(c - 'A' + 10)
           : c >= 'a' && c <= 'f' ? static_cast<std::uint8_t>(c - 'a' + 10)
                                  : std::uint8_t{16};
  }
  return t;
}();

unsigned nibble(char c) { return kNibble[static_cast<unsigned char>(c)]; }

/// Per byte: kNotTextByte (not printable ASCII, tab or CR), kSpaceByte (space, tab, CR).
constexpr std::uint8_t kNotTextByte = 1;
constexpr std::uint8_t kSpaceByte = 2;
constexpr std::array<std::uint8_t, 256> kByteClass = [] {
  std::array<std::uint8_t, 256> t{};
  for (unsigned u = 0; u < 256; ++u) {
    const bool not_text = u != '\t' && u != '\r' && (u < 0x20U || u >= 0x7FU);
    const bool space = u == ' ' || u == '\t' || u == '\r';
    t[u] = static_cast<std::uint8_t>((not_text ? kNotTextByte : 0U) | (space ? kSpaceByte : 0U));
  }
  return t;
}();

bool parse_timestamp(std::string_view s, std::uint64_t& time_us) {
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') {
    return false;
  }
  s = s.substr(1, s.size() - 2);
  const std::size_t dot = s.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot > kMaxSecondDigits ||
      s.size() - dot - 1 != kMicroDigits) {
    return false;
  }
  std::uint64_t sec = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (!is_digit(s[i])) {
      return false;
    }
    sec = sec * 10U + static_cast<std::uint64_t>(s[i] - '0');
  }
  std::uint64_t usec = 0;
  for (std::size_t i = dot + 1; i < s.size(); ++i) {
    if (!is_digit(s[i])) {
      return false;
    }
    usec = usec * 10U + static_cast<std::uint64_t>(s[i] - '0');
  }
  time_us = sec * 1'000'000U + usec;  // sec < 10^12: no overflow
  return true;
}

/// The data part after `#` (classic) or after `##<flags>` (CAN FD), as lib.c's
/// parse_canframe reads it: an optional '.' before each byte, two hex digits per byte; after
/// exactly 8 classic bytes an optional `_<raw dlc 9..F>`. Stricter than lib.c where lib.c
/// silently drops input: more bytes than fit and a malformed `_` suffix are rejected.
LineKind parse_data(std::string_view d, bool fd, CaptureFrame& f) {
  const std::size_t max_len = fd ? 64U : 8U;
  std::size_t idx = 0;
  std::size_t len = 0;
  for (;;) {
    if (idx < d.size() && d[idx] == '.') {
      ++idx;
    }
    if (idx >= d.size()) {
      break;
    }
    if (d[idx] == '_' && !fd) {
      // len8_dlc: only after exactly 8 bytes, one hex digit 9..F, and nothing after it
      if (len != 8U || d.size() - idx != 2U) {
        return LineKind::kBadDlc;
      }
      const unsigned raw = nibble(d[idx + 1]);
      if (raw < 9U || raw > 15U) {
        return LineKind::kBadDlc;
      }
      f.len8_dlc = static_cast<std::uint8_t>(raw);
      break;
    }
    if (len == max_len) {
      return LineKind::kDataTooLong;
    }
    const unsigned hi = nibble(d[idx]);
    if (hi > 15U) {
      return LineKind::kBadHex;
    }
    if (idx + 1 >= d.size()) {
      return LineKind::kOddDataDigits;
    }
    const unsigned lo = nibble(d[idx + 1]);
    if (lo > 15U) {
      return d[idx + 1] == '.' || d[idx + 1] == '_' ? LineKind::kOddDataDigits : LineKind::kBadHex;
    }
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    idx += 2;
  }
  f.dlc = static_cast<std::uint8_t>(len);
  return LineKind::kDataFrame;
}

LineKind parse_frame_field(std::string_view s, CaptureFrame& f) {
  const std::size_t hash = s.find('#');
  if (hash == std::string_view::npos) {
    return LineKind::kNotCaptureLine;
  }
  if (hash != 3 && hash != 8) {
    return LineKind::kBadId;
  }
  std::uint32_t raw = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const unsigned n = nibble(s[i]);
    if (n > 15U) {
      return LineKind::kBadId;
    }
    raw = (raw << 4) | n;
  }
  if (hash == 3) {
    if (raw > kCanSffMask) {
      return LineKind::kBadId;
    }
    f.id = raw;
  } else if ((raw & kCanErrFlag) != 0U) {
    if ((raw & (kCanEffFlag | kCanRtrFlag)) != 0U) {
      return LineKind::kBadId;
    }
    f.error = true;
    f.id = raw & kCanEffMask;
  } else {
    if ((raw & (kCanEffFlag | kCanRtrFlag)) != 0U) {
      return LineKind::kBadId;  // candump masks these out; lib.c would turn them into flags
    }
    f.extended = true;
    f.id = raw;
  }
  const std::string_view rest = s.substr(hash + 1);
  if (!rest.empty() && (rest.front() == 'R' || rest.front() == 'r')) {
    if (f.error) {
      return LineKind::kNotCaptureLine;  // there are no remote error frames
    }
    f.remote = true;
    if (rest.size() >= 2) {
      const unsigned dlc = nibble(rest[1]);
      if (dlc > 8U) {
        return LineKind::kBadDlc;
      }
      f.dlc = static_cast<std::uint8_t>(dlc);
      if (rest.size() > 2) {
        const unsigned raw_dlc = rest.size() == 4 && rest[2] == '_' ? nibble(rest[3]) : 0U;
        if (dlc != 8U || raw_dlc < 9U || raw_dlc > 15U) {
          return LineKind::kBadDlc;
        }
        f.len8_dlc = static_cast<std::uint8_t>(raw_dlc);
      }
    }
    return LineKind::kRemoteFrame;
  }
  if (!rest.empty() && rest.front() == '#') {
    if (f.error) {
      return LineKind::kNotCaptureLine;
    }
    f.fd = true;
    if (rest.size() < 2 || nibble(rest[1]) > 15U) {
      return LineKind::kBadHex;  // the flags nibble is missing or not hex
    }
    f.fd_flags = static_cast<std::uint8_t>(nibble(rest[1]));
    const LineKind k = parse_data(rest.substr(2), true, f);
    return k == LineKind::kDataFrame ? LineKind::kCanFdFrame : k;
  }
  const LineKind k = parse_data(rest, false, f);
  if (k == LineKind::kDataFrame && f.error) {
    return LineKind::kErrorFrame;
  }
  return k;
}

}  // namespace

LineKind parse_line(std::string_view text, CaptureFrame& f) {
  f = CaptureFrame{};
  // Any byte not text, and whether all are spaces, in one branch-free pass.
  std::uint8_t any = 0;
  std::uint8_t all = kSpaceByte;
  for (const char c : text) {
    const std::uint8_t k = kByteClass[static_cast<unsigned char>(c)];
    any |= k;
    all &= k;
  }
  if ((any & kNotTextByte) != 0U) {
    return LineKind::kNotText;
  }
  if ((all & kSpaceByte) != 0U) {
    return LineKind::kEmpty;
  }
  if (text.front() != '(') {
    return LineKind::kComment;  // canplayer: buf[0] != '(' is a comment
  }
  std::array<std::string_view, kMaxFields> field{};
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) {
      ++i;
    }
    if (i >= text.size()) {
      break;
    }
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) {
      ++i;
    }
    if (n == kMaxFields) {
      return LineKind::kNotCaptureLine;
    }
    field[n++] = text.substr(start, i - start);
  }
  if (n == 4) {
    const std::string_view d = field[3];
    if (d == "R" || d == "r") {
      f.direction = Direction::kRx;
    } else if (d == "T" || d == "t") {
      f.direction = Direction::kTx;
    } else {
      return LineKind::kNotCaptureLine;
    }
  } else if (n != 3) {
    return LineKind::kNotCaptureLine;
  }
  if (!parse_timestamp(field[0], f.time_us)) {
    return LineKind::kBadTimestamp;
  }
  if (field[1].size() > kMaxIfaceLength) {
    return LineKind::kBadInterface;
  }
  f.iface.assign(field[1]);
  return parse_frame_field(field[2], f);
}

std::string_view to_string(LineKind k) {
  switch (k) {
    case LineKind::kDataFrame:
      return "data frame";
    case LineKind::kRemoteFrame:
      return "remote frame";
    case LineKind::kErrorFrame:
      return "error frame";
    case LineKind::kCanFdFrame:
      return "CAN FD frame";
    case LineKind::kEmpty:
      return "empty line";
    case LineKind::kComment:
      return "comment";
    case LineKind::kOverlongLine:
      return "over-long line";
    case LineKind::kTruncatedLine:
      return "truncated line";
    case LineKind::kNotText:
      return "not text";
    case LineKind::kNotCaptureLine:
      return "not a capture line";
    case LineKind::kBadTimestamp:
      return "bad timestamp";
    case LineKind::kBadInterface:
      return "bad interface name";
    case LineKind::kBadId:
      return "bad identifier";
    case LineKind::kBadHex:
      return "bad hex";
    case LineKind::kOddDataDigits:
      return "odd number of data digits";
    case LineKind::kDataTooLong:
      return "data longer than 8 bytes";
    case LineKind::kBadDlc:
      return "bad DLC";
    case LineKind::kTimestampBackwards:
      return "timestamp backwards";
    case LineKind::kTimestampJump:
      return "timestamp jump";
  }
  return "?";
}

std::uint64_t ReaderStats::frames() const {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < kLineKindCount; ++k) {
    n += carries_frame(static_cast<LineKind>(k)) ? count[k] : 0U;
  }
  return n;
}

std::uint64_t ReaderStats::rejected() const {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < kLineKindCount; ++k) {
    n += is_rejection(static_cast<LineKind>(k)) ? count[k] : 0U;
  }
  return n;
}

std::string ReaderStats::report() const {
  std::string s = std::to_string(lines) + " lines, " + std::to_string(frames()) + " frames, " +
                  std::to_string(rejected()) + " rejected\n";
  for (std::size_t k = 0; k < kLineKindCount; ++k) {
    if (count[k] == 0U) {
      continue;
    }
    s += "  ";
    s += to_string(static_cast<LineKind>(k));
    s += ": " + std::to_string(count[k]) + " (first at line " + std::to_string(first_line[k]) +
         ")\n";
  }
  return s;
}

CaptureReader::CaptureReader(std::istream& in, ReaderOptions options) : in_(in), options_(options) {
  buffer_.reserve(options_.max_line_length);
}

std::optional<CaptureLine> CaptureReader::next() {
  // istream::getline finds the newline in the stream's buffer (memchr), not a character at a
  // time: the replay reads a capture twice (docs/tools/replay.md, "Streaming"). At most
  // max_line_length characters are stored; a longer line sets failbit with the rest unread.
  if (in_.rdbuf() == nullptr) {
    return std::nullopt;
  }
  in_.clear();  // the reader owns the stream's state: only its buffer counts, as for sbumpc()
  buffer_.resize(options_.max_line_length + 1);
  in_.getline(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  const std::streamsize got = in_.gcount();
  bool newline = false;
  bool overlong = false;
  if (in_.eof()) {
    in_.clear(in_.rdstate() & ~std::ios::failbit);  // a last line without its newline
  } else if (in_.fail()) {
    overlong = true;  // max_line_length characters stored, more follow
    in_.clear();
    in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');  // to its newline
    newline = true;
  } else {
    newline = true;  // the newline was extracted and counted
  }
  if (got == 0 && !overlong) {
    return std::nullopt;
  }
  const std::size_t stored = static_cast<std::size_t>(got) - (newline && !overlong ? 1U : 0U);
  buffer_.resize(stored);
  CaptureLine out;
  out.line = ++line_;
  if (overlong) {
    out.kind = LineKind::kOverlongLine;
  } else if (!newline) {
    out.kind = LineKind::kTruncatedLine;
  } else {
    out.kind = parse_line(buffer_, out.frame);
    if (carries_frame(out.kind)) {
      const std::uint64_t t = out.frame.time_us;
      if (last_time_us_ && t < *last_time_us_) {
        out.kind = LineKind::kTimestampBackwards;
      } else if (last_time_us_ && options_.max_jump_us != 0U &&
                 t - *last_time_us_ > options_.max_jump_us) {
        out.kind = LineKind::kTimestampJump;
      } else {
        last_time_us_ = t;
      }
    }
  }
  if (!carries_frame(out.kind)) {
    out.frame = CaptureFrame{};
  }
  const auto k = static_cast<std::size_t>(out.kind);
  ++stats_.lines;
  ++stats_.count[k];
  if (stats_.first_line[k] == 0U) {
    stats_.first_line[k] = out.line;
  }
  return out;
}

std::optional<CaptureLine> CaptureReader::next_data_frame() {
  for (;;) {
    std::optional<CaptureLine> l = next();
    if (!l || l->kind == LineKind::kDataFrame) {
      return l;
    }
  }
}

}  // namespace gimbal::capture
