// `gimbal-tune report CAPTURE`: the sight line's stabilization accuracy from a capture
// (docs/tuning.md, "Accuracy report"), against the specification in the config's [accuracy].
//
// The sight line's inertial rate per axis is the gyro's: the GMB_EstDtg increments of each
// estimator step over the step (q_m for the elevation, r_m for the azimuth; bias included, the
// mean removed by the analysis and reported as drift). The base motion is the vehicle's rate
// from INS_Rates1 / 2, held at each estimator step (q_b against q_m, r_b against r_m: the
// sight's axes are the body's at zero joint angles, as in the paper's scenario). The E2E
// counters show a lost GMB_EstDtg frame; lost steps are filled by linear interpolation and
// counted, and more than 1 % of them is refused.
//
// [accuracy] (read by gimbal-tune only; gimbal-sim's and gimbal-fw's readers leave it):
//   jitter    = [{ f_lo_hz, f_hi_hz, max_rms_urad }, ...]   per-band limits
//   rejection = [{ frequency_hz, min_rejection_db }, ...]   base-motion rejection limits
// The report's bands are the spec's jitter bands (1-10 and 10-100 Hz without a spec, clipped
// to the estimator's Nyquist frequency).
//
// `gimbal-tune report --truth FILE` reads the simulation's truth instead (gimbal-sim
// --truth-rates: truth_rates_<mode>.csv): the true sight frame's rate about its elevation and
// azimuth axes and the revolving base's about its own, at the inner rate, so that the whole
// band up to the inner Nyquist frequency is seen, not what the DTG's increments average over
// an estimator step. Its rows must be at the config's inner rate (t_s = k / fs, to 1 us); a
// malformed row is refused with its line number.
#pragma once

#include <cstdint>
#include <expected>
#include <istream>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gimbal/tune/accuracy.hpp"

namespace gimbal::tunecli {

struct ReportSeries {
  double sample_rate_hz = 0.0;  ///< the estimator's rate
  std::vector<double> sight_q_rad_s, sight_r_rad_s;
  std::vector<double> base_q_rad_s, base_r_rad_s;
  std::uint64_t lost_steps = 0;
  std::uint64_t bad_frames = 0;
  /// INS rate frames were seen; the steps before the first one are dropped.
  bool have_base = false;
};

[[nodiscard]] std::expected<ReportSeries, std::string> read_report_series(std::istream& in,
                                                                          double estimator_rate_hz);

/// A gimbal-sim --truth-rates file at inner_rate_hz (every row checked: five finite numbers,
/// t_s on the grid).
[[nodiscard]] std::expected<ReportSeries, std::string> read_truth_rates(std::istream& in,
                                                                        double inner_rate_hz);

/// Drops the first from_s seconds of every series (a start-up transient); refused when nothing
/// would be left.
[[nodiscard]] std::expected<void, std::string> drop_start(ReportSeries& s, double from_s);

/// The [accuracy] section of the config files (a later file's replaces an earlier one's);
/// std::nullopt when none has it. Refused with the key and the line, as the config's readers do.
[[nodiscard]] std::expected<std::optional<tune::AccuracySpec>, std::string> read_accuracy_spec(
    std::span<const std::string> config_paths);

struct AxisAccuracy {
  const char* axis = "";
  tune::AccuracyReport report;
  std::optional<tune::AccuracyEvaluation> evaluation;
};

/// Both axes' reports and, with a spec, their verdicts; refused when the spec is not valid at
/// the series' rate or a series is too short.
[[nodiscard]] std::expected<std::vector<AxisAccuracy>, std::string> report_accuracy(
    const ReportSeries& s, const std::optional<tune::AccuracySpec>& spec);

[[nodiscard]] std::string describe(const std::vector<AxisAccuracy>& axes);
[[nodiscard]] nlohmann::json to_json(const std::vector<AxisAccuracy>& axes);

}  // namespace gimbal::tunecli
