// The bare-metal board support of platform/mcu: memory, stack and the start-up heap.
//
// - The linker script (mps2_an500.ld) places one 32 KB main stack; Reset_Handler paints it
//   with kStackPaint before main(), so stack_high_water_bytes() is the deepest the stack has
//   been since reset. StackProbe repaints the unused part below the caller's frame, so that
//   the depth of one call can be measured (docs/mcu.md).
// - Heap: malloc (the board's bump allocator, replacing newlib's) serves a 16 KB arena until
//   lock_heap(); after it every request fails (null, ENOMEM, counted in heap_refusals()), so
//   nothing can allocate after start-up. The portable core does not even reference malloc
//   (checked on the map file by tools/run-mcu-selftest); only the self-test harness calls
//   it, while it builds its scenario.
#pragma once

#include <cstddef>
#include <cstdint>

/// The image's entry point, called by Reset_Handler after the C++ start-up; its return value is
/// the semihosting exit status (C++ forbids calling main() itself).
extern "C" int gimbal_mcu_main();

namespace gimbal::platform::mcu {

inline constexpr std::uint32_t kStackPaint = 0xDEADBEEFU;

/// Bytes of the main stack ever used since reset (from the paint).
[[nodiscard]] std::size_t stack_high_water_bytes();
/// Size of the main stack (the linker script's __stack_size__).
[[nodiscard]] std::size_t stack_size_bytes();

/// Measures the stack one call uses: arm() paints the free stack below the current frame,
/// used_bytes() is how deep below that frame the paint was overwritten since.
class StackProbe {
 public:
  void arm();
  [[nodiscard]] std::size_t used_bytes() const;

 private:
  std::uintptr_t top_ = 0;  ///< the stack pointer when armed
};

/// From now on _sbrk refuses every request (no heap after start-up).
void lock_heap();
[[nodiscard]] bool heap_locked();
[[nodiscard]] std::size_t heap_used_bytes();  ///< taken from the arena before the lock
[[nodiscard]] std::uint32_t heap_refusals();  ///< _sbrk calls refused (after the lock or full)

}  // namespace gimbal::platform::mcu
