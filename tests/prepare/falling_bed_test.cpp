// Bed preparation by the falling method (paper §3): a settled bed of 3000 spheres has a bulk
// volume fraction phi_0 in 0.55-0.65 and a coordination number Z in 4-7, and a lower packing
// friction mu_s0 gives a denser bed.
//
// Kept fast: d = 1.8-2.2 mm, k_n = 2e3 N/m (impact overlap about 2.5% of d at 1 m/s, static
// overlap under the bed's weight 0.02%), e = 0.5, dt = t_c/10.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>

#include "analysis/packing.hpp"
#include "dem/world.hpp"
#include "prepare/falling_bed.hpp"
#include "world/physics_scenes.hpp"

using namespace dem;

namespace {

const Aabb kBox = [] {
  Aabb b;
  b.lo = Vec3::Zero();
  b.hi = Vec3(30e-3, 30e-3, 100e-3);
  return b;
}();

struct Bed {
  PackingStats packing;
  BedReport report;
  double seconds;
};

Bed prepare(double muS0) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int wm = m->materials.add({"wall", 0.0});
  // run friction (the paper's mu_s = 0.3, mu_r = 0.03): the bed relaxes with it after packing
  m->materials.setPair(g, g, test::pairParams(2e3, 5e2, 0.5, 0.3, 0.03));
  m->materials.setPair(g, wm, test::pairParams(2e3, 5e2, 0.5, 0.3, 0.03));
  EffectSet& e = m->effects;
  e.gravity = e.rotation = e.friction = e.rolling = e.walls = true;
  test::addBoxWalls(*m, kBox, wm);
  m->timeStep.fractionOfContactTime = 0.1;
  FallingBedSpec spec;
  spec.count = 3000;
  spec.region.lo = Vec3(0, 0, 2e-3);
  spec.region.hi = Vec3(30e-3, 30e-3, 77e-3);
  spec.sizes.kind = SizeDistribution::Kind::Uniform;
  spec.sizes.dMin = 1.8e-3;
  spec.sizes.dMax = 2.2e-3;
  spec.material = g;
  spec.seed = 3;
  spec.initialSpeed = 0.1;
  spec.muS0 = muS0;
  spec.muR0 = 0.0;
  spec.settleTime = 0.12;
  spec.relaxKinetic = 1e-10;  // J per particle: |v| about 4 mm/s
  spec.maxRelaxTime = 0.4;
  m->bed.source = BedSpec::Source::Falling;
  m->bed.falling = spec;
  REQUIRE(m->validate().ok());
  World w(m);
  const auto t0 = std::chrono::steady_clock::now();
  Result<BedReport> rep = prepareFallingBed(w, spec);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(rep.ok());
  // phi_0 of the bed's interior (measurePacking insets its slab one column from the walls,
  // floor and surface), and the whole-bed value under the rough surface for comparison
  const PackingStats ps = measurePacking(w, kBox, 2e-3);
  std::printf("bed mu_s0=%.2f: phi_0=%.4f (whole bed under the surface %.4f) Z=%.3f "
              "surface=%.2f mm settle=%.3f s relax=%.3f s settled=%d KE/particle=%.2e J, %lld "
              "steps, %.1f s wall-clock\n",
              muS0, ps.phi, ps.phiUnderSurface, ps.coordination, ps.surface * 1e3,
              rep->settleTime, rep->relaxTime, int(rep->settled), rep->kineticPerParticle,
              (long long)w.stepCount(), secs);
  return {ps, *rep, secs};
}

}  // namespace

TEST_CASE("a falling bed settles to phi_0 in 0.55-0.65 and Z in 4-7, and lower packing friction "
          "packs denser", "[prepare][bed]") {
  const Bed loose = prepare(0.5);
  const Bed dense = prepare(0.05);
  for (const Bed* b : {&loose, &dense}) {
    CHECK(b->report.settled);
    CHECK(b->report.particles == 3000);
    CHECK(b->packing.phi > 0.55);
    CHECK(b->packing.phi < 0.65);
    CHECK(b->packing.coordination > 4.0);
    CHECK(b->packing.coordination < 7.0);
  }
  CHECK(dense.packing.phi > loose.packing.phi + 0.01);
  CHECK(dense.packing.coordination > loose.packing.coordination);
}
