// The JSON result of `gimbal-tune identify` (docs/tuning.md, "identify.json"): per run, the
// measured responses on every bin (magnitude in dB, phase in deg, coherences), the measured
// loop's margins, and the fit with its model evaluated on the same bins for the overlay.
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "identify.hpp"

namespace gimbal::tunecli {

/// x, or null when it is not finite (JSON has no NaN or infinity).
[[nodiscard]] nlohmann::json finite_or_null(double x);
[[nodiscard]] nlohmann::json to_json(const AxisIdentification& id);
[[nodiscard]] nlohmann::json fit_json(const tune::PlantFit& f);
[[nodiscard]] nlohmann::json margins_json(const tune::LoopMargins& m);
/// The document: {"capture": ..., "runs": [...]}.
[[nodiscard]] nlohmann::json identify_document(const std::string& capture,
                                               std::span<const AxisIdentification> runs);

}  // namespace gimbal::tunecli
