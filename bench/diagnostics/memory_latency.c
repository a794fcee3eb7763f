// The memory hierarchy the step runs on: load-to-load latency by working-set size (a
// pointer chase through one random cycle of cache lines, so that no prefetcher can guess
// the next address) and the streaming bandwidth of one core (a triad a[i] = b[i] + s c[i]).
// docs/performance.md uses it to say where a bed leaves the caches and whether the step is
// bound by latency or by bandwidth.
//
//   cc -O2 -o /tmp/memory_latency bench/diagnostics/memory_latency.c
//   taskset -c 0 /tmp/memory_latency     (then taskset -c 1: the two vCPUs differ)
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static uint64_t rng = 88172645463325252ull;
static uint64_t next(void) {  // xorshift64
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return rng;
}

// ns per dependent load through a random cycle over `bytes` of 64-byte lines
static double chase(size_t bytes) {
  const size_t lines = bytes / 64;
  size_t* order = malloc(lines * sizeof(size_t));
  char* mem = aligned_alloc(64, lines * 64);
  if (!order || !mem) return -1.0;
  for (size_t i = 0; i < lines; ++i) order[i] = i;
  for (size_t i = lines - 1; i > 0; --i) {  // Fisher-Yates: one random cycle
    const size_t j = next() % (i + 1);
    const size_t t = order[i];
    order[i] = order[j];
    order[j] = t;
  }
  for (size_t i = 0; i < lines; ++i)
    *(void**)(mem + order[i] * 64) = mem + order[(i + 1) % lines] * 64;
  void* p = mem + order[0] * 64;
  const size_t loads = 20000000;
  for (size_t i = 0; i < lines; ++i) p = *(void**)p;  // warm
  const double t0 = now();
  for (size_t i = 0; i < loads; ++i) p = *(void**)p;
  const double t = now() - t0;
  if (p == NULL) printf("?");  // keeps the chase
  free(order);
  free(mem);
  return 1e9 * t / (double)loads;
}

// GB/s of a triad over three arrays of `bytes` each (best of 5)
static double triad(size_t bytes) {
  const size_t n = bytes / sizeof(double);
  double* a = aligned_alloc(64, n * sizeof(double));
  double* b = aligned_alloc(64, n * sizeof(double));
  double* c = aligned_alloc(64, n * sizeof(double));
  if (!a || !b || !c) return -1.0;
  for (size_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
  const int reps = (int)(2e9 / (double)bytes) + 1;
  double best = 1e30;
  for (int k = 0; k < 5; ++k) {
    const double t0 = now();
    for (int r = 0; r < reps; ++r)
      for (size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
    const double t = now() - t0;
    if (t < best) best = t;
  }
  volatile double sink = a[n / 2];
  (void)sink;
  free(a);
  free(b);
  free(c);
  return 3.0 * (double)bytes * reps / best / 1e9;
}

int main(void) {
  printf("working set   latency (ns per dependent load)\n");
  for (size_t kb = 256; kb <= 256 * 1024; kb *= 2) printf("%8zu KB   %6.1f\n", kb, chase(kb * 1024));
  printf("array size    triad bandwidth (GB/s, three arrays of that size)\n");
  const size_t sizes[] = {512 * 1024, 3u << 20, 512u << 20};
  for (int i = 0; i < 3; ++i) printf("%8zu KB   %6.1f\n", sizes[i] / 1024, triad(sizes[i]));
  return 0;
}
