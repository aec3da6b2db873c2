#include "service.hpp"

#include <cstdio>
#include <fmt/format.h>

namespace gimbal::app {

void FirmwareService::ready(const char* platform, const fw::FirmwareConfig& fc) {
  if (!notifier_.enabled()) {
    return;
  }
  const std::string status = fmt::format(
      "running on {}, inner {} Hz, watchdog {}", platform, fc.rates.inner_hz,
      notifier_.schedule().enabled()
          ? fmt::format("fed every {} ms", notifier_.schedule().interval_ns() / 1000000U)
          : std::string("off"));
  if (!notifier_.ready(status)) {
    std::fprintf(stderr, "gimbal-fw: warning: %s\n", notifier_.error_message().c_str());
  }
}

void FirmwareService::stopping() {
  if (notifier_.enabled() && !notifier_.stopping()) {
    std::fprintf(stderr, "gimbal-fw: warning: %s\n", notifier_.error_message().c_str());
  }
}

}  // namespace gimbal::app
