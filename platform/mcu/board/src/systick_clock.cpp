#include "gimbal/platform/mcu/systick_clock.hpp"

#include <cstdint>

#include "gimbal/estimator/units.hpp"

namespace gimbal::platform::mcu {

namespace {

constexpr std::uintptr_t kSystCsr = 0xE000'E010U;
constexpr std::uintptr_t kSystRvr = 0xE000'E014U;
constexpr std::uintptr_t kSystCvr = 0xE000'E018U;
constexpr std::uint32_t kReload = 0x00FF'FFFFU;  // 24 bits
constexpr std::uint32_t kCsrEnable = 1U << 0U;
constexpr std::uint32_t kCsrTickInt = 1U << 1U;
constexpr std::uint32_t kCsrProcessorClock = 1U << 2U;
using est::units::kNsPerS;

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

volatile std::uint32_t g_wraps = 0;  // SysTick_Handler counts the wraps

}  // namespace

void SysTickClock::start() {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = kReload;
  reg(kSystCvr) = 0;
  g_wraps = 0;
  reg(kSystCsr) = kCsrEnable | kCsrTickInt | kCsrProcessorClock;
}

std::uint64_t SysTickClock::ticks() const {
  std::uint32_t hi = 0;
  std::uint32_t val = 0;
  do {  // a wrap between the two reads of the counter: read again
    hi = g_wraps;
    val = reg(kSystCvr);
  } while (hi != g_wraps);
  return static_cast<std::uint64_t>(hi) * (kReload + 1ULL) + (kReload - val);
}

std::uint64_t SysTickClock::DoNowNs() {
  const std::uint64_t t = ticks();
  return (t / core_clock_hz_) * kNsPerS + (t % core_clock_hz_) * kNsPerS / core_clock_hz_;
}

gimbal::Result<std::uint64_t, hal::Error> SysTickWaiter::DoWaitUntil(std::uint64_t deadline_ns) {
  // Busy wait: SysTick only interrupts at its 0.67 s wrap, too seldom to sleep on. A board
  // would arm a timer compare for the deadline and WFI instead.
  std::uint64_t now = clock_.now_ns();
  while (now < deadline_ns) {
    now = clock_.now_ns();
  }
  return now;
}

std::uint64_t SysTickWaiter::DoMinPeriodNs() const { return 10'000; }

}  // namespace gimbal::platform::mcu

extern "C" void SysTick_Handler() {
  gimbal::platform::mcu::g_wraps = gimbal::platform::mcu::g_wraps + 1U;
}
