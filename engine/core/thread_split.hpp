#pragma once
// How the particles are split between the threads of a team, shared by every loop over
// particles in a step. The pair forces' plan cuts the particles by work and by each thread's
// measured pace (contact/pair_forces.hpp), so its cut moves away from the middle: in a plate
// drag it sat at 0.55-0.60 of the particles. A loop split evenly beside it gives the particles
// between the two cuts to the other thread, and every step their state and force lines cross
// between the cores twice (written by one, read by the other), each trip as slow as a load
// from memory on these machines (docs/performance.md#thread-split). The integration and the
// walls follow the pair plan's cut instead. The split never changes a result: every such loop
// computes each particle on its own, whichever thread does it.
#include <cstdint>
#include <utility>
#include <vector>

namespace dem {

struct ThreadSplit {
  // thread t of the plan's team takes particles [start[t], start[t + 1]); empty: none yet
  std::vector<int64_t> start;

  // The particles of thread t of a team of nt over n particles: the plan's run when the plan
  // is for that team and those particles, else an even split.
  std::pair<int64_t, int64_t> range(int t, int nt, int64_t n) const {
    if (start.size() == std::size_t(nt) + 1 && start.front() == 0 && start.back() == n)
      return {start[std::size_t(t)], start[std::size_t(t) + 1]};
    return {n * t / nt, n * (t + 1) / nt};
  }
};

}  // namespace dem
