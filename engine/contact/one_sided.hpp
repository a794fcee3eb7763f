#pragma once
// One-sided contacts (a particle against a wall or a tool): each candidate's force and torque
// are computed in parallel into its own slot, then added to its particle here, in candidate
// order, so the sums do not depend on the thread count.
#include <omp.h>

#include <cstdint>
#include <vector>

#include "core/parallel.hpp"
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

// All candidates of a list sorted by particle slot (walls: collected particle by particle),
// in parallel: each thread takes a run of whole particles, so each particle still adds its
// candidates in candidate order, on one thread. (Serial, this was 1.4% of a 2-thread plate
// drag's samples, with the other thread waiting.)
template <bool kRotation>
inline void addSortedCandidateForces(ParticleState& p, const std::vector<int32_t>& slot,
                                     const std::vector<double>& fx,
                                     const std::vector<double>& fy,
                                     const std::vector<double>& fz,
                                     const std::vector<double>& tx,
                                     const std::vector<double>& ty,
                                     const std::vector<double>& tz) {
  const std::size_t n = slot.size();
#pragma omp parallel if (n > std::size_t(kParallelMin))
  {
    const std::size_t nt = std::size_t(omp_get_num_threads());
    const std::size_t t = std::size_t(omp_get_thread_num());
    // the run [k0, k1) of thread t, both ends moved forward to a particle's first candidate
    auto start = [&](std::size_t k) {
      while (k > 0 && k < n && slot[k] == slot[k - 1]) ++k;
      return k;
    };
    const std::size_t k0 = start(n * t / nt), k1 = start(n * (t + 1) / nt);
    addCandidateRange<kRotation>(p, slot, fx, fy, fz, tx, ty, tz, k0, k1);
  }
}

}  // namespace dem
