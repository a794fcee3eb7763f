// The spinning barrier of the pair forces' region (core/spin_barrier.hpp): no thread leaves a
// wait before every thread of its team has arrived, what a thread wrote before its wait is
// seen by every thread after it, and the barrier serves any number of waits in a row. Each
// thread writes its own slot with a plain store in every round and reads all the others'
// after the wait; a barrier that let one thread through early would show it a slot of the
// round before (and ThreadSanitizer, which runs this test, a race).
#include <catch2/catch.hpp>

#include <omp.h>

#include <vector>

#include "core/spin_barrier.hpp"

using namespace dem;

namespace {

// rounds of (write own slot, wait, read every slot, wait) on a team of `threads`; the number
// of slots that held another round's value when read
int staleReads(int threads, int rounds) {
  std::vector<int> slot(std::size_t(threads), -1);
  int stale = 0, team = 0;
  SpinBarrier barrier;
#pragma omp parallel num_threads(threads) reduction(+ : stale)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    if (t == 0) team = nt;
    bool sense = false;
    for (int r = 0; r < rounds; ++r) {
      slot[std::size_t(t)] = r;
      barrier.wait(nt, sense);
      for (int u = 0; u < nt; ++u) stale += slot[std::size_t(u)] != r;
      barrier.wait(nt, sense);  // nobody writes round r + 1 before all have read round r
    }
  }
  REQUIRE(team == threads);  // (the runtime gave the team asked for)
  return stale;
}

}  // namespace

TEST_CASE("a spinning barrier holds every thread until all have arrived", "[core][threads]") {
  for (int threads : {1, 2, 3, 4}) {
    INFO(threads << " threads");
    CHECK(staleReads(threads, threads == 1 ? 100 : 2000) == 0);
  }
}
