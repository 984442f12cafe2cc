#pragma once
// Counts heap allocations (malloc, calloc, realloc: operator new and Eigen both go through them)
// in a test binary: tests/testing/allocation_counter.cpp interposes the C allocator (linked into
// every test executable through contacto_testing; glibc keeps the real ones as __libc_*).
#include <cstddef>

namespace contacto::testing {

/// Number of malloc/calloc/realloc calls so far (counted from program start).
std::size_t allocationCount();

/// Counts the allocations made during its lifetime.
class ScopedAllocationCount {
 public:
  ScopedAllocationCount() : start_(allocationCount()) {}
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace contacto::testing
