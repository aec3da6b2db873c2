#include "gimbal/tools/rt_latency/latency_histogram.hpp"

#include <cmath>

namespace gimbal::tools::rt_latency {

void LatencyHistogram::add_us(std::uint64_t v) {
  if (count == 0 || v < min_us) {
    min_us = v;
  }
  if (v > max_us) {
    max_us = v;
  }
  ++count;
  sum_us += static_cast<double>(v);
  if (v < counts_us.size()) {
    ++counts_us[static_cast<std::size_t>(v)];  // v < size(), so it fits a 32-bit size_t
  } else {
    ++overflow;
  }
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  if (other.count == 0) {
    return;
  }
  if (other.counts_us.size() > counts_us.size()) {
    counts_us.resize(other.counts_us.size(), 0);
  }
  for (std::size_t i = 0; i < other.counts_us.size(); ++i) {
    counts_us[i] += other.counts_us[i];
  }
  overflow += other.overflow;
  min_us = count == 0 ? other.min_us : std::min(min_us, other.min_us);
  max_us = std::max(max_us, other.max_us);
  count += other.count;
  sum_us += other.sum_us;
}

std::uint64_t LatencyHistogram::percentile_us(double p) const {
  if (count == 0) {
    return 0;
  }
  if (!(p >= 0.0)) {
    p = 0.0;
  }
  if (p > 100.0) {
    p = 100.0;
  }
  auto rank = static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count)));
  if (rank < 1) {
    rank = 1;
  }
  std::uint64_t cumulative = 0;
  for (std::size_t v = 0; v < counts_us.size(); ++v) {
    cumulative += counts_us[v];
    if (cumulative >= rank) {
      return v;
    }
  }
  return max_us;
}

}  // namespace gimbal::tools::rt_latency
