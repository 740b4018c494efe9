#pragma once
// CPU clocks for the benchmarks' counters: on a shared machine wall time also counts the time other
// processes had the core, so the *_cpu counters are the ones to compare across runs.
#include <ctime>
#if defined(__linux__)
#include <sys/resource.h>
#endif

namespace gp::bench {

inline double cpuClock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
inline double threadCpu() { return cpuClock(CLOCK_THREAD_CPUTIME_ID); }    // s, this thread
inline double processCpu() { return cpuClock(CLOCK_PROCESS_CPUTIME_ID); }  // s, every thread

// This thread's time in the kernel and its page faults so far (zero where not available): first
// touching fresh memory is kernel time, which on this project's virtual machines moves by several
// times between identical runs.
struct KernelUse {
  double systemSeconds = 0;
  double faults = 0;
};
inline KernelUse threadKernelUse() {
#if defined(__linux__)
  rusage u{};
  if (getrusage(RUSAGE_THREAD, &u) == 0)
    return {static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec),
            static_cast<double>(u.ru_minflt + u.ru_majflt)};
#endif
  return {};
}

}  // namespace gp::bench
