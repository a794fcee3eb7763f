#include "scenes/glass_box.hpp"

#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

namespace dem::scenes {

std::shared_ptr<Model> glassBoxModel(const Vec3& hi, double gz, int sortEvery) {
  auto m = beadsAndWallModel({"glass", kGlassDensity}, "wall",
                             pairParams(1e4, 2.5e3, 0.5, 0.3, 0.03));
  EffectSet& e = m->effects;
  e.gravity = e.rotation = e.friction = e.rolling = e.walls = true;
  Aabb box;
  box.lo = Vec3::Zero();
  box.hi = hi;
  addBoxWalls(*m, box, kWallMaterial);
  m->gravity = Vec3(0, 0, gz);
  m->timeStep.fractionOfContactTime = 0.05;
  m->neighbor.sortEvery = sortEvery;
  return m;
}

}  // namespace dem::scenes
