// The allocation counter of the no-allocation tests: this header replaces the global allocation
// functions of the test binary that includes it (in exactly one of its files), and allocations()
// counts the calls.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace aic_test {
inline std::atomic<long> g_allocations{0};
inline long allocations() {
  return g_allocations.load();
}
}  // namespace aic_test

// None of them inlined: inlined into a test body, GCC 12 pairs the malloc and free inside them
// with the new and delete of the same expression and reports a false -Wmismatched-new-delete.
[[gnu::noinline]] void* operator new(std::size_t size) {
  aic_test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  return operator new(size);
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
