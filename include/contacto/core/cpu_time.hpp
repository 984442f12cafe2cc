#pragma once
// CPU time of the calling thread: what a solver's time budget is spent in. Wall time is not: on
// a shared machine a solve that waits for a core would run out of a wall-clock budget while
// having used a fraction of its CPU time (IPOPT's max_cpu_time is CPU time too).
#include <ctime>

namespace contacto {

/// CPU time (user + system) consumed so far by the calling thread [s]
/// (clock_gettime(CLOCK_THREAD_CPUTIME_ID)).
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace contacto
