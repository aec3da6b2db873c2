// LatencyHistogram: wake-up latencies in whole microseconds, the resolution cyclictest
// reports (it truncates to us), so that the scheduler's and cyclictest's figures are computed
// the same way (docs/performance.md, "Scheduler wake-up lateness against cyclictest").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gimbal::tools::rt_latency {

struct LatencyHistogram {
  /// counts_us[v]: samples of v us (v < range); larger samples are counted in overflow.
  explicit LatencyHistogram(std::size_t range_us = 0) : counts_us(range_us, 0) {}

  std::vector<std::uint64_t> counts_us;
  std::uint64_t overflow = 0;
  std::uint64_t count = 0;
  std::uint64_t min_us = 0;  ///< 0 while empty
  std::uint64_t max_us = 0;  ///< exact (whole us), also above the range
  double sum_us = 0.0;

  void add_us(std::uint64_t v);
  /// Adds the other's samples (ranges may differ: the larger is kept).
  void merge(const LatencyHistogram& other);
  [[nodiscard]] double mean_us() const {
    return count == 0 ? 0.0 : sum_us / static_cast<double>(count);
  }
  /// The smallest v such that at least ceil(p/100 * count) samples are <= v (p in percent,
  /// clamped to [0, 100]); a rank in the overflow gives max_us; 0 while empty.
  [[nodiscard]] std::uint64_t percentile_us(double p) const;
};

}  // namespace gimbal::tools::rt_latency
