// Helpers of the SimEncoderSource tests: a one-channel source, draining its events, counts to
// radians.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "gimbal/platform/sim/sim_encoder_source.hpp"

namespace gimbal::sim::test {

inline SimEncoderConfig one_channel(std::uint32_t lines, std::int8_t direction = 1,
                                    bool has_index = true) {
  SimEncoderConfig c;
  c.channels = {
      SimEncoderChannel{.has_index = has_index, .lines_per_rev = lines, .direction = direction}};
  c.line_count = 3;
  return c;
}

inline std::vector<hal::EdgeEvent> drain(SimEncoderSource& s) {
  std::vector<hal::EdgeEvent> all;
  std::array<hal::EdgeEvent, 16> buf;
  for (;;) {
    auto n = s.read_events(buf);
    EXPECT_TRUE(n.has_value());
    if (!n || *n == 0) break;
    all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
  }
  return all;
}

inline double counts_to_rad(double counts, std::uint32_t lines) {
  return counts * 2.0 * std::numbers::pi / (4.0 * lines);
}

}  // namespace gimbal::sim::test
