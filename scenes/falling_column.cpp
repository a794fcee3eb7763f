#include "scenes/falling_column.hpp"

#include <random>

#include "scenes/glass_box.hpp"

namespace dem::scenes {

std::shared_ptr<Model> fallingColumnModel() {
  return glassBoxModel(Vec3(13e-3, 13e-3, 40e-3), -500.0, 3);
}

void fillFallingColumn(World& w, uint64_t seed, bool spins, double spacing, double offset) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Vec3 x = (Vec3(i, j, k) + Vec3::Constant(offset)) * spacing +
                       0.005e-3 * Vec3(u(rng), u(rng), u(rng));
        const int64_t id = w.addParticle(x, 0.5e-3 * (1 + 0.1 * u(rng)), 0,
                                         0.1 * Vec3(u(rng), u(rng), u(rng)));
        if (!spins) continue;
        ParticleState& p = w.editParticles();
        p.wx[std::size_t(id)] = 200 * u(rng);
        p.wy[std::size_t(id)] = 200 * u(rng);
        p.wz[std::size_t(id)] = 200 * u(rng);
      }
}

}  // namespace dem::scenes
