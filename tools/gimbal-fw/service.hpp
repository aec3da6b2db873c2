// gimbal-fw under systemd (Type=notify, WatchdogSec=): READY=1 once the firmware has
// started, WATCHDOG=1 from the main loop after the scheduler's ticks while no fatal fault is
// latched, STOPPING=1 at the end (platform/linux/systemd, docs/board.md "The service").
// Outside systemd (no NOTIFY_SOCKET) every call does nothing.
#pragma once

#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/platform/linux/service_notifier.hpp"

namespace gimbal::app {

class FirmwareService {
 public:
  FirmwareService() : notifier_(platform::linux_os::ServiceNotifier::from_environment()) {}

  /// READY=1 with "STATUS=running on <platform>, inner N Hz"; a warning on stderr if the
  /// notification cannot be sent (the firmware runs on: systemd then times the start out).
  void ready(const char* platform, const fw::FirmwareConfig& fc);
  /// Call after every scheduler tick, from the main loop (never from a task).
  void after_tick(const fw::Firmware& f, hal::MonotonicClock& clock) {
    const fw::HealthReactions& r = f.health().reactions();
    notifier_.after_tick(clock.now_ns(), !r.fatal, r.fatal_reason);
  }
  void stopping();

 private:
  platform::linux_os::ServiceNotifier notifier_;
};

}  // namespace gimbal::app
