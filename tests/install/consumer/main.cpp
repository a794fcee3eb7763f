// An outside program: builds a two-particle scene in code and checks the rebound.
#include <cmath>
#include <cstdio>

#include "dem/world.hpp"

int main() {
  auto m = std::make_shared<dem::Model>();
  const int g = m->materials.add({"glass", 2610});
  dem::PairParams pp;
  pp.kn = 1e5;
  pp.e = 0.5;
  m->materials.setPair(g, g, pp);
  m->timeStep.fractionOfContactTime = 1e-3;
  if (!m->validate()) return 1;
  dem::World w(m);
  w.addParticle(dem::Vec3(-0.000405, 0, 0), 0.0004, g, dem::Vec3(0.1, 0, 0));
  w.addParticle(dem::Vec3(0.000405, 0, 0), 0.0004, g, dem::Vec3(-0.1, 0, 0));
  if (!w.step(int64_t(1e-4 / 6e-9))) return 2;
  const auto& p = w.particles();
  const double e = std::fabs(p.vx[0] - p.vx[1]) / 0.2;
  std::printf("restitution %.4f\n", e);
  return std::fabs(e - 0.5) < 2e-3 ? 0 : 3;
}
