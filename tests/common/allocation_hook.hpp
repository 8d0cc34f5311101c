#pragma once
// A replaced global operator new for tests that watch allocations (link allocation_hook.cpp
// into the test executable). While a hook is set, every allocation reports its size to it.
#include <cstddef>

namespace cmasim::test {

using AllocationHook = void (*)(std::size_t bytes);

// nullptr: stop reporting. The hook must not allocate.
void set_allocation_hook(AllocationHook hook);

}  // namespace cmasim::test
