#include "scenes/box_walls.hpp"

namespace dem::scenes {

void addBoxWalls(Model& m, const Aabb& box, int material) {
  const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      Wall w;
      w.name = names[2 * a + s];
      w.point = s == 0 ? box.lo : box.hi;
      w.normal = Vec3::Zero();
      w.normal[a] = s == 0 ? 1.0 : -1.0;
      w.material = material;
      m.walls.push_back(w);
    }
  m.container = box;
}

}  // namespace dem::scenes
