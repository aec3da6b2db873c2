// The time of day, kept across power cycles (a battery-backed RTC; Linux: CLOCK_REALTIME), for
// what must know how long the gimbal was off: the bias warm start (docs/estimator.md, "Warm
// start"). The monotonic clock (clock.hpp) paces everything else.
// Contract: seconds since the Unix epoch, finite; kUnavailable when the clock is not set (an RTC
// that lost its battery, a board before its first time sync), and the caller then trusts no
// elapsed time.
#pragma once

#include "gimbal/hal/result.hpp"
#include "gimbal/hal/status.hpp"

namespace gimbal::hal {

class WallClock {
 public:
  virtual ~WallClock() = default;
  [[nodiscard]] Result<double, Error> unix_time_s() { return DoUnixTimeS(); }

 private:
  virtual Result<double, Error> DoUnixTimeS() = 0;
};

}  // namespace gimbal::hal
