// CLI11 validators for the numbers gimbal-fw, gimbal-sim and gimbal-replay take.
//
// Why not CLI11's own: CLI::Range, CLI::PositiveNumber and CLI::NonNegativeNumber compare
// with `<` and `>`, and every comparison with NaN is false, so "nan" passes all three (and
// "inf" passes Range(0.0, inf)-style bounds). For unsigned integers CLI11 converts with
// strtoull(s, nullptr, 0): "-1" becomes 2^64-1, "010" is octal 8, and a number too large
// for 64 bits saturates to 2^64-1, all without an error.
//
// Each validator works on the option's text, before CLI11 converts it, and its message names
// the value and the accepted range (CLI11 prefixes the option's name):
//   finite_in(lo, hi)   a real number (as CLI11 reads a double) that is finite and in
//                       [lo, hi]; "nan", "inf", "1e400" refused;
//   finite_positive(hi) finite, > 0 and <= hi (hi defaults to the largest double);
//   decimal_in(lo, hi)  an unsigned decimal integer: digits only (no sign, no 0x, no leading
//                       zero unless the number is 0), no overflow, in [lo, hi].
#pragma once

#include <cstdint>
#include <limits>

#include <CLI/CLI.hpp>

namespace gimbal::platform::linux_os {

[[nodiscard]] CLI::Validator finite_in(double lo, double hi);
[[nodiscard]] CLI::Validator finite_positive(double hi = std::numeric_limits<double>::max());
[[nodiscard]] CLI::Validator decimal_in(std::uint64_t lo, std::uint64_t hi);

}  // namespace gimbal::platform::linux_os
