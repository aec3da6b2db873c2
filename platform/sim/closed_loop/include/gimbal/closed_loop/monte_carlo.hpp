// Monte Carlo over seeds: independent closed-loop runs on a pool of threads, results in seed
// order whatever the thread count (each run depends only on its config and seed).
#pragma once

#include <cstdint>
#include <expected>
#include <functional>
#include <string>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"

namespace gimbal::sim::closed_loop {

struct MonteCarloOptions {
  unsigned threads = 2;
  /// Called from worker threads (serialised) with (runs done, runs in all).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Runs `config` once per seed (scenario.seed replaced). Fails with the first run's error.
[[nodiscard]] std::expected<std::vector<RunSummary>, std::string> run_monte_carlo(
    const sim::SimConfig& config, const std::vector<std::uint64_t>& seeds,
    const MonteCarloOptions& options = {});

/// Median and 95th percentile of each figure over runs.
struct SummaryStats {
  RunSummary median;
  RunSummary p95;
};
[[nodiscard]] SummaryStats summarize(const std::vector<RunSummary>& runs);

}  // namespace gimbal::sim::closed_loop
