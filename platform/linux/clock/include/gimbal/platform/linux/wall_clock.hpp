// hal::WallClock on CLOCK_REALTIME (docs/platform/linux.md): the bias warm start's elapsed time
// across power cycles. A board without a time source boots at 1970 (or at its image's build
// time, with systemd): a time before kEarliestUnixTimeS is "not set" (kUnavailable), so the
// warm start does not age a save by a negative or a made-up time.
#pragma once

#include "gimbal/hal/wall_clock.hpp"

namespace gimbal::platform::linux_os {

/// 2026-01-01T00:00:00Z: no gimbal of this firmware ran earlier.
inline constexpr double kEarliestUnixTimeS = 1767225600.0;

class RealtimeWallClock final : public hal::WallClock {
 private:
  gimbal::Result<double, hal::Error> DoUnixTimeS() override;
};

}  // namespace gimbal::platform::linux_os
