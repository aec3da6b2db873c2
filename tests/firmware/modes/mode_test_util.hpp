// Helpers for the mode-machine tests: conditions and commands by name, and a walk to any mode
// through legal transitions only.
#pragma once

#include <cstdint>

#include "gimbal/firmware/modes/mode_machine.hpp"

namespace gimbal::fw::test {

constexpr std::uint64_t kMs = 1'000'000;

inline ModeConditions healthy() {
  return {.drivers_ready = true,
          .ins_healthy = true,
          .encoders_healthy = true,
          .estimator_aligned = true,
          .fatal_fault = false};
}

inline ModeConditions booting() { return {}; }

inline ModeConditions unaligned() {
  ModeConditions c = healthy();
  c.estimator_aligned = false;
  return c;
}

inline ModeConditions fatal() {
  ModeConditions c = healthy();
  c.fatal_fault = true;
  return c;
}

inline drivers::can::CmdMode req(Mode m) {
  drivers::can::CmdMode c{};
  c.mode_req = static_cast<std::uint32_t>(m);
  return c;
}

inline drivers::can::CmdMode no_change() { return drivers::can::CmdMode{}; }

/// Walks a reset machine to `target` at times 1, 2, 3, 4 ms; returns the time of the last call.
inline std::uint64_t drive_to(ModeMachine& m, Mode target) {
  m.reset();
  if (target == Mode::kBoot) {
    return 0;
  }
  if (target == Mode::kSafe) {
    static_cast<void>(m.command(req(Mode::kSafe), booting(), 1 * kMs));
    return 1 * kMs;
  }
  m.step(unaligned(), 1 * kMs);  // BOOT -> ALIGN
  if (target == Mode::kAlign) {
    return 1 * kMs;
  }
  m.step(unaligned(), 2 * kMs);  // ALIGN sees the estimator not aligned yet
  m.step(healthy(), 3 * kMs);    // ALIGN -> STABILIZE
  if (target == Mode::kStabilize) {
    return 3 * kMs;
  }
  static_cast<void>(m.command(req(target), healthy(), 4 * kMs));  // SLEW or CAGE
  return 4 * kMs;
}

}  // namespace gimbal::fw::test
