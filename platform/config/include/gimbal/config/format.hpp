// Number and string formatting shared by the config writers and the messages, and the one way
// a refused document's problems are reported.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gimbal::config {

/// A refused document's report lists this many problems, then "... and N more problems".
inline constexpr std::size_t kMaxReportedConfigProblems = 20;

/// Shortest decimal that reads back as the same double, in TOML float syntax ("100.0",
/// "1e-05", "inf", "-inf", "nan").
[[nodiscard]] std::string format_double(double x);

/// A bound as people write it in a message: "0", "90", "1e+06" (format_double without ".0").
[[nodiscard]] std::string format_bound(double b);

/// The value to write in the TOML unit for a struct value si = toml * unit: among the doubles
/// next to si / unit, the one with the shortest decimal form whose product with unit
/// (computed as the loader computes it) is exactly si; si / unit when none is.
[[nodiscard]] double to_toml_unit(double si, double unit);

/// s as a TOML basic string, quotes and backslashes escaped.
[[nodiscard]] std::string toml_string(std::string_view s);

/// The problems one per line, the first kMaxReportedConfigProblems of them, then "... and N
/// more problems" for the rest (N counts the lines left out and `dropped`, problems counted but
/// never kept).
[[nodiscard]] std::string join_problems(const std::vector<std::string>& problems,
                                        std::size_t dropped = 0);

}  // namespace gimbal::config
