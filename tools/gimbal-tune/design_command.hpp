// `gimbal-tune design CAPTURE`: the loop designed from the capture's tuning runs (the last run
// of each axis, identified as `identify` does), printed, and written as a config overlay that
// gimbal-fw and gimbal-sim load (docs/tuning.md). The math is tools/tune's design.hpp.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gimbal/tune/design.hpp"

namespace gimbal::tunecli {

/// What `design` prints: the target (lowered or not, and why), per axis the inertia, the
/// notches and the margins and natural frequency of the designed loop.
[[nodiscard]] std::string describe(const tune::LoopDesign& d);
[[nodiscard]] nlohmann::json to_json(const tune::LoopDesign& d);

}  // namespace gimbal::tunecli
