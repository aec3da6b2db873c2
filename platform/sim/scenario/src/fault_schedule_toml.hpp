// [faults] <-> FaultSchedule (internal; the loader and the writer of config.hpp call these).
// The document form, one table per event (docs/config.md, "[faults]"):
//   [[faults.event]]
//   time_s = 2.0
//   kind = "dtg_crc"
//   count = 3
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "gimbal/scenario/fault_schedule.hpp"

namespace gimbal::sim::detail {

/// Reads root's [faults] (if any) into schedule, replacing its events. Shape problems (unknown
/// key, a key the kind does not take, missing key, wrong type, unknown kind or name, integer
/// out of range, too many events) are appended to errors as "path (line N): reason"; the
/// schedule is then left as it was. Number ranges are validate_faults()'s.
void read_faults(const toml::table& root, FaultSchedule& schedule,
                 std::vector<std::string>& errors);

/// The schedule as [[faults.event]] tables, every key of each event's kind ("" when empty).
[[nodiscard]] std::string write_faults(const FaultSchedule& schedule);

}  // namespace gimbal::sim::detail
