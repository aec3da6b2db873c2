// gimbal-fw as a systemd Type=notify service with a watchdog (docs/board.md, "The service").
//
// Contract:
// - ready() sends "READY=1\nSTATUS=<status>" once the firmware has started, before the first
//   tick; stopping() sends "STOPPING=1" when the loop has ended.
// - after_tick() is called from the main loop after each scheduler tick, never from a task:
//   while the loop runs and the firmware is healthy it sends "WATCHDOG=1" every half of
//   WATCHDOG_USEC (the first at the first tick), so a loop that stops ticking (stuck in a
//   task, blocked in the waiter) stops the feeding. The first call with healthy == false
//   sends "STATUS=fatal: <reason>" once and ends the feeding for good: systemd's watchdog
//   (WatchdogSec=) then kills the process and Restart=on-failure starts it again.
// - A send that fails is counted and retried a tenth of the interval later (never every
//   tick); error_message() keeps the last failure. No allocation after construction except
//   the failure message.
// - Time is injected (now_ns on any monotonic clock), so the schedule is tested without
//   sleeping.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gimbal/hal/status.hpp"
#include "gimbal/platform/linux/sd_notify.hpp"

namespace gimbal::platform::linux_os {

/// When WATCHDOG=1 is due: every interval_ns (half of WATCHDOG_USEC), the first at once.
class WatchdogSchedule {
 public:
  /// nullopt or 0: disabled.
  explicit WatchdogSchedule(std::optional<std::uint64_t> watchdog_usec);

  [[nodiscard]] bool enabled() const { return interval_ns_ > 0; }
  [[nodiscard]] std::uint64_t interval_ns() const { return interval_ns_; }
  [[nodiscard]] std::uint64_t retry_ns() const { return interval_ns_ / 10; }
  [[nodiscard]] bool due(std::uint64_t now_ns) const {
    return enabled() && (!started_ || now_ns >= next_ns_);
  }
  /// A WATCHDOG=1 went out at now_ns: the next one is due an interval later.
  void fed(std::uint64_t now_ns);
  /// The send failed at now_ns: try again retry_ns() later.
  void failed(std::uint64_t now_ns);

 private:
  std::uint64_t interval_ns_ = 0;
  std::uint64_t next_ns_ = 0;
  bool started_ = false;
};

class ServiceNotifier {
 public:
  ServiceNotifier(SdNotifier notifier, std::optional<std::uint64_t> watchdog_usec);
  /// NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID from the environment.
  [[nodiscard]] static ServiceNotifier from_environment();

  [[nodiscard]] bool enabled() const { return notifier_.enabled(); }
  [[nodiscard]] hal::Status ready(std::string_view status);
  void after_tick(std::uint64_t now_ns, bool healthy, const char* reason);
  [[nodiscard]] hal::Status stopping();

  /// False once a fatal fault ended the feeding (or when there is no watchdog).
  [[nodiscard]] bool feeding() const { return schedule_.enabled() && !fatal_; }
  [[nodiscard]] const WatchdogSchedule& schedule() const { return schedule_; }
  [[nodiscard]] std::uint64_t watchdog_sent() const { return watchdog_sent_; }
  [[nodiscard]] const SdNotifier& notifier() const { return notifier_; }
  [[nodiscard]] const std::string& error_message() const { return notifier_.error_message(); }

 private:
  hal::Status send_buffer(int n);  ///< the first n bytes of buffer_ (snprintf's result)

  SdNotifier notifier_;
  WatchdogSchedule schedule_;
  bool fatal_ = false;
  std::uint64_t watchdog_sent_ = 0;
  std::array<char, 160> buffer_{};  ///< READY / STATUS lines, built without the heap
};

}  // namespace gimbal::platform::linux_os
