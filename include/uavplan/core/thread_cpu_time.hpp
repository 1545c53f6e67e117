#pragma once
// The CPU time of the calling thread, beside the steady clock's wall time: a campaign flies
// its flights on several threads of a machine shared with other work, where a decision's
// wall time also counts the time it waited for a core.
#include <ctime>

namespace uavplan {

/// Seconds of CPU the calling thread has used; 0 where the system keeps no such clock.
inline double thread_cpu_seconds() noexcept {
#ifdef CLOCK_THREAD_CPUTIME_ID
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
#else
  return 0.0;
#endif
}

}  // namespace uavplan
