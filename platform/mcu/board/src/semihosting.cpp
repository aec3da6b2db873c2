#include "gimbal/platform/mcu/semihosting.hpp"

#include <cstdint>

namespace gimbal::platform::mcu {

namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

/// One semihosting call: r0 = operation, r1 = argument, BKPT 0xAB (the M-profile trap).
std::uint32_t semihost(std::uint32_t op, const void* arg) {
  std::uint32_t ret = 0;
  asm volatile(
      "mov r0, %1\n\t"
      "mov r1, %2\n\t"
      "bkpt 0xAB\n\t"
      "mov %0, r0"
      : "=r"(ret)
      : "r"(op), "r"(arg)
      : "r0", "r1", "memory");
  return ret;
}

}  // namespace

void write0(const char* text) { (void)semihost(kSysWrite0, text); }

void exit(int status) {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  (void)semihost(kSysExitExtended, block);
  for (;;) {
    asm volatile("bkpt 0");  // no host: stop here
  }
}

}  // namespace gimbal::platform::mcu
