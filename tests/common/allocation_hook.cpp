#include "allocation_hook.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<cmasim::test::AllocationHook> g_hook{nullptr};
}  // namespace

namespace cmasim::test {
void set_allocation_hook(AllocationHook hook) {
  g_hook.store(hook);
}
}  // namespace cmasim::test

// GCC sees malloc/free inside the replaced operators as a new/free mismatch: it is not one.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (cmasim::test::AllocationHook hook = g_hook.load(std::memory_order_relaxed)) hook(n);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
