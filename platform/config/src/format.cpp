#include "gimbal/config/format.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "gimbal/config/range.hpp"

namespace gimbal::config {

std::string format_double(double x) {
  if (std::isnan(x)) {
    return "nan";
  }
  if (std::isinf(x)) {
    return x > 0.0 ? "inf" : "-inf";
  }
  // Plain decimals for the magnitudes people write; shortest scientific form outside them.
  const double ax = std::abs(x);
  const bool plain = ax == 0.0 || (ax >= 1e-5 && ax < 1e15);
  std::array<char, 400> buf{};
  const auto res =
      plain ? std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::fixed)
            : std::to_chars(buf.data(), buf.data() + buf.size(), x);
  std::string out(buf.data(), res.ptr);
  if (out.find_first_of(".e") == std::string::npos) {
    out += ".0";
  }
  return out;
}

double to_toml_unit(double si, double unit) {
  if (unit == 1.0 || !std::isfinite(si)) {
    return unit == 1.0 ? si : si / unit;
  }
  const double guess = si / unit;
  constexpr int kUlps = 16;
  double best = guess;
  std::size_t best_len = std::numeric_limits<std::size_t>::max();
  double down = guess;
  double up = guess;
  for (int i = 0; i <= kUlps; ++i) {
    for (const double candidate : {down, up}) {
      if (candidate * unit == si) {
        const std::size_t len = format_double(candidate).size();
        if (len < best_len) {
          best_len = len;
          best = candidate;
        }
      }
    }
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
  }
  return best;
}

std::string format_bound(double b) {
  std::string s = format_double(b);
  if (s.size() > 2 && s.ends_with(".0")) {
    s.resize(s.size() - 2);
  }
  return s;
}

std::string join_problems(const std::vector<std::string>& problems, std::size_t dropped) {
  std::string out;
  const std::size_t shown = std::min(problems.size(), kMaxReportedConfigProblems);
  for (std::size_t i = 0; i < shown; ++i) {
    out += (i == 0 ? "" : "\n") + problems[i];
  }
  if (const std::size_t more = problems.size() - shown + dropped; more > 0) {
    out += "\n... and " + std::to_string(more) + " more problems";
  }
  return out;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  out += '"';
  return out;
}

std::string describe(const Range& r) {
  const bool has_lo = std::isfinite(r.lo);
  const bool has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi) {
    return "must be in " + std::string(r.lo_open ? "(" : "[") + format_bound(r.lo) + ", " +
           format_bound(r.hi) + (r.hi_open ? ")" : "]");
  }
  if (has_lo) {
    return std::string("must be ") + (r.lo_open ? "> " : ">= ") + format_bound(r.lo);
  }
  if (has_hi) {
    return std::string("must be ") + (r.hi_open ? "< " : "<= ") + format_bound(r.hi);
  }
  return "must be a finite number";
}

std::string range_problem(double v, const Range& r) {
  if (in_range(v, r)) {
    return {};
  }
  if (std::isnan(v) || (std::isinf(v) && !r.allow_inf)) {
    return "must be a finite number (got " + format_double(v) + ")";
  }
  const bool lo_ok = r.lo_open ? v > r.lo : v >= r.lo;
  const bool hi_ok = r.hi_open ? v < r.hi : v <= r.hi;
  if (!lo_ok || !hi_ok) {
    return describe(r) + " (got " + format_double(v) + ")";
  }
  return describe(Range{.lo = r.sane_lo, .hi = r.sane_hi}) + " (got " + format_double(v) + ")";
}

}  // namespace gimbal::config
