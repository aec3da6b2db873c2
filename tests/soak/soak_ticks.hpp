// A run of made-up ticks for the soak checker's tests: 2 kHz, STABILIZE and aligned, everything
// clean, each tick edited then checked.
#pragma once

#include <string>

#include "soak_invariants.hpp"

namespace gimbal::soak::test {

inline constexpr double kT = 0.0005;

/// A run of ticks at 2 kHz, STABILIZE and aligned, everything clean, fed to a checker.
class Ticks {
 public:
  Ticks() {
    o.mode = fw::Mode::kStabilize;
    o.aligned = true;
    o.encoders_valid = true;
    o.counters.resize(2);
    o.counters[0].name = "a";
    o.counters[1].name = "b";
  }
  /// The next tick: edit(o) first, then check.
  template <class F>
  void next(F&& edit) {
    o.t_s += kT;
    o.align_commanded = false;
    edit(o);
    checker.check(o);
  }
  void next() {
    next([](TickObservation&) {});
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) {
      next();
    }
  }
  [[nodiscard]] std::string first() const {
    return checker.violations().empty() ? "" : checker.violations().front().what;
  }
  TickObservation o;
  FatalLimits fatal{};
  CheckLimits limits{};
  InvariantChecker checker{fatal, limits};
};

}  // namespace gimbal::soak::test
