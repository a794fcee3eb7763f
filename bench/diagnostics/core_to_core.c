// How long a cache line takes to travel from one core to the other: two threads, pinned to
// cpu0 and cpu1, hand one flag back and forth. Every line that one thread of the step writes
// and the other reads (a partner across the thread split, a sum after the barrier, a result
// in the other thread's arena, the barrier itself) costs about one such trip.
// docs/performance.md quotes it for the 2-thread step on small beds.
//
//   cc -O2 -pthread -o /tmp/core_to_core bench/diagnostics/core_to_core.c && /tmp/core_to_core
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>

enum { kTrips = 2000000 };
static _Alignas(64) atomic_int flag = 0;

static void pin(int cpu) {
  cpu_set_t s;
  CPU_ZERO(&s);
  CPU_SET(cpu, &s);
  pthread_setaffinity_np(pthread_self(), sizeof s, &s);
}

static void* answer(void* unused) {  // on cpu1: 1 -> 0
  (void)unused;
  pin(1);
  for (int i = 0; i < kTrips; ++i) {
    while (atomic_load_explicit(&flag, memory_order_acquire) != 1) {
    }
    atomic_store_explicit(&flag, 0, memory_order_release);
  }
  return NULL;
}

int main(void) {
  pthread_t t;
  pthread_create(&t, NULL, answer, NULL);
  pin(0);  // on cpu0: 0 -> 1, then wait for the answer
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (int i = 0; i < kTrips; ++i) {
    atomic_store_explicit(&flag, 1, memory_order_release);
    while (atomic_load_explicit(&flag, memory_order_acquire) != 0) {
    }
  }
  clock_gettime(CLOCK_MONOTONIC, &b);
  pthread_join(t, NULL);
  const double ns = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / kTrips;
  printf("cpu0 -> cpu1 -> cpu0: %.1f ns a round trip, %.1f ns one way\n", ns, ns / 2);
  return 0;
}
