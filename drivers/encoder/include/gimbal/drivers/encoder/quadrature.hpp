// Pure functions of x4 quadrature decoding: the state table, counts to angle, wrap-around.
//
// The AB state is (A << 1) | B. Increasing count ("forward", A leads B) runs
//   00 -> 10 -> 11 -> 01 -> 00
// so kTransition[old][new] is +1 along that cycle, -1 against it, 0 on the diagonal (no
// change: an edge that produced it is illegal) and kIllegal where both lines changed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "gimbal/estimator/units.hpp"

namespace gimbal::drivers::encoder {

inline constexpr std::uint8_t kBitA = 0b10;
inline constexpr std::uint8_t kBitB = 0b01;
inline constexpr std::int8_t kIllegal = 2;

/// kTransition[old][new]: +1, -1, 0 (no change) or kIllegal (both lines changed).
inline constexpr std::array<std::array<std::int8_t, 4>, 4> kTransition = {{
    //  new: 00        01        10        11
    {0, -1, +1, kIllegal},  // old 00
    {+1, 0, kIllegal, -1},  // old 01
    {-1, kIllegal, 0, +1},  // old 10
    {kIllegal, +1, -1, 0},  // old 11
}};

[[nodiscard]] constexpr std::int8_t transition(std::uint8_t old_state, std::uint8_t new_state) {
  return kTransition[old_state & 3U][new_state & 3U];
}

/// The AB state after one line takes a level.
[[nodiscard]] constexpr std::uint8_t with_line(std::uint8_t state, std::uint8_t bit, bool level) {
  return static_cast<std::uint8_t>(level ? (state | bit) : (state & ~bit & 3U));
}

/// Wraps an angle into [-pi, pi) (the project's one wrap).
using est::wrap_pi;

/// Wraps a count into [0, counts_per_rev).
[[nodiscard]] constexpr std::int64_t wrap_count(std::int64_t count, std::int64_t counts_per_rev) {
  const std::int64_t r = count % counts_per_rev;
  return r < 0 ? r + counts_per_rev : r;
}

/// Wraps a count difference into [-counts_per_rev/2, counts_per_rev/2).
[[nodiscard]] constexpr std::int64_t wrap_count_error(std::int64_t count,
                                                      std::int64_t counts_per_rev) {
  return wrap_count(count + counts_per_rev / 2, counts_per_rev) - counts_per_rev / 2;
}

/// Difference now - prev of a hardware counter that wraps from modulus-1 to 0, taken as the
/// shortest way round (|delta| < modulus/2).
[[nodiscard]] constexpr std::int64_t counter_delta(std::uint64_t now, std::uint64_t prev,
                                                   std::uint64_t modulus) {
  const auto m = static_cast<std::int64_t>(modulus);
  const auto d =
      static_cast<std::int64_t>(now % modulus) - static_cast<std::int64_t>(prev % modulus);
  return wrap_count_error(d, m);
}

/// The joint angle of a count cell: offset_rad is the angle of the lower boundary of cell 0
/// (the index cell, or the cell at start-up without index); the angle reported is the cell's
/// centre, so the quantization error is zero-mean (+-half a count). Result in [-pi, pi).
[[nodiscard]] inline double counts_to_angle_rad(std::int64_t count, std::uint32_t counts_per_rev,
                                                std::int8_t direction, double offset_rad) {
  const std::int64_t c = wrap_count(count, counts_per_rev);
  const double step_rad = 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev);
  return wrap_pi(offset_rad +
                 static_cast<double>(direction) * (static_cast<double>(c) + 0.5) * step_rad);
}

/// A count to the joint angle, continuous over revolutions (the centre of the count cell).
[[nodiscard]] inline double counts_to_continuous_angle_rad(std::int64_t count,
                                                           std::uint32_t counts_per_rev,
                                                           std::int8_t direction,
                                                           double offset_rad) {
  const double step_rad = 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev);
  return offset_rad +
         static_cast<double>(direction) * (static_cast<double>(count) + 0.5) * step_rad;
}

/// Count rate (counts/s) to joint rate.
[[nodiscard]] inline double counts_to_rate_rad_s(double counts_per_s, std::uint32_t counts_per_rev,
                                                 std::int8_t direction) {
  return static_cast<double>(direction) * counts_per_s * 2.0 * std::numbers::pi /
         static_cast<double>(counts_per_rev);
}

}  // namespace gimbal::drivers::encoder
