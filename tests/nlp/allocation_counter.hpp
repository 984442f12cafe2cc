#pragma once
// Counts heap allocations (malloc, calloc, realloc, and through them operator new and Eigen)
// while a ScopedAllocationCount is alive. Implemented in allocation_counter.cpp by interposing
// the C allocator in this test binary only.
#include <cstddef>

namespace contacto::testing {

std::size_t allocationCount();
void setAllocationCounting(bool on);

/// Counts the allocations made during its lifetime.
class ScopedAllocationCount {
 public:
  ScopedAllocationCount() : start_(allocationCount()) { setAllocationCounting(true); }
  ~ScopedAllocationCount() { setAllocationCounting(false); }
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace contacto::testing
