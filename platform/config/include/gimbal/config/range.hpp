// The valid interval of a config number, and the named choices of an enumerated key: what a
// schema (gimbal_schema.hpp, the scenario's) gives each key, in the key's TOML unit.
#pragma once

#include <limits>
#include <string>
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

/// "must be in [lo, hi]", "must be > lo", ... (the bounds as format_bound() writes them).
[[nodiscard]] std::string describe(const Range& r);
/// The problem with v against r ("must be ... (got v)"), or "" when v is inside it.
[[nodiscard]] std::string range_problem(double v, const Range& r);

/// One name of an enumerated key and the value it stands for.
template <class E>
struct Choice {
  std::string_view name;
  E value;
};

}  // namespace gimbal::config
