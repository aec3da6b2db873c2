// Test helpers: message values placed by fraction of each signal's DBC range.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/messages.hpp"

namespace gimbal::drivers::can::test {

/// Every signal at min + frac * (max - min) (flags: frac >= 0.5), in the struct's SI unit.
template <class M>
M make_at(double frac) {
  M m{};
  for_each_signal(m, [&](const SignalSpec& s, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    // The edge itself at frac 1 (min + (max - min) can round one ulp past max).
    const double phys = frac >= 1.0 ? s.max : s.min + frac * (s.max - s.min);
    if constexpr (std::is_same_v<T, bool>) {
      field = frac >= 0.5;
    } else if constexpr (std::is_same_v<T, double>) {
      field = phys * s.si_per_unit;
    } else {
      field = static_cast<T>(std::llround(phys));
    }
  });
  return m;
}

}  // namespace gimbal::drivers::can::test
