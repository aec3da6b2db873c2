// Number formatting shared by the config writer and the validator's messages (internal).
#pragma once

#include <string>

namespace gimbal::sim::detail {

/// Shortest decimal that reads back as the same double, in TOML float syntax ("100.0",
/// "1e-05", "inf", "-inf", "nan").
[[nodiscard]] std::string format_double(double x);

/// A bound as people write it in a message: "0", "90", "1e+06" (format_double without ".0").
[[nodiscard]] std::string format_bound(double b);

/// The value to write in the TOML unit for a struct value si = toml * unit: among the doubles
/// next to si / unit, the one with the shortest decimal form whose product with unit
/// (computed as the loader computes it) is exactly si; si / unit when none is.
[[nodiscard]] double to_toml_unit(double si, double unit);

}  // namespace gimbal::sim::detail
