// Counts heap allocations in spacs-bench, so that allocations_per_step is
// counted, not assumed: every operator new in this process goes through here.
// The count is per thread: the hot path is the loop's thread, and an
// in-process run's recorder thread (which drains the ring off the hot path,
// and may grow its write buffer now and then) must not be charged to it.
#include <cstdlib>
#include <new>

#include "bench.hpp"

namespace {
thread_local std::uint64_t t_allocations = 0;
}

namespace spacs::bench {
std::uint64_t allocations() { return t_allocations; }
}  // namespace spacs::bench

void* operator new(std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  ++t_allocations;
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
