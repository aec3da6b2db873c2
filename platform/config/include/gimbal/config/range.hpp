// The valid interval of a config number, and the named choices of an enumerated key: what a
// schema (firmware/params gimbal_schema.hpp, the scenario's) gives each key, in its TOML unit.
#pragma once

#include <string>
#include <string_view>

#include "gimbal/firmware/params/config_range.hpp"

namespace gimbal::config {

/// "must be in [lo, hi]", "must be > lo", ... (the bounds as format_bound() writes them).
[[nodiscard]] std::string describe(const Range& r);
/// The problem with v against r ("must be ... (got v)"), or "" when v is inside it.
[[nodiscard]] std::string range_problem(double v, const Range& r);

}  // namespace gimbal::config
