#pragma once
// One-sided contacts (a particle against a wall or a tool), added to their particles in
// candidate order, so the sums do not depend on the thread count. In a step each thread adds
// those of its own particles (kPhaseOwnedForces): walls, whose candidates are sorted by
// particle, take the run of its particles (candidateRun) and add each force as it is
// computed; a tool, whose candidates are sorted by id, has one candidate per particle.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/thread_split.hpp"

namespace dem {

// The run [k0, k1) of the candidates of particles [i0, i1) in a list sorted by particle slot
// (walls: collected particle by particle, in ascending slot): each particle's candidates are
// consecutive, in order.
inline std::pair<std::size_t, std::size_t> candidateRun(const std::vector<int32_t>& slot,
                                                        int64_t i0, int64_t i1) {
  const auto at = [&](int64_t i) {
    return std::size_t(std::lower_bound(slot.begin(), slot.end(), i) - slot.begin());
  };
  return {at(i0), at(i1)};
}

// The run that thread t of nt takes: the candidates of the particles `split` gives the thread
// (over n particles; core/thread_split.hpp), on the thread that summed their pair forces.
inline std::pair<std::size_t, std::size_t> particleRun(const std::vector<int32_t>& slot,
                                                       const ThreadSplit& split, int t, int nt,
                                                       int64_t n) {
  const auto [i0, i1] = split.range(t, nt, n);
  return candidateRun(slot, i0, i1);
}

}  // namespace dem
