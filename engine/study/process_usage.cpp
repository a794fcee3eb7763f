#include "study/process_usage.hpp"

#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <time.h>

namespace dem {

double processCpuSeconds() {
  timespec t{};
  return clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) == 0 ? double(t.tv_sec) + 1e-9 * double(t.tv_nsec)
                                                         : 0.0;
}

double peakMemoryBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    long long kb = 0;
    if (std::sscanf(line.c_str(), "VmHWM: %lld kB", &kb) == 1) return double(kb) * 1024.0;
  }
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? double(u.ru_maxrss) * 1024.0 : 0.0;
}

}  // namespace dem
