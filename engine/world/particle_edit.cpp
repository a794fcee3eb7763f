#include "world/particle_edit.hpp"

#include <algorithm>

#include "world/world_core.hpp"

namespace dem {

std::size_t removeParticles(World& w, const std::vector<int64_t>& ids) {
  WorldCore& c = coreOf(w);
  std::vector<int64_t> sorted(ids);
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> flag(c.particles.size(), 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.particles.size(); ++i)
    if (std::binary_search(sorted.begin(), sorted.end(), c.particles.id[i])) {
      flag[i] = 1;
      ++n;
    }
  if (n == 0) return 0;
  c.removeParticlesIf(flag);
  c.invalidate();
  return n;
}

}  // namespace dem
