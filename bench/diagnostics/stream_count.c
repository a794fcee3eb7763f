// How one core's streaming bandwidth depends on the number of arrays read at once: a sum
// over K arrays (each 1/K of the working set, offset so that no two alias in the caches),
// element by element, one of them written back. The step reads some 40 particle, list,
// history and result arrays in the same sweep (docs/performance.md#large-beds), and a
// working set past the L3 drops from about 20 GB/s at 16 streams to 5-10 at 24-48 here.
//
//   cc -O2 -march=native -o /tmp/stream_count bench/diagnostics/stream_count.c
//   taskset -c 0 /tmp/stream_count 400 3     (MB in all, repeats; then 8 50 for the L3)
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char** argv) {
  const size_t total = (size_t)(argc > 1 ? atol(argv[1]) : 400) << 20;
  const int reps = argc > 2 ? atoi(argv[2]) : 3;
  const int ks[] = {2, 4, 8, 12, 16, 24, 32, 40, 48};
  // doubles between arrays: 37 lines (prime to the 64 sets of a 4 KB stride), so element i of
  // each array falls in another cache set even when the arrays' size is a power of two
  const size_t pad = 8 * 37;
  double* buf = aligned_alloc(4096, ((total / 8 + 48 * pad) * 8 + 4095) / 4096 * 4096);
  if (!buf) return 1;
  for (size_t i = 0; i < total / 8 + 48 * pad; ++i) buf[i] = (double)i * 1e-9;
  double sink = 0.0;
  printf("streams   GB/s (%zu MB in all, best of %d)\n", total >> 20, reps);
  for (size_t t = 0; t < sizeof ks / sizeof *ks; ++t) {
    const int k = ks[t];
    const size_t n = total / 8 / (size_t)k;
    double* a[48];
    for (int q = 0; q < k; ++q) a[q] = buf + (size_t)q * (n + pad);
    double best = 1e30;
    for (int r = 0; r < reps; ++r) {
      const double t0 = now();
      for (size_t i = 0; i < n; ++i) {
        double x = 0.0;
        for (int q = 0; q < k; ++q) x += a[q][i];
        sink += x;
        a[0][i] = x * 1e-30;
      }
      const double dt = now() - t0;
      if (dt < best) best = dt;
    }
    printf("%7d   %5.1f\n", k, (double)total / best / 1e9);
  }
  free(buf);
  return sink == 42.0;
}
