// The valid interval of a config number, and the named choices of an enumerated key: what a
// schema (gimbal_schema.hpp, firmware_schema.hpp, the scenario's) gives each key, in the key's
// TOML unit. Portable (the firmware's parameter table checks a set with it, the host's readers
// a file); the messages are the host's (gimbal/config/range.hpp).
// Namespace gimbal::config: the schema's, shared with the host readers.
#pragma once

#include <cmath>
#include <limits>
#include <string_view>

namespace gimbal::config {

/// Valid interval of a number, in the TOML unit. Non-finite values are refused unless
/// allow_inf (NaN always is). [lo, hi] is what the number can mean; [sane_lo, sane_hi] is what
/// a gimbal run can mean: a value outside it (a 1e300 kg gimbal, a 1e-300 deg/s quantization)
/// is refused as well, with that interval in the message (docs/config.md, "Limits").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool allow_inf = false;
  double sane_lo = -std::numeric_limits<double>::infinity();
  double sane_hi = std::numeric_limits<double>::infinity();
};

inline constexpr Range kAny{};
inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true, false, false};
inline constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false,
                                    false};
inline constexpr Range kPositiveOrInf{0.0, std::numeric_limits<double>::infinity(), true, false,
                                      true};
[[nodiscard]] constexpr Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }
[[nodiscard]] constexpr Range open(double lo, double hi) { return Range{lo, hi, true, true}; }
/// r, with the finite values a run can mean limited to [sane_lo, sane_hi].
[[nodiscard]] constexpr Range sane(Range r, double sane_lo, double sane_hi) {
  r.sane_lo = sane_lo;
  r.sane_hi = sane_hi;
  return r;
}
/// r, at most sane_hi.
[[nodiscard]] constexpr Range at_most(Range r, double sane_hi) {
  return sane(r, -std::numeric_limits<double>::infinity(), sane_hi);
}

/// v inside r: not NaN, infinite only where allow_inf, inside [lo, hi] (open ends as given)
/// and, when finite, inside [sane_lo, sane_hi]. range_problem() (the host's) words the same rule.
[[nodiscard]] inline bool in_range(double v, const Range& r) {
  if (std::isnan(v) || (std::isinf(v) && !r.allow_inf)) {
    return false;
  }
  const bool lo_ok = r.lo_open ? v > r.lo : v >= r.lo;
  const bool hi_ok = r.hi_open ? v < r.hi : v <= r.hi;
  return lo_ok && hi_ok && (!std::isfinite(v) || (v >= r.sane_lo && v <= r.sane_hi));
}

/// One name of an enumerated key and the value it stands for.
template <class E>
struct Choice {
  std::string_view name;
  E value;
};

}  // namespace gimbal::config
