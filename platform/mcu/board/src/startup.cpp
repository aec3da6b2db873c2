// Reset and exception entry of the image: the vector table (the initial stack pointer is the
// linker script's first word), .data copy, .bss zero, the FPU on, the stack painted, the static
// constructors, gimbal_mcu_main(), and its status out through semihosting. Every fault prints
// its name and exits with status 3, so that a crashing image ends the emulator instead of
// hanging it.
#include <cstddef>
#include <cstdint>

#include "gimbal/platform/mcu/board.hpp"
#include "gimbal/platform/mcu/semihosting.hpp"

// Linker-script symbols (platform/mcu/board/mps2_an500.ld).
extern "C" {
extern std::uint32_t __data_load__[];
extern std::uint32_t __data_start__[];
extern std::uint32_t __data_end__[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];
extern std::uint32_t __stack_limit__[];
extern std::uint32_t __stack_top__[];
using InitFn = void (*)();
extern InitFn __init_array_start[];
extern InitFn __init_array_end[];
}

/// The application entry (the image defines it; C++ forbids calling main()).
extern "C" int gimbal_mcu_main();

namespace gimbal::platform::mcu {

namespace {

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

constexpr std::uintptr_t kCpacr = 0xE000'ED88U;

std::uintptr_t stack_pointer() {
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

/// Paints [__stack_limit__, below - 16) with kStackPaint (16 bytes of slack under the caller).
void paint_stack_below(std::uintptr_t below) {
  auto* p = __stack_limit__;
  auto* const end = reinterpret_cast<std::uint32_t*>((below - 16U) & ~std::uintptr_t{3});
  while (p < end) {
    *p++ = kStackPaint;
  }
}

/// The lowest stack word written since reset, as far as the paint shows it (a StackProbe
/// repaints: it folds what the paint showed into this first).
const std::uint32_t* g_lowest_used = nullptr;

const std::uint32_t* first_unpainted() {
  const std::uint32_t* p = __stack_limit__;
  while (p < __stack_top__ && *p == kStackPaint) {
    ++p;
  }
  return p;
}

void note_lowest(const std::uint32_t* p) {
  if (g_lowest_used == nullptr || p < g_lowest_used) {
    g_lowest_used = p;
  }
}

[[noreturn]] void fault(const char* what) {
  write0("fault: ");
  write0(what);
  write0("\n");
  exit(3);
}

}  // namespace

std::size_t stack_size_bytes() {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top__) -
                                  reinterpret_cast<std::uintptr_t>(__stack_limit__));
}

std::size_t stack_high_water_bytes() {
  note_lowest(first_unpainted());
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top__) -
                                  reinterpret_cast<std::uintptr_t>(g_lowest_used));
}

void StackProbe::arm() {
  note_lowest(first_unpainted());  // keep the image's high-water mark across the repaint
  top_ = stack_pointer();
  paint_stack_below(top_);
}

std::size_t StackProbe::used_bytes() const {
  const std::uint32_t* p = first_unpainted();
  note_lowest(p);
  const auto lowest = reinterpret_cast<std::uintptr_t>(p);
  return lowest < top_ ? static_cast<std::size_t>(top_ - lowest) : 0U;
}

}  // namespace gimbal::platform::mcu

namespace mcu = gimbal::platform::mcu;

extern "C" {

[[noreturn]] void Reset_Handler() {
  // Full access to CP10/CP11 (the FPU) before any floating-point instruction.
  mcu::reg(mcu::kCpacr) |= (0xFU << 20U);
  asm volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) {
    *dst++ = *src++;
  }
  for (std::uint32_t* dst = __bss_start__; dst < __bss_end__;) {
    *dst++ = 0;
  }
  mcu::paint_stack_below(mcu::stack_pointer());
  for (InitFn* f = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  mcu::exit(gimbal_mcu_main());
}

void NMI_Handler() { mcu::fault("NMI"); }
void HardFault_Handler() { mcu::fault("HardFault"); }
void MemManage_Handler() { mcu::fault("MemManage"); }
void BusFault_Handler() { mcu::fault("BusFault"); }
void UsageFault_Handler() { mcu::fault("UsageFault"); }
void Unexpected_Handler() { mcu::fault("unexpected exception"); }
void SysTick_Handler();  // platform/mcu/board/src/systick_clock.cpp

using Vector = void (*)();
// Entries 1-15 of the Cortex-M vector table (entry 0, the initial MSP, is in the linker script).
__attribute__((section(".isr_vector"), used)) const Vector g_vector_table[15] = {
    Reset_Handler,       // 1 reset
    NMI_Handler,         // 2
    HardFault_Handler,   // 3
    MemManage_Handler,   // 4
    BusFault_Handler,    // 5
    UsageFault_Handler,  // 6
    nullptr,             // 7-10 reserved
    nullptr,
    nullptr,
    nullptr,
    Unexpected_Handler,  // 11 SVCall
    Unexpected_Handler,  // 12 DebugMonitor
    nullptr,             // 13 reserved
    Unexpected_Handler,  // 14 PendSV
    SysTick_Handler,     // 15 SysTick
};

}  // extern "C"
