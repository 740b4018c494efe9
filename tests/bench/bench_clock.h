#pragma once
// CPU clocks for the benchmarks' counters: on a shared machine wall time also counts the time other
// processes had the core, so the *_cpu counters are the ones to compare across runs.
#include <ctime>

namespace gp::bench {

inline double cpuClock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
inline double threadCpu() { return cpuClock(CLOCK_THREAD_CPUTIME_ID); }    // s, this thread
inline double processCpu() { return cpuClock(CLOCK_PROCESS_CPUTIME_ID); }  // s, every thread

}  // namespace gp::bench
