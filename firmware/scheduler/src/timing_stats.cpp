#include "gimbal/firmware/scheduler/timing_stats.hpp"

#include <cstdint>
#include <limits>

namespace gimbal::fw {

namespace {

void saturating_increment(std::uint32_t& n) {
  if (n != std::numeric_limits<std::uint32_t>::max()) {
    ++n;
  }
}

}  // namespace

void TimingStats::set_bucket_width(std::uint64_t ns) {
  bucket_width_ns = ns == 0 ? 1 : ns;
  reset();
}

void TimingStats::reset() {
  count = 0;
  min_ns = 0;
  max_ns = 0;
  sum_ns = 0;
  histogram.fill(0);
  overflow = 0;
}

void TimingStats::add(std::uint64_t ns) {
  if (count == 0 || ns < min_ns) {
    min_ns = ns;
  }
  if (ns > max_ns) {
    max_ns = ns;
  }
  ++count;
  sum_ns += ns;
  const std::uint64_t width = bucket_width_ns == 0 ? 1 : bucket_width_ns;
  const std::uint64_t bucket = ns / width;
  if (bucket < kHistogramBuckets) {
    saturating_increment(histogram[static_cast<std::size_t>(bucket)]);
  } else {
    saturating_increment(overflow);
  }
}

double TimingStats::mean_ns() const {
  return count == 0 ? 0.0 : static_cast<double>(sum_ns) / static_cast<double>(count);
}

std::uint64_t TimingStats::percentile_ns(double p) const {
  if (count == 0) {
    return 0;
  }
  if (!(p >= 0.0)) {  // also NaN
    p = 0.0;
  }
  if (p > 100.0) {
    p = 100.0;
  }
  // The histogram total, not count: a saturated bucket must not push every rank to overflow.
  std::uint64_t total = overflow;
  for (const std::uint32_t n : histogram) {
    total += n;
  }
  auto rank = static_cast<std::uint64_t>(p / 100.0 * static_cast<double>(total) + 0.999999999);
  if (rank < 1) {
    rank = 1;
  }
  if (rank > total) {
    rank = total;
  }
  const std::uint64_t width = bucket_width_ns == 0 ? 1 : bucket_width_ns;
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kHistogramBuckets; ++i) {
    cumulative += histogram[i];
    if (cumulative >= rank) {
      const std::uint64_t upper_edge_ns = (static_cast<std::uint64_t>(i) + 1) * width;
      return upper_edge_ns < max_ns ? upper_edge_ns : max_ns;
    }
  }
  return max_ns;
}

}  // namespace gimbal::fw
