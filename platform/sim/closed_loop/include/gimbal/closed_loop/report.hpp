// What gimbal-sim writes: the decimated series as CSV and the figures as summary.json.
// The JSON keys are documented in docs/results.md; non-finite figures (a bias that never
// converged) are written as null.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/closed_loop/monte_carlo.hpp"

namespace gimbal::sim::closed_loop {

/// Header line and one line per record.
[[nodiscard]] std::string series_csv(const std::vector<SeriesRecord>& series);
/// The truth at the inner rate (gimbal-sim --truth-rates; read by gimbal-tune report --truth):
/// "t_s,sight_el_rad_s,sight_az_rad_s,base_el_rad_s,base_az_rad_s", t_s = k / fs to the us.
inline constexpr const char* kInnerTruthCsvHeader =
    "t_s,sight_el_rad_s,sight_az_rad_s,base_el_rad_s,base_az_rad_s";
[[nodiscard]] std::string inner_truth_csv(const InnerRateTruth& truth);

/// The figures of one run (or of a statistic over runs) under the summary.json key names.
[[nodiscard]] nlohmann::json figures_json(const RunSummary& s);

/// The whole summary for a set of runs of one mode: with one run, its figures; with more, the
/// medians at the top level, "p95" with the 95th percentiles and "per_run" with every run.
[[nodiscard]] nlohmann::json mode_json(const std::vector<RunSummary>& runs);

/// -3 dB bandwidth of the designed closed loop (kp s + ki) / (s^2 + kp s + ki), in Hz.
[[nodiscard]] double closed_loop_bandwidth_hz(double wn_hz, double xi);

}  // namespace gimbal::sim::closed_loop
