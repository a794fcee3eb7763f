// Bed preparation by the falling method (paper §3): a settled bed of 3000 spheres has a bulk
// volume fraction phi_0 in 0.55-0.65 and a coordination number Z in 4-7, and a lower packing
// friction mu_s0 gives a denser bed; a bed poured in layers holds every grain, and its
// preparation resumes from a checkpoint taken between layers bit for bit. (Whether layers pack
// looser depends on the friction: with mu_s0 2, mu_r0 1 they do, docs/results_notes.md; with
// mu_s0 0.5, mu_r0 0 they pack denser. That is measured there, not asserted here.)
//
// Kept fast: d = 1.8-2.2 mm, k_n = 2e3 N/m (impact overlap about 2.5% of d at 1 m/s, static
// overlap under the bed's weight 0.02%), e = 0.5, dt = t_c/10.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "dem/bed.hpp"
#include "dem/packing.hpp"
#include "dem/world.hpp"
#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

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
};

struct Setup {
  std::shared_ptr<Model> model;
  FallingBedSpec spec;
};

Setup setup(double muS0, int layers, int64_t count = 3000, double top = 77e-3) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int wm = m->materials.add({"wall", 0.0});
  // run friction (the paper's mu_s = 0.3, mu_r = 0.03): the bed relaxes with it after packing
  m->materials.setPair(g, g, scenes::pairParams(2e3, 5e2, 0.5, 0.3, 0.03));
  m->materials.setPair(g, wm, scenes::pairParams(2e3, 5e2, 0.5, 0.3, 0.03));
  EffectSet& e = m->effects;
  e.gravity = e.rotation = e.friction = e.rolling = e.walls = true;
  scenes::addBoxWalls(*m, kBox, wm);
  m->timeStep.fractionOfContactTime = 0.1;
  FallingBedSpec spec;
  spec.count = count;
  spec.region.lo = Vec3(0, 0, 2e-3);
  spec.region.hi = Vec3(30e-3, 30e-3, top);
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
  spec.layers = layers;
  REQUIRE(m->validate().ok());
  return {m, spec};
}

Bed prepare(double muS0, int layers = 1) {
  auto [m, spec] = setup(muS0, layers);
  World w(m);
  Result<BedReport> rep = prepareFallingBed(w, spec);
  REQUIRE(rep.ok());
  // phi_0 of the bed's interior (measurePacking insets its slab one column from the walls,
  // floor and surface), and the whole-bed value under the rough surface for comparison
  const PackingStats ps = measurePacking(w, kBox, 2e-3);
  std::printf("bed mu_s0=%.2f layers=%d: phi_0=%.4f (whole bed under the surface %.4f) Z=%.3f "
              "surface=%.2f mm settle=%.3f s relax=%.3f s settled=%d KE/particle=%.2e J, %lld "
              "steps\n",
              muS0, layers, ps.phi, ps.phiUnderSurface, ps.coordination, ps.surface * 1e3,
              rep->settleTime, rep->relaxTime, int(rep->settled), rep->kineticPerParticle,
              (long long)w.stepCount());
  return {ps, *rep};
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

TEST_CASE("a layered preparation stopped between layers resumes bit for bit",
          "[prepare][bed][layers][checkpoint]") {
  const std::string path = "falling_bed_layers_test.ckpt";
  auto run = [&](bool interrupt) {
    auto [m, spec] = setup(0.5, 3, 900, 41e-3);
    spec.checkpointInterval = 0.03;  // s: several saves per layer (each holds 2 sqrt(2 h / g),
                                     // 0.12 s for its slab of h = 15.2 mm)
    World w(m);
    BedCheckpoints c{path, "layers-test", m, {}};
    int saves = 0;
    c.stop = [&] { return interrupt && ++saves == 5; };  // in the second layer
    Result<BedReport> rep = prepareFallingBed(w, spec, {}, &c);
    REQUIRE(rep.ok());
    if (interrupt) {
      REQUIRE(rep->interrupted);
      CHECK(rep->particles == 600);  // two of three layers poured
      World again(m);
      c.stop = {};
      rep = prepareFallingBed(again, spec, {}, &c);
      REQUIRE(rep.ok());
      CHECK(rep->resumed);
      w = std::move(again);
    }
    CHECK_FALSE(rep->interrupted);
    CHECK(rep->particles == 900);
    removeBedCheckpoint(c);
    // by id: the slots' order depends on when the list was last re-sorted, the physics not
    const ParticleState& p = w.particles();
    std::vector<double> out(6 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t k = 6 * std::size_t(p.id[i]);
      REQUIRE(k + 6 <= out.size());
      double* o = &out[k];
      o[0] = p.x[i], o[1] = p.y[i], o[2] = p.z[i], o[3] = p.vx[i], o[4] = p.vz[i], o[5] = p.wz[i];
    }
    return out;
  };
  const auto straight = run(false);
  const auto resumed = run(true);
  REQUIRE(straight.size() == resumed.size());
  CHECK(std::memcmp(straight.data(), resumed.data(), straight.size() * sizeof(double)) == 0);
}
