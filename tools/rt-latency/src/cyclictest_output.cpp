#include "gimbal/tools/rt_latency/cyclictest_output.hpp"

#include <charconv>
#include <cstdint>
#include <fmt/format.h>
#include <optional>

namespace gimbal::tools::rt_latency {

namespace {

/// The unsigned numbers of a line, separated by blanks or tabs; nullopt on anything else.
std::optional<std::vector<std::uint64_t>> numbers(std::string_view s) {
  std::vector<std::uint64_t> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == ' ' || s[i] == '\t' || s[i] == '\r') {
      ++i;
      continue;
    }
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
    if (ec != std::errc{} || end == s.data() + i) {
      return std::nullopt;
    }
    out.push_back(v);
    i = static_cast<std::size_t>(end - s.data());
  }
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

}  // namespace

std::expected<std::vector<LatencyHistogram>, std::string> parse_cyclictest_histogram(
    std::string_view text) {
  std::vector<std::vector<std::uint64_t>> rows;  // rows[bucket] = counts per thread
  std::optional<std::vector<std::uint64_t>> total, min, avg, max, overflows;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    if (line.empty()) {
      continue;
    }
    if (line[0] == '#') {
      struct Key {
        std::string_view prefix;
        std::optional<std::vector<std::uint64_t>>* into;
      };
      const Key keys[] = {{"# Total:", &total},
                          {"# Min Latencies:", &min},
                          {"# Avg Latencies:", &avg},
                          {"# Max Latencies:", &max},
                          {"# Histogram Overflows:", &overflows}};
      for (const Key& k : keys) {
        if (starts_with(line, k.prefix)) {
          *k.into = numbers(line.substr(k.prefix.size()));
          if (!k.into->has_value() || (*k.into)->empty()) {
            return std::unexpected(fmt::format("line {}: cannot read '{}'", line_no, line));
          }
        }
      }
      continue;
    }
    auto values = numbers(line);
    if (!values || values->size() < 2) {
      return std::unexpected(fmt::format("line {}: not a histogram row: '{}'", line_no, line));
    }
    if ((*values)[0] != rows.size()) {
      return std::unexpected(fmt::format("line {}: bucket {} where {} was expected", line_no,
                                         (*values)[0], rows.size()));
    }
    if (!rows.empty() && values->size() - 1 != rows.front().size()) {
      return std::unexpected(fmt::format("line {}: {} thread columns, the first row has {}",
                                         line_no, values->size() - 1, rows.front().size()));
    }
    rows.emplace_back(values->begin() + 1, values->end());
  }
  if (rows.empty()) {
    return std::unexpected(std::string("no histogram rows (was cyclictest run with -h N?)"));
  }
  if (!total || !min || !avg || !max || !overflows) {
    return std::unexpected(std::string(
        "missing summary line (# Total, # Min/Avg/Max Latencies or # Histogram Overflows)"));
  }
  const std::size_t threads = rows.front().size();
  for (const auto* v : {&*total, &*min, &*avg, &*max, &*overflows}) {
    if (v->size() != threads) {
      return std::unexpected(
          fmt::format("summary lines have {} columns for {} threads", v->size(), threads));
    }
  }
  std::vector<LatencyHistogram> out;
  for (std::size_t t = 0; t < threads; ++t) {
    LatencyHistogram h(rows.size());
    std::uint64_t in_buckets = 0;
    for (std::size_t b = 0; b < rows.size(); ++b) {
      h.counts_us[b] = rows[b][t];
      in_buckets += rows[b][t];
    }
    if (in_buckets != (*total)[t]) {
      return std::unexpected(fmt::format("thread {}: the buckets hold {} samples, # Total says {}",
                                         t, in_buckets, (*total)[t]));
    }
    h.overflow = (*overflows)[t];
    h.count = in_buckets + h.overflow;
    h.min_us = (*min)[t];
    h.max_us = (*max)[t];
    h.sum_us = static_cast<double>((*avg)[t]) * static_cast<double>(h.count);
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace gimbal::tools::rt_latency
