// The World builds from a code-made model, steps, and rebounds a binary impact with the
// configured restitution.
#include <catch2/catch.hpp>

#include "dem/world.hpp"

using namespace dem;

TEST_CASE("a head-on binary impact rebounds with restitution e", "[world]") {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  PairParams pp;
  pp.kn = 1e5;
  pp.e = 0.6;
  m->materials.setPair(g, g, pp);
  m->timeStep.fractionOfContactTime = 1e-3;
  World w(m);
  const double r = 0.4e-3, v0 = 0.1;
  w.addParticle(Vec3(-1.01 * r, 0, 0), r, g, Vec3(v0, 0, 0));
  w.addParticle(Vec3(1.01 * r, 0, 0), r, g, Vec3(-v0, 0, 0));
  REQUIRE(w.resolveTimeStep().ok());
  // the gap closes after 0.02 r / (2 v0) = 4e-5 s; run well past the end of the contact
  REQUIRE(w.step(int64_t(1e-4 / w.dt())).ok());
  const auto& p = w.particles();
  const int a = p.id[0] == 0 ? 0 : 1, b = 1 - a;  // slots change with sorting; ids do not
  CHECK((p.vx[b] - p.vx[a]) / (2 * v0) == Approx(0.6).margin(1e-3));
  CHECK(w.stats().contacts == 0);
}
