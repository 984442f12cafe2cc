// Interposes malloc/calloc/realloc for the test executable (glibc exports the real ones as
// __libc_*), so that allocations by Eigen (malloc) and operator new are both counted: an
// "allocates nothing" test must see every heap allocation, not only operator new.
#include "testing/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<std::size_t> g_count{0};
inline void note() { g_count.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  note();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

namespace contacto::testing {
std::size_t allocationCount() { return g_count.load(); }
}  // namespace contacto::testing
