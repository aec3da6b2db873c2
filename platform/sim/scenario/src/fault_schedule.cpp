// The fault schedule's names and checks (the TOML side is fault_schedule_toml.cpp).
#include "gimbal/scenario/fault_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fault_schema.hpp"
#include "gimbal/config/format.hpp"

namespace gimbal::sim {

namespace {

using config::format_double;
using detail::kFaultIntegers;
using detail::kFaultNumbers;
using detail::spec_of;

using config::format_bound;

std::string event_path(std::size_t i) { return "faults.event[" + std::to_string(i) + "]"; }

void check_number(std::vector<std::string>& errors, const std::string& path, double v, double lo,
                  double hi, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    errors.push_back(path + ": must be in " + (lo_open ? "(" : "[") + format_bound(lo) + ", " +
                     format_bound(hi) + "] (got " + format_double(v) + ")");
  }
}

/// At most kMaxConcurrentFloods flood windows overlap at any time.
void check_flood_overlap(std::vector<std::string>& errors, const FaultSchedule& s) {
  std::vector<std::pair<double, int>> edges;  // (time, +1 start / -1 end); ends sort first
  for (const FaultEvent& e : s.events) {
    if (e.kind == FaultKind::kCanFlood) {
      edges.emplace_back(e.time_s, 1);
      edges.emplace_back(e.time_s + e.duration_s, -1);
    }
  }
  std::sort(edges.begin(), edges.end());
  int active = 0;
  for (const auto& [t, d] : edges) {
    active += d;
    if (active > static_cast<int>(kMaxConcurrentFloods)) {
      errors.push_back("faults.event: more than " + std::to_string(kMaxConcurrentFloods) +
                       " can_flood windows at once (at " + format_double(t) + " s)");
      return;
    }
  }
}

}  // namespace

std::string_view to_string(FaultKind kind) { return spec_of(kind).name; }

std::optional<FaultKind> fault_kind_from_string(std::string_view name) {
  for (const detail::FaultKindSpec& k : detail::kFaultKinds) {
    if (k.name == name) {
      return k.kind;
    }
  }
  return std::nullopt;
}

FaultTarget target_of(FaultKind kind) { return spec_of(kind).target; }

bool is_window(FaultKind kind) { return spec_of(kind).window; }

std::string describe(const FaultEvent& e) {
  std::string out = format_double(e.time_s) + " s " + std::string(to_string(e.kind));
  detail::for_each_value(e, [&out](std::string_view key, const std::string& value) {
    out.append(" ").append(key).append("=").append(value);
  });
  return out;
}

std::expected<void, std::string> validate_faults(const FaultSchedule& s) {
  std::vector<std::string> errors;
  if (s.events.size() > kMaxFaultEvents) {
    errors.push_back("faults.event: at most " + std::to_string(kMaxFaultEvents) + " events (got " +
                     std::to_string(s.events.size()) + ")");
  }
  for (std::size_t i = 0; i < s.events.size() && i < kMaxFaultEvents; ++i) {
    const FaultEvent& e = s.events[i];
    const std::string path = event_path(i);
    if (static_cast<std::size_t>(e.kind) >= kFaultKindCount) {
      errors.push_back(path + ".kind: not a fault kind");
      continue;
    }
    const detail::FaultKindSpec& k = spec_of(e.kind);
    check_number(errors, path + ".time_s", e.time_s, 0.0, detail::kMaxTimeS, false);
    for (const detail::FaultNumberKey& key : kFaultNumbers) {
      if ((k.keys & key.bit) == 0) {
        continue;
      }
      // A window needs a duration; storm and bus-off take 0 (one tick; no hold).
      const bool open = key.lo_open || (key.bit == detail::kKeyDuration && k.window);
      check_number(errors, path + "." + std::string(key.name), e.*key.field / key.unit, key.lo,
                   key.hi, open);
    }
    for (const detail::FaultIntegerKey& key : kFaultIntegers) {
      const std::int64_t v = key.get(e);
      if ((k.keys & key.bit) != 0 && (v < key.lo || v > key.hi)) {
        errors.push_back(path + "." + std::string(key.name) + ": must be in [" +
                         std::to_string(key.lo) + ", " + std::to_string(key.hi) + "] (got " +
                         std::to_string(v) + ")");
      }
    }
    if (static_cast<std::size_t>(e.joint) >= detail::kJointNames.size()) {
      errors.push_back(path + ".joint: not a joint");
    }
    if (static_cast<std::size_t>(e.line) >= detail::kLineNames.size()) {
      errors.push_back(path + ".line: not a line");
    }
  }
  check_flood_overlap(errors, s);
  if (errors.empty()) {
    return {};
  }
  std::string out;
  for (const std::string& line : errors) {
    out += (out.empty() ? "" : "\n") + line;
  }
  return std::unexpected(std::move(out));
}

}  // namespace gimbal::sim
