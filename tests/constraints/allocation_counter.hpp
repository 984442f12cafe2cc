#pragma once
// Counts heap allocations (malloc, calloc, realloc: operator new and Eigen both go through them)
// in this test binary. Implemented in allocation_counter.cpp by interposing the C allocator.
#include <cstddef>

namespace contacto::testing {

/// Number of malloc/calloc/realloc calls so far (counted from program start).
std::size_t allocationCount();

}  // namespace contacto::testing
