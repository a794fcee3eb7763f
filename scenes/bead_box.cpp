#include "scenes/bead_box.hpp"

#include <random>

#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

namespace dem::scenes {

std::shared_ptr<Model> beadModel(double kn, double e, const Aabb& box, double muS, double muR,
                                 bool openTop) {
  auto m = beadsAndWallModel({"glass", kGlassDensity}, "steel",
                             pairParams(kn, 0.25 * kn, e, muS, muR));
  EffectSet& fx = m->effects;
  fx.gravity = fx.rotation = fx.friction = fx.rolling = true;
  m->gravity = Vec3(0, 0, -9.81);
  if (box.size().norm() > 0.0) {
    fx.walls = true;
    addBoxWalls(*m, box, kWallMaterial);
    if (openTop) m->walls.pop_back();  // no z+ wall
  }
  m->timeStep.fractionOfContactTime = 0.05;
  m->sourceFile = "<hard test>";
  return m;
}

int latticeBed(World& w, int nx, int ny, int nz, double r, double spacing, const Vec3& lo,
               double jitter, double v0, uint64_t seed, double sizeJitter) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x = lo + (Vec3(i, j, k) + Vec3::Constant(0.5)) * spacing +
                       jitter * Vec3(u(rng), u(rng), u(rng));
        w.addParticle(x, r * (1.0 + sizeJitter * u(rng)), 0, v0 * Vec3(u(rng), u(rng), u(rng)));
        ++n;
      }
  return n;
}

}  // namespace dem::scenes
