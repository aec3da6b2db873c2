// The heap and the few system calls newlib's libc wants on bare metal.
//
// Heap: newlib's malloc is replaced (malloc, free, calloc, realloc and their _r forms, so
// none of newlib's allocator is linked) by a bump allocator over the linker script's 16 KB
// arena. Until lock_heap() it serves requests (free() does not reuse memory: start-up builds
// objects that live for the whole run); after lock_heap() every request fails (null, ENOMEM)
// and is counted, so nothing can allocate after start-up, including from memory freed
// earlier (newlib's own malloc would have served that from its free lists). _sbrk always
// fails. operator new is replaced too: on a null malloc it reports and exits (status 4)
// instead of throwing (no exceptions here).
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include "gimbal/platform/mcu/board.hpp"
#include "gimbal/platform/mcu/semihosting.hpp"

extern "C" {
extern std::uint8_t __heap_start__[];
extern std::uint8_t __heap_end__[];
}

namespace gimbal::platform::mcu {

namespace {

constexpr std::size_t kAlign = 8;
std::size_t g_used = 0;  // bytes of the arena handed out (headers included)
bool g_heap_locked = false;
std::uint32_t g_heap_refusals = 0;

/// Each block is preceded by its size (8 bytes, to keep the payload 8-aligned).
void* bump_allocate(std::size_t n) {
  const std::size_t need = kAlign + ((n + kAlign - 1U) & ~(kAlign - 1U));
  const auto arena = static_cast<std::size_t>(__heap_end__ - __heap_start__);
  if (g_heap_locked || n > arena || need > arena - g_used) {
    ++g_heap_refusals;
    errno = ENOMEM;
    return nullptr;
  }
  std::uint8_t* const block = __heap_start__ + g_used;
  g_used += need;
  const std::size_t size = n;
  std::memcpy(block, &size, sizeof size);
  return block + kAlign;
}

std::size_t block_size(const void* p) {
  std::size_t size = 0;
  std::memcpy(&size, static_cast<const std::uint8_t*>(p) - kAlign, sizeof size);
  return size;
}

}  // namespace

void lock_heap() { g_heap_locked = true; }
bool heap_locked() { return g_heap_locked; }
std::size_t heap_used_bytes() { return g_used; }
std::uint32_t heap_refusals() { return g_heap_refusals; }

}  // namespace gimbal::platform::mcu

namespace mcu = gimbal::platform::mcu;

struct _reent;

extern "C" {

void* malloc(std::size_t n) { return mcu::bump_allocate(n); }
void free(void* p) { (void)p; }
void* calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > static_cast<std::size_t>(-1) / size) {
    ++mcu::g_heap_refusals;
    errno = ENOMEM;
    return nullptr;
  }
  void* p = mcu::bump_allocate(count * size);
  if (p != nullptr) {
    std::memset(p, 0, count * size);
  }
  return p;
}
void* realloc(void* p, std::size_t n) {
  if (p == nullptr) {
    return mcu::bump_allocate(n);
  }
  const std::size_t old = mcu::block_size(p);
  if (n <= old) {
    return p;
  }
  void* q = mcu::bump_allocate(n);
  if (q != nullptr) {
    std::memcpy(q, p, old);
  }
  return q;
}
void* _malloc_r(_reent* r, std::size_t n) {
  (void)r;
  return malloc(n);
}
void _free_r(_reent* r, void* p) {
  (void)r;
  free(p);
}
void* _calloc_r(_reent* r, std::size_t count, std::size_t size) {
  (void)r;
  return calloc(count, size);
}
void* _realloc_r(_reent* r, void* p, std::size_t n) {
  (void)r;
  return realloc(p, n);
}

void* _sbrk(std::ptrdiff_t increment) {
  (void)increment;
  ++mcu::g_heap_refusals;
  errno = ENOMEM;
  return reinterpret_cast<void*>(-1);  // NOLINT(performance-no-int-to-ptr)
}

// What crtbegin.o would define (the image links with -nostartfiles): the DSO handle that
// libstdc++'s static destructors registration refers to.
void* __dso_handle = nullptr;

[[noreturn]] void _exit(int status) { mcu::exit(status); }
int _kill(int pid, int sig) {
  (void)pid;
  (void)sig;
  errno = EINVAL;
  return -1;
}
int _getpid() { return 1; }

}  // extern "C"

namespace {
[[noreturn]] void out_of_memory() {
  mcu::write0("fatal: operator new: out of memory (or the heap is locked after start-up)\n");
  mcu::exit(4);
}
void* allocate(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    out_of_memory();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
