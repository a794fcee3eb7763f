// What one synchronisation of 2 threads costs on this machine: an OpenMP barrier, an empty
// parallel region (fork and join), and the engine's spinning barrier (engine/core/
// spin_barrier.hpp, the one inside the pair forces' region), each repeated in a tight loop.
//   g++ -O2 -fopenmp -Iengine bench/diagnostics/sync_cost.cpp -o /tmp/sync_cost && /tmp/sync_cost 200000
// docs/performance.md#noise and #spin-barrier. (A spinning barrier of this file's own, the
// same sense-reversing pair of atomics, timed with and without a pause in its loop, took
// 0.069 and 0.080 us.)
#include <omp.h>

#include <cstdio>
#include <cstdlib>

#include "core/spin_barrier.hpp"

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 200000;
  if (reps < 4) {
    std::fprintf(stderr, "usage: sync_cost [repeats >= 4]\n");
    return 2;
  }
  double t0 = omp_get_wtime();
#pragma omp parallel num_threads(2)
  for (int r = 0; r < reps; ++r) {
#pragma omp barrier
  }
  const double barrier = (omp_get_wtime() - t0) / reps;
  const int regions = reps / 4;
  t0 = omp_get_wtime();
  for (int r = 0; r < regions; ++r) {
#pragma omp parallel num_threads(2)
    { asm volatile(""); }
  }
  const double region = (omp_get_wtime() - t0) / regions;
  dem::SpinBarrier spin;
  t0 = omp_get_wtime();
#pragma omp parallel num_threads(2)
  {
    bool sense = false;
    for (int r = 0; r < reps; ++r) spin.wait(omp_get_num_threads(), sense);
  }
  const double spinning = (omp_get_wtime() - t0) / reps;
  std::printf("OpenMP barrier %.3f us, empty parallel region %.3f us, the engine's spinning "
              "barrier %.3f us\n",
              barrier * 1e6, region * 1e6, spinning * 1e6);
}
