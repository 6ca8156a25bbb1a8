#pragma once
// Replaces the global operator new/delete with versions that count allocations, so a test can
// show that a hot path allocates nothing. Include it in exactly one source file of a test
// executable (the replacement functions are program-wide and must be defined once).
// Not inlined, so GCC does not flag the malloc/free pair inside them as a new/delete mismatch.

#include <atomic>
#include <cstdlib>
#include <new>

namespace ilm::test {
/// Allocations made through operator new since the program started.
inline std::atomic<long> allocation_count{0};
}  // namespace ilm::test

[[gnu::noinline]] void* operator new(std::size_t size) {
  ++ilm::test::allocation_count;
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
