#pragma once
// A counting global operator new for the no-allocation tests: include it in exactly one
// translation unit of a test executable, then compare emaphm::test::g_allocations before and
// after the code under test. The replacements pair malloc with free consistently.

#include <atomic>
#include <cstdlib>
#include <new>

namespace emaphm::test {
inline std::atomic<long> g_allocations{0};  ///< operator new calls so far
}  // namespace emaphm::test

// GCC's -Wmismatched-new-delete cannot see through the replaced operator new once inlined that
// malloc and free are paired.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  emaphm::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
