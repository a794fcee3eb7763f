#pragma once
// The scene the checkpoint fuzzer loads into (and make_checkpoint_seeds writes from): every
// particle effect and walls, so the walls' saved state is parsed too.
#include <memory>

#include "dem/model.hpp"

namespace dem::fuzz {

inline std::shared_ptr<const Model> checkpointModel() {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int s = m->materials.add({"steel", 0.0});
  PairParams p;
  p.kn = 1e5;
  p.kt = 2.5e4;
  p.e = 0.5;
  p.muS = 0.3;
  p.muR = 0.03;
  m->materials.setPair(g, g, p);
  m->materials.setPair(g, s, p);
  m->effects.gravity = m->effects.rotation = m->effects.friction = m->effects.rolling = true;
  m->effects.walls = true;
  const Aabb box{Vec3::Zero(), Vec3(4e-3, 4e-3, 8e-3)};
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.name = std::string(1, char('x' + a)) + (side ? "+" : "-");
      w.point = side ? box.hi : box.lo;
      w.normal = Vec3::Zero();
      w.normal[a] = side ? -1.0 : 1.0;
      w.material = s;
      m->walls.push_back(w);
    }
  m->container = box;
  m->timeStep.fractionOfContactTime = 0.05;
  m->sourceFile = "fuzz";
  return m;
}

}  // namespace dem::fuzz
