#include "gimbal/capture/metadata.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace gimbal::capture {

namespace {

constexpr std::size_t kMaxLine = 4096;
constexpr std::string_view kTag = "gimbal:";

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

bool key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
}

bool printable(char c) { return c > ' ' && c < 0x7F; }

std::string_view trim_front(std::string_view s) {
  while (!s.empty() && blank(s.front())) {
    s.remove_prefix(1);
  }
  return s;
}

}  // namespace

std::string metadata_path(std::string_view capture_path) {
  std::string p(capture_path);
  p += ".meta";
  return p;
}

bool parse_metadata_pairs(std::string_view line, std::map<std::string, std::string>& values) {
  std::map<std::string, std::string> found;
  for (std::string_view s = trim_front(line); !s.empty(); s = trim_front(s)) {
    const auto end = std::find_if(s.begin(), s.end(), blank);
    const std::string_view token = s.substr(0, static_cast<std::size_t>(end - s.begin()));
    s.remove_prefix(token.size());
    const std::size_t eq = token.find('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == token.size() ||
        !std::all_of(token.begin(), token.begin() + static_cast<std::ptrdiff_t>(eq), key_char) ||
        !std::all_of(token.begin() + static_cast<std::ptrdiff_t>(eq) + 1, token.end(), printable)) {
      return false;
    }
    found[std::string(token.substr(0, eq))] = std::string(token.substr(eq + 1));
  }
  for (auto& [k, v] : found) {
    values[k] = std::move(v);
  }
  return true;
}

bool parse_legacy_header(std::string_view comment_line,
                         std::map<std::string, std::string>& values) {
  std::string_view s = comment_line;
  while (!s.empty() && (s.front() == '#' || blank(s.front()))) {
    s.remove_prefix(1);
  }
  if (!s.starts_with(kTag)) {
    return false;
  }
  // A legacy line's tokens that are not pairs were ignored; keep doing so, pair by pair.
  bool any = false;
  for (std::string_view r = trim_front(s.substr(kTag.size())); !r.empty(); r = trim_front(r)) {
    const auto end = std::find_if(r.begin(), r.end(), blank);
    const std::string_view token = r.substr(0, static_cast<std::size_t>(end - r.begin()));
    r.remove_prefix(token.size());
    any = parse_metadata_pairs(token, values) || any;
  }
  return any;
}

CaptureMetadata read_metadata(std::istream& in) {
  CaptureMetadata m;
  std::string line;
  char c = 0;
  bool too_long = false;
  auto finish = [&] {
    ++m.lines;
    const std::string_view s = trim_front(line);
    const bool ok =
        !too_long && (s.empty() || s.front() == '#' || parse_metadata_pairs(s, m.values));
    if (!ok && m.bad_lines++ == 0) {
      m.first_bad_line = m.lines;
    }
    line.clear();
    too_long = false;
  };
  while (in.get(c)) {
    if (c == '\n') {
      finish();
    } else if (line.size() < kMaxLine) {
      line.push_back(c);
    } else {
      too_long = true;
    }
  }
  if (!line.empty() || too_long) {
    finish();
  }
  return m;
}

std::string metadata_line(std::string_view text) {
  std::string t(text);
  std::replace(t.begin(), t.end(), '\n', ' ');
  const std::string_view s = trim_front(t);
  std::string out =
      s.starts_with(kTag) ? std::string(trim_front(s.substr(kTag.size()))) : "# " + std::string(s);
  out.push_back('\n');
  return out;
}

}  // namespace gimbal::capture
