// The Cortex-M SysTick as the hal's monotonic clock and tick waiter (STYLE.md 7: time is
// injected). SysTick counts the processor clock down from a 24-bit reload; its wrap interrupt
// extends it to 64 bits, so now_ns() never decreases. The processor clock is given at
// construction (25 MHz on QEMU's mps2-an500: the FPGA's SYSCLK drives the M7's cpuclk).
//
// Under qemu-system-arm -icount shift=0 every guest instruction advances the virtual clock by
// 1 ns, so a SysTick interval is an instruction count: ticks() * 1e9 / core_clock_hz
// instructions (40 per tick at 25 MHz); docs/mcu.md uses this for the per-call figures.
//
// One instance per image (it owns the SysTick_Handler's counter); start() before use.
#pragma once

#include <cstdint>
#include <expected>

#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/status.hpp"
#include "gimbal/hal/tick_waiter.hpp"

namespace gimbal::platform::mcu {

class SysTickClock final : public hal::MonotonicClock {
 public:
  explicit SysTickClock(std::uint32_t core_clock_hz) : core_clock_hz_(core_clock_hz) {}
  /// Programs SysTick: processor clock, reload 2^24 - 1, wrap interrupt on.
  void start();
  /// Raw 64-bit count of processor-clock ticks since start().
  [[nodiscard]] std::uint64_t ticks() const;
  [[nodiscard]] std::uint32_t core_clock_hz() const { return core_clock_hz_; }

 private:
  std::uint64_t DoNowNs() override;
  std::uint32_t core_clock_hz_;
};

/// Waits by sleeping (WFI) until the SysTick clock reaches the deadline; every SysTick wrap
/// and any other interrupt wakes it to check again.
class SysTickWaiter final : public hal::TickWaiter {
 public:
  explicit SysTickWaiter(SysTickClock& clock) : clock_(clock) {}

 private:
  gimbal::Result<std::uint64_t, hal::Error> DoWaitUntil(std::uint64_t deadline_ns) override;
  [[nodiscard]] std::uint64_t DoMinPeriodNs() const override;
  SysTickClock& clock_;
};

}  // namespace gimbal::platform::mcu
