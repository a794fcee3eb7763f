#pragma once
// One-sided contacts (a particle against a wall or a tool), added to their particles in
// candidate order, so the sums do not depend on the thread count. Tools compute each
// candidate's force into its own slot in parallel, then add them here on one thread; walls,
// whose candidates are sorted by particle, split them into runs of whole particles
// (particleRun) and add each force as it is computed.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/thread_split.hpp"
#include "dem/particle_state.hpp"

namespace dem {

// Candidates [k0, k1) added to their particles in candidate order.
template <bool kRotation>
inline void addCandidateRange(ParticleState& p, const std::vector<int32_t>& slot,
                              const std::vector<double>& fx, const std::vector<double>& fy,
                              const std::vector<double>& fz, const std::vector<double>& tx,
                              const std::vector<double>& ty, const std::vector<double>& tz,
                              std::size_t k0, std::size_t k1) {
  for (std::size_t k = k0; k < k1; ++k) {
    const int32_t i = slot[k];
    p.fx[i] += fx[k];
    p.fy[i] += fy[k];
    p.fz[i] += fz[k];
    if constexpr (kRotation) {
      p.tx[i] += tx[k];
      p.ty[i] += ty[k];
      p.tz[i] += tz[k];
    }
  }
}

// All candidates, on one thread (any order of slots).
template <bool kRotation>
inline void addCandidateForces(ParticleState& p, const std::vector<int32_t>& slot,
                               const std::vector<double>& fx, const std::vector<double>& fy,
                               const std::vector<double>& fz, const std::vector<double>& tx,
                               const std::vector<double>& ty, const std::vector<double>& tz) {
  addCandidateRange<kRotation>(p, slot, fx, fy, fz, tx, ty, tz, 0, slot.size());
}

// The run [k0, k1) of candidates that thread t of nt takes in a list sorted by particle slot
// (walls: collected particle by particle, in ascending slot): the candidates of the particles
// `split` gives the thread (over n particles; core/thread_split.hpp), so each particle's
// candidates are on one thread, in order, and on the thread that summed its pair forces.
inline std::pair<std::size_t, std::size_t> particleRun(const std::vector<int32_t>& slot,
                                                       const ThreadSplit& split, int t, int nt,
                                                       int64_t n) {
  const auto [i0, i1] = split.range(t, nt, n);
  const auto at = [&](int64_t i) {
    return std::size_t(std::lower_bound(slot.begin(), slot.end(), i) - slot.begin());
  };
  return {at(i0), t + 1 == nt ? slot.size() : at(i1)};
}

}  // namespace dem
