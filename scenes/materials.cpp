#include "scenes/materials.hpp"

namespace dem::scenes {

PairParams pairParams(double kn, double kt, double e, double muS, double muR) {
  PairParams p;
  p.kn = kn;
  p.kt = kt;
  p.e = e;
  p.muS = muS;
  p.muR = muR;
  return p;
}

std::shared_ptr<Model> beadsAndWallModel(const Material& beads, const std::string& wall,
                                         const PairParams& law) {
  auto m = std::make_shared<Model>();
  const int b = m->materials.add(beads);
  const int w = m->materials.add({wall, 0.0});
  m->materials.setPair(b, b, law);
  m->materials.setPair(b, w, law);
  return m;
}

}  // namespace dem::scenes
