// What one synchronisation of 2 threads costs on this machine: an OpenMP barrier, an empty
// parallel region (fork and join), and a sense-reversing barrier of two atomics that spins
// (with and without pause), each repeated in a tight loop.
//   g++ -O2 -fopenmp bench/diagnostics/sync_cost.cpp -o /tmp/sync_cost && /tmp/sync_cost 200000
// docs/performance.md, after change 20.
#include <immintrin.h>
#include <omp.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace {

struct SpinBarrier {
  alignas(64) std::atomic<int> arrived{0};
  alignas(64) std::atomic<int> sense{0};
  int threads;
  explicit SpinBarrier(int n) : threads(n) {}
  template <bool kPause>
  void wait(int& mine) {
    mine ^= 1;
    if (arrived.fetch_add(1, std::memory_order_acq_rel) == threads - 1) {
      arrived.store(0, std::memory_order_relaxed);
      sense.store(mine, std::memory_order_release);
    } else {
      while (sense.load(std::memory_order_acquire) != mine)
        if constexpr (kPause) _mm_pause();
    }
  }
};

template <bool kPause>
double spinBarrier(int reps) {
  SpinBarrier b(2);
  const double t0 = omp_get_wtime();
#pragma omp parallel num_threads(2)
  {
    int mine = 0;
    for (int r = 0; r < reps; ++r) b.wait<kPause>(mine);
  }
  return (omp_get_wtime() - t0) / reps;
}

}  // namespace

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
  const double pause = spinBarrier<true>(reps), spin = spinBarrier<false>(reps);
  std::printf("OpenMP barrier %.3f us, empty parallel region %.3f us, spinning barrier %.3f us "
              "(with pause), %.3f us (without)\n",
              barrier * 1e6, region * 1e6, pause * 1e6, spin * 1e6);
}
