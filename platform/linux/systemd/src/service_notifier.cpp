// READY=1, WATCHDOG=1 at half of WATCHDOG_USEC while healthy, STATUS= on a fatal fault.
#include "gimbal/platform/linux/service_notifier.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace gimbal::platform::linux_os {

WatchdogSchedule::WatchdogSchedule(std::optional<std::uint64_t> watchdog_usec)
    : interval_ns_(watchdog_usec ? *watchdog_usec * 1000U / 2U : 0U) {}

void WatchdogSchedule::fed(std::uint64_t now_ns) {
  started_ = true;
  next_ns_ = now_ns + interval_ns_;
}

void WatchdogSchedule::failed(std::uint64_t now_ns) {
  started_ = true;
  next_ns_ = now_ns + retry_ns();
}

ServiceNotifier::ServiceNotifier(SdNotifier notifier, std::optional<std::uint64_t> watchdog_usec)
    : notifier_(std::move(notifier)), schedule_(watchdog_usec) {}

ServiceNotifier ServiceNotifier::from_environment() {
  return {SdNotifier::from_environment(), watchdog_usec_from_environment()};
}

hal::Status ServiceNotifier::ready(std::string_view status) {
  const int n = std::snprintf(buffer_.data(), buffer_.size(), "READY=1\nSTATUS=%.*s",
                              static_cast<int>(status.size()), status.data());
  return send_buffer(n);
}

hal::Status ServiceNotifier::send_buffer(int n) {
  if (n < 0) {
    return std::unexpected(hal::Error::kInvalidArgument);
  }
  // snprintf truncates a long status: send what fits.
  const std::size_t len = std::min(static_cast<std::size_t>(n), buffer_.size() - 1);
  return notifier_.send(std::string_view(buffer_.data(), len));
}

void ServiceNotifier::after_tick(std::uint64_t now_ns, bool healthy, const char* reason) {
  if (fatal_ || !notifier_.enabled()) {
    return;
  }
  if (!healthy) {
    fatal_ = true;
    const int n =
        std::snprintf(buffer_.data(), buffer_.size(), "STATUS=fatal: %s; watchdog no longer fed",
                      reason != nullptr ? reason : "unknown");
    (void)send_buffer(n);  // best effort: the feeding ends either way
    return;
  }
  if (!schedule_.due(now_ns)) {
    return;
  }
  if (notifier_.send("WATCHDOG=1")) {
    ++watchdog_sent_;
    schedule_.fed(now_ns);
  } else {
    schedule_.failed(now_ns);
  }
}

hal::Status ServiceNotifier::stopping() { return notifier_.send("STOPPING=1"); }

}  // namespace gimbal::platform::linux_os
