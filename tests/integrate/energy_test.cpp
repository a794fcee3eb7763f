// Velocity Verlet is symplectic: an elastic (e = 1), frictionless gas of 1000 spheres in a
// box of walls, without gravity, keeps its total energy (kinetic + elastic, pairs and walls)
// over 1e5 steps and many collisions, with the pair results in single and in double precision
// (bench/pair_precision.sh reads the drift this prints for each).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "dem/world.hpp"
#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

// 1000 spheres of d = 1 mm at 10% solid fraction in a 17.4 mm box, random velocities
// (|v| <= 1 m/s), k_n giving about 1% overlap at 1 m/s.
World elasticGas(double stepsPerContact, PairResultPrecision precision) {
  auto m = std::make_shared<Model>();
  m->precision.pairResults = precision;
  const int g = m->materials.add({"glass", 2610});
  const int wm = m->materials.add({"wall", 0.0});
  m->materials.setPair(g, g, scenes::pairParams(1e4, 2.5e3, 1.0));
  m->materials.setPair(g, wm, scenes::pairParams(1e4, 2.5e3, 1.0));
  m->effects.walls = true;
  Aabb box;
  box.lo = Vec3::Zero();
  box.hi = Vec3(17.4e-3, 17.4e-3, 17.4e-3);
  scenes::addBoxWalls(*m, box, wm);
  m->timeStep.fractionOfContactTime = 1.0 / stepsPerContact;
  World w(m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.5e-3;
  // a jittered 10x10x10 lattice (spacing 1.74 mm): no initial overlaps
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Vec3 x = (Vec3(i, j, k) + Vec3::Constant(0.5)) * 1.74e-3 +
                       0.3e-3 * Vec3(u(rng), u(rng), u(rng));
        w.addParticle(x, r, g, 0.577 * Vec3(u(rng), u(rng), u(rng)));
      }
  REQUIRE(w.resolveTimeStep().ok());
  return w;
}

double totalEnergy(const World& w) {
  const WorldStats s = w.stats();
  return s.kineticTranslational + s.kineticRotational + s.elasticContact;
}

}  // namespace

TEST_CASE("an elastic frictionless gas keeps its total energy to 1e-4 over 1e5 steps",
          "[integrate][energy]") {
  const PairResultPrecision precision =
      GENERATE(PairResultPrecision::Single, PairResultPrecision::Double);
  // t_c/50 (dt = 5.1e-7 s, 0.05 s simulated, each sphere collides about 20 times)
  const double stepsPerContact = 50;
  const int64_t steps = std::getenv("DEM_ENERGY_STEPS")
                            ? std::atoll(std::getenv("DEM_ENERGY_STEPS"))
                            : int64_t(100000);
  World w = elasticGas(stepsPerContact, precision);
  const double e0 = totalEnergy(w);
  double worst = 0.0;
  std::size_t contactsSeen = 0, wallContactsSeen = 0;
  const int64_t chunk = 500;
  for (int64_t s = 0; s < steps; s += chunk) {
    REQUIRE(w.step(chunk).ok());
    const WorldStats st = w.stats();
    contactsSeen += st.contacts;
    wallContactsSeen += st.wallContacts;
    worst = std::max(worst, std::fabs(totalEnergy(w) / e0 - 1.0));
  }
  std::printf("elastic gas, pair results %s, %lld steps at t_c/%.0f: max |E/E0 - 1| = %.3e, "
              "final E/E0 - 1 = %.3e, contacts seen %zu (pairs) %zu (walls)\n",
              pairResultPrecisionName(precision), (long long)steps, stepsPerContact, worst,
              totalEnergy(w) / e0 - 1.0, contactsSeen, wallContactsSeen);
  CHECK(worst < 1e-4);
  CHECK(contactsSeen > 100);  // collisions happened while sampling
  CHECK(wallContactsSeen > 10);
}
