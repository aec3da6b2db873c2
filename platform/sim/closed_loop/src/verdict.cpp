#include "gimbal/closed_loop/verdict.hpp"

#include <cmath>
#include <fmt/format.h>

namespace gimbal::sim::closed_loop {

RunVerdict judge(const RunSummary& s, const sim::VerdictLimits& limits) {
  RunVerdict v;
  const std::uint64_t updates = s.updates_accepted + s.updates_rejected;
  v.rejected_fraction =
      updates > 0 ? static_cast<double>(s.updates_rejected) / static_cast<double>(updates) : 0.0;
  if (v.rejected_fraction > limits.max_rejected_fraction) {
    v.diverged = true;
    v.reasons.push_back(fmt::format(
        "diverged: {:.1f} % of the INS updates rejected by the filter's gate ({} of {}; at most "
        "{:.1f} %)",
        100.0 * v.rejected_fraction, s.updates_rejected, updates,
        100.0 * limits.max_rejected_fraction));
  }
  const double limit_deg = limits.max_attitude_error_rad / est::units::kDeg;
  if (!(s.attitude_error_max_deg <= limit_deg)) {
    v.diverged = true;
    v.reasons.push_back(
        fmt::format("diverged: the attitude error reached {:.1f} deg (at most {} deg)",
                    s.attitude_error_max_deg, limit_deg));
  }
  if (std::isfinite(s.gimbal_lock_s)) {
    v.gimbal_lock = true;
    v.reasons.push_back(fmt::format(
        "gimbal lock: the elevation joint reached 90 deg at t = {:.3f} s (largest |theta_m| "
        "{:.2f} deg): the two-axis geometry is singular there{}",
        s.gimbal_lock_s, s.elevation_max_abs_deg,
        limits.fail_on_gimbal_lock ? "" : " (not a failure: verdict.fail_on_gimbal_lock = false)"));
  }
  v.failed = v.diverged || (v.gimbal_lock && limits.fail_on_gimbal_lock);
  return v;
}

nlohmann::json verdict_json(const RunVerdict& v) {
  return {{"ok", !v.failed},
          {"diverged", v.diverged},
          {"gimbal_lock", v.gimbal_lock},
          {"rejected_fraction", v.rejected_fraction},
          {"reasons", v.reasons}};
}

nlohmann::json verdicts_json(const std::vector<RunVerdict>& runs,
                             const sim::VerdictLimits& limits) {
  std::size_t failed = 0;
  std::size_t diverged = 0;
  std::size_t locked = 0;
  for (const RunVerdict& v : runs) {
    failed += v.failed ? 1U : 0U;
    diverged += v.diverged ? 1U : 0U;
    locked += v.gimbal_lock ? 1U : 0U;
  }
  return {{"ok", failed == 0},
          {"runs", runs.size()},
          {"failed", failed},
          {"diverged", diverged},
          {"gimbal_lock", locked},
          {"limits",
           {{"max_rejected_fraction", limits.max_rejected_fraction},
            {"max_attitude_error_deg", limits.max_attitude_error_rad / est::units::kDeg},
            {"fail_on_gimbal_lock", limits.fail_on_gimbal_lock}}}};
}

}  // namespace gimbal::sim::closed_loop
