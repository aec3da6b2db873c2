// TimingStats: min, max, mean and a fixed histogram of one measured duration (a task's
// execution time, a tick's wake-up lateness). No heap: 256 buckets plus one overflow bucket.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace gimbal::fw {

inline constexpr std::size_t kHistogramBuckets = 256;  // plus one overflow bucket

struct TimingStats {
  std::uint64_t count = 0;
  std::uint64_t min_ns = 0;  ///< 0 while count == 0
  std::uint64_t max_ns = 0;
  std::uint64_t sum_ns = 0;
  /// Bucket i holds [i * width, (i + 1) * width); values from 256 * width go to overflow.
  std::uint64_t bucket_width_ns = 1;
  std::array<std::uint32_t, kHistogramBuckets> histogram{};  ///< saturates at UINT32_MAX
  std::uint32_t overflow = 0;                                ///< saturates at UINT32_MAX

  /// Sets the bucket width (0 is taken as 1) and clears the statistics.
  void set_bucket_width(std::uint64_t ns);
  /// Adds one sample.
  void add(std::uint64_t ns);
  /// Clears the samples, keeps the bucket width.
  void reset();

  /// sum_ns / count; 0 while empty.
  [[nodiscard]] double mean_ns() const;
  /// The p-th percentile, p in percent [0, 100] (clamped; p = 99 is the 99th percentile): the
  /// upper edge of the bucket that holds the sample of rank ceil(p/100 * count), never above
  /// the exact max_ns; a rank that falls in the overflow bucket returns the exact max_ns.
  /// 0 while empty.
  [[nodiscard]] std::uint64_t percentile_ns(double p) const;
};

}  // namespace gimbal::fw
