// Parser of cyclictest's histogram output (`cyclictest -q -h N`, rt-tests 2.x):
//
//   # /dev/cpu_dma_latency set to 0us
//   # Histogram
//   000000 000000	000000        <- bucket (us), then one count per thread, tab-separated
//   ...
//   # Total: 000001991 000001991  <- samples inside the histogram, per thread
//   # Min Latencies: 00011 ...
//   # Avg Latencies: 00049 ...    <- whole us, rounded by cyclictest
//   # Max Latencies: 09901 ...
//   # Histogram Overflows: 00009 ...
//   # Histogram Overflow at cycle number:
//   # Thread 0: 00049 00115 ... [# 00045 others]
//
// Each thread becomes a LatencyHistogram: bucket counts, overflow, count = total + overflows,
// exact min/max, sum = avg * count (cyclictest prints only the rounded average). Other
// comment lines are ignored; a malformed line, a missing summary line, or totals that do not
// match the bucket sums are errors (the message says which line).
#pragma once

#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "gimbal/tools/rt_latency/latency_histogram.hpp"

namespace gimbal::tools::rt_latency {

[[nodiscard]] std::expected<std::vector<LatencyHistogram>, std::string> parse_cyclictest_histogram(
    std::string_view text);

}  // namespace gimbal::tools::rt_latency
