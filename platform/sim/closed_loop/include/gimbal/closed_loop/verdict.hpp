// The verdict on a run (docs/results.md, "Verdict"): did the filter diverge, did the
// elevation joint reach the two-axis gimbal's singular point? gimbal-sim writes it per run and
// per mode in summary.json, prints it, and exits 1 when a run failed.
//
//   diverged     more than limits.max_rejected_fraction of the INS updates gated out (of
//                accepted + rejected; no update at all is not a divergence), or the estimator's
//                attitude error above limits.max_attitude_error_rad at any time once aligned;
//   gimbal_lock  the true elevation joint reached +-90 deg (RunSummary::gimbal_lock_s finite):
//                eq. (4)'s tan(theta_m) and the two-axis geometry are singular there, so the
//                run's figures describe no gimbal. A failure unless limits.fail_on_gimbal_lock
//                is off (then only reported).
// Host-only.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::closed_loop {

struct RunVerdict {
  bool diverged = false;
  bool gimbal_lock = false;
  bool failed = false;               ///< diverged, or gimbal_lock counted as a failure
  double rejected_fraction = 0.0;    ///< of the INS updates
  std::vector<std::string> reasons;  ///< one line per finding, with the figure and its limit
};

[[nodiscard]] RunVerdict judge(const RunSummary& s, const sim::VerdictLimits& limits);

/// {"ok", "diverged", "gimbal_lock", "rejected_fraction", "reasons"} of one run.
[[nodiscard]] nlohmann::json verdict_json(const RunVerdict& v);

/// Over runs: {"ok", "runs", "failed", "diverged", "gimbal_lock", "limits"}.
[[nodiscard]] nlohmann::json verdicts_json(const std::vector<RunVerdict>& runs,
                                           const sim::VerdictLimits& limits);

}  // namespace gimbal::sim::closed_loop
