#pragma once
// A barrier for the threads of one parallel region that spins on a cache line. libgomp's
// barrier makes the last thread to arrive call futex_wake, a system call, whether or not a
// thread sleeps: 1.2 us a barrier on these VMs against 0.07 us spinning
// (bench/diagnostics/sync_cost.cpp; docs/performance.md#spin-barrier). A waiter that has spun
// long yields its core, so that more threads than cores (tests run side by side, a sanitizer)
// still make progress; with OMP_WAIT_POLICY=passive (waiting threads should not spin, as
// the tests ask of OpenMP) it yields at once.
#include <strings.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dem {

class SpinBarrier {
 public:
  // One barrier per region, made before it (shared by the team). Each thread keeps its own
  // sense, false at the start of the region, and calls wait with the team's size; the
  // barrier is ready again when the last thread arrives, so the team may wait on it any
  // number of times.
  void wait(int threads, bool& sense) {
    sense = !sense;
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      released_.store(sense, std::memory_order_release);
      return;
    }
    const int spinsBeforeYield = spinsBeforeYieldOf();
    for (int spins = 0; released_.load(std::memory_order_acquire) != sense; ++spins) {
      if (spins < spinsBeforeYield) {
#if defined(__x86_64__) || defined(__i386__)
        _mm_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  // a few tenths of a millisecond of pauses, longer than a step waits on cores of its own;
  // none when OpenMP's waiting threads are asked not to spin
  static int spinsBeforeYieldOf() {
    static const int spins = [] {
      const char* policy = std::getenv("OMP_WAIT_POLICY");
      return policy && strcasecmp(policy, "passive") == 0 ? 0 : 1 << 14;
    }();
    return spins;
  }
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<bool> released_{false};
};

}  // namespace dem
