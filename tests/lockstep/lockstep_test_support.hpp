// What the lock-step firmware tests share: the sanitizer preset's flag, the paper scenario's
// config for a seed and a duration, and a median.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::lockstep::test {

/// GIMBAL_TEST_REDUCED is set (the sanitizer and board presets): long runs skip or shorten.
inline bool reduced() { return std::getenv("GIMBAL_TEST_REDUCED") != nullptr; }

inline sim::SimConfig paper(std::uint64_t seed, double duration_s, bool bias_estimation = true) {
  sim::SimConfig c = sim::default_config();
  c.scenario.seed = seed;
  c.scenario.duration_s = duration_s;
  c.scenario.bias_estimation = bias_estimation;
  return c;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace gimbal::sim::lockstep::test
