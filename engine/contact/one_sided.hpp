#pragma once
// One-sided contacts (a particle against a wall or a tool): each candidate's force and torque
// are computed in parallel into its own slot, then added to its particle here, in candidate
// order, on one thread, so the sums do not depend on the thread count.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"

namespace dem {

template <bool kRotation>
inline void addCandidateForces(ParticleState& p, const std::vector<int32_t>& slot,
                               const std::vector<double>& fx, const std::vector<double>& fy,
                               const std::vector<double>& fz, const std::vector<double>& tx,
                               const std::vector<double>& ty, const std::vector<double>& tz) {
  const std::size_t n = slot.size();
  for (std::size_t k = 0; k < n; ++k) {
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

}  // namespace dem
