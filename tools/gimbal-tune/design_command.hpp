// `gimbal-tune design CAPTURE`: the loop designed from the capture's tuning runs (the last run
// of each axis, identified as `identify` does), printed, and written as a config overlay that
// gimbal-fw and gimbal-sim load (docs/tuning.md). The math is tools/tune's design.hpp.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gimbal/tune/design.hpp"

namespace gimbal::tunecli {

/// What the design is asked to meet on its model is the requirement plus an allowance for the
/// identification's uncertainty: the model is the fit of one run, and the measured loop of the
/// next run came out 0.7 to 2.4 deg below the model's phase margin in the lock-step auto-tune
/// test (tests/gimbal_tune/autotune_lockstep_test.cpp), so a design on the edge of 45 deg
/// measured 44. Printed with the design.
inline constexpr double kPhaseMarginAllowanceDeg = 3.0;
inline constexpr double kGainMarginAllowanceDb = 1.0;

/// The design's options for a requirement (margins as the user states them, >= 6 dB and
/// >= 45 deg by default): the same with the allowances added to the margins.
[[nodiscard]] tune::DesignOptions with_allowances(tune::DesignOptions requirement);

/// What `design` prints: the target (lowered or not, and why), per axis the inertia, the
/// notches and the margins and natural frequency of the designed loop.
[[nodiscard]] std::string describe(const tune::LoopDesign& d);
[[nodiscard]] nlohmann::json to_json(const tune::LoopDesign& d);

}  // namespace gimbal::tunecli
