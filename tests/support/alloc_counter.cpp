#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

namespace gimbal::testing {
void start_counting_allocations() {
  g_allocations = 0;
  g_counting = true;
}
long stop_counting_allocations() {
  g_counting = false;
  return g_allocations.load();
}
}  // namespace gimbal::testing

extern "C" {
void* __real_malloc(std::size_t n);                 // NOLINT(bugprone-reserved-identifier)
void* __real_calloc(std::size_t n, std::size_t s);  // NOLINT(bugprone-reserved-identifier)
void* __real_realloc(void* p, std::size_t n);       // NOLINT(bugprone-reserved-identifier)
void* __wrap_malloc(std::size_t n) {                // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {  // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {  // NOLINT(bugprone-reserved-identifier)
  count();
  return __real_realloc(p, n);
}
}

// The replacement pair allocates with malloc and frees with free; GCC's mismatch warning does
// not see that new here is malloc.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  count();
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): every form of new and
// delete goes through malloc and free, so a sanitizer's allocator never sees a mixed pair.
void* operator new(std::size_t n, const std::nothrow_t& /*tag*/) noexcept {
  count();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept {
  return ::operator new(n, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t& /*tag*/) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t& /*tag*/) noexcept { std::free(p); }
#pragma GCC diagnostic pop
