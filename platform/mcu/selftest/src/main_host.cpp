// gimbal-selftest: the closed-loop self-test on the host, printing the same summary as the
// Cortex-M7 image (tools/run-mcu-selftest compares them). Exit status 0: passed.
// Usage: gimbal-selftest [duration_s]
#include <cstdio>
#include <cstdlib>

#include "gimbal/platform/mcu/selftest/selftest.hpp"

int main(int argc, char** argv) {
  gimbal::selftest::SelftestConfig config;
  if (argc > 1) {
    config.duration_s = std::strtod(argv[1], nullptr);
    if (!(config.duration_s > 0.0 && config.duration_s <= 600.0)) {
      std::fputs("usage: gimbal-selftest [duration_s in (0, 600]]\n", stderr);
      return 2;
    }
  }
  static gimbal::selftest::ClosedLoopSelftest test(config);
  const gimbal::selftest::SelftestSummary s = test.run();
  gimbal::selftest::format_summary(config, s, [](const char* t) { std::fputs(t, stdout); });
  return s.failure == nullptr ? 0 : 1;
}
