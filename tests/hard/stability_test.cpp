// Hard cases for the particle core, each with its pass criterion (stated in the test name):
//  - stiff contacts (k_n = 1e7 N/m) with the automatic step;
//  - the step at 0.9 of World::stableStepLimit();
//  - strong damping (e = 0.1, mu_s 2, mu_r 1) at 0.9 of the limit, which damping lowers
//    2.4-fold, and unstable at the undamped limit the engine once used;
//  - insertion with overlaps up to half a radius, relaxed by relaxOverlaps (speed cap);
//  - a size ratio of 10 in one bed: the neighbour list is exactly the brute-force pair set,
//    and its work (distance tests per particle) does not grow with N;
//  - a small bed at rest for 1e6 steps: no drift, no creep.
// "Energy never rising": the total (kinetic + gravitational + elastic), sampled every few
// steps, never exceeds its lowest earlier value by more than 1% of the largest kinetic +
// elastic energy seen (velocity Verlet's shadow-energy wobble; an instability grows it
// geometrically, far past that). "Identical at 1 and 2 threads": every particle array,
// compared bytewise by id.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <cmath>
#include <numbers>

#include "dem/world.hpp"
#include "hard/hard_runs.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/neighbor_list.hpp"
#include "prepare/overlap_relax.hpp"
#include "scenes/bead_box.hpp"
#include "scenes/materials.hpp"

using namespace dem;
using namespace dem::hard;

namespace {

// 10 x 10 x 12 beads of radius 0.49 mm on a 1 mm lattice (gaps of 0.02 mm) in a 10.4 x 10.4 x
// 30 mm box, with random velocities up to 0.5 m/s per component: many collisions from the
// first steps on.
const Aabb kBox{Vec3::Zero(), Vec3(10.4e-3, 10.4e-3, 30e-3)};
constexpr double kV0 = 0.5;

World denseBed(const std::shared_ptr<const Model>& m) {
  World w(m);
  scenes::latticeBed(w, 10, 10, 12, 0.49e-3, 1.0e-3, Vec3(0.2e-3, 0.2e-3, 0.0), 0.004e-3, kV0, 7,
                     0.0);
  return w;
}

// v_ref: the fastest a bead may move from the start: its initial speed plus free fall from
// the top of the bed
const double kVref = std::sqrt(3.0) * kV0 + std::sqrt(2.0 * 9.81 * 12e-3);

void requireStable(const Trace& t, double speedMultiple) {
  INFO("max speed " << t.maxSpeed << " m/s (v_ref " << kVref << "), largest energy rise "
                    << t.largestRise << " J of scale " << t.energyScale << " J");
  REQUIRE(t.finite);
  CHECK(t.maxSpeed <= speedMultiple * kVref);
  CHECK(t.largestRise <= 0.01 * t.energyScale);
  CHECK(t.lastEnergy < t.firstEnergy);  // dissipative contacts: energy went down
}

}  // namespace

TEST_CASE("stiff contacts (k_n 1e7, automatic step): finite, speed <= 1.5 v_ref, energy never "
          "rises, 1 and 2 threads identical",
          "[hard][stiff]") {
  auto m = scenes::beadModel(1e7, 0.5, kBox);
  auto run = [&](int threads) {
    return atThreads(threads, [&] {
      World w = denseBed(m);
      REQUIRE(w.resolveTimeStep().ok());
      std::printf("stiff: dt %.3g s (contact time %.3g s)\n", w.dt(), w.contactTime());
      Trace t = runTraced(w, 4000, 20);
      std::printf("stiff: %zu contacts at the end, max speed %.3f m/s, rise %.3g of %.3g J\n",
                  w.stats().contacts, t.maxSpeed, t.largestRise, t.energyScale);
      return t;
    });
  };
  const Trace one = run(1), two = run(2);
  requireStable(one, 1.5);
  CHECK(one.bytes == two.bytes);
}

TEST_CASE("the step at 0.9 of the stability limit: finite, speed <= 1.5 v_ref, energy never "
          "rises, 1 and 2 threads identical",
          "[hard][step]") {
  auto m = scenes::beadModel(1e5, 0.5, kBox);
  auto run = [&](int threads) {
    return atThreads(threads, [&] {
      World w = denseBed(m);
      REQUIRE(w.resolveTimeStep().ok());
      REQUIRE(w.setTimeStep(0.9 * w.stableStepLimit()).ok());
      // the engine refuses a step just above the limit, with a message stating it
      CHECK_FALSE(w.setTimeStep(1.01 * w.stableStepLimit()).ok());
      REQUIRE(w.setTimeStep(0.9 * w.stableStepLimit()).ok());
      Trace t = runTraced(w, 3000, 10);
      std::printf("0.9 limit: dt %.3g s = %.3f contact times, %zu contacts, max speed %.3f m/s, "
                  "rise %.3g of %.3g J\n",
                  w.dt(), w.dt() / w.contactTime(), w.stats().contacts, t.maxSpeed, t.largestRise,
                  t.energyScale);
      return t;
    });
  };
  const Trace one = run(1), two = run(2);
  requireStable(one, 1.5);
  CHECK(one.bytes == two.bytes);
}

TEST_CASE("strong damping, e = 0.1: stable at 0.9 of the limit, not at the undamped one",
          "[hard][step][damping]") {
  // At e = 0.1 the tangential mode's damping ratio is 1.1, and velocity Verlet with the
  // dashpot on the half-step velocity is stable only for dt omega < 2 (sqrt(1 + zeta^2) -
  // zeta). The undamped limit 1/omega_n, which the engine once used whatever e, let a falling
  // bed of 10,300 grains (e 0.1, mu_s0 2, mu_r0 1, dt = 0.16 t_c = 0.62/omega_n) blow up to
  // 1e83 J per grain in 0.04 s. Pass: at 0.9 of the limit (below 0.45/omega_n) the bed with
  // that friction is finite, no grain exceeds 1.5 v_ref, energy never rises, and 1 and 2
  // threads agree; at 0.9/omega_n (what the old limit allowed) it is not stable.
  auto m = scenes::beadModel(1e5, 0.1, kBox, 2.0, 1.0);
  const double mMin = 4.0 / 3.0 * std::numbers::pi * std::pow(0.49e-3, 3) * scenes::kGlassDensity;
  const double undamped = 1.0 / std::sqrt(1e5 / (0.5 * mMin));  // 1/omega_n, lightest pair
  auto run = [&](int threads, double dtOverUndamped) {
    return atThreads(threads, [&] {
      World w = denseBed(m);
      REQUIRE(w.resolveTimeStep().ok());
      CHECK(w.stableStepLimit() < 0.45 * undamped);
      if (dtOverUndamped > 0.0) {
        CHECK_FALSE(w.setTimeStep(dtOverUndamped * undamped).ok());  // refused now
        REQUIRE(w.setTimeStepUnchecked(dtOverUndamped * undamped).ok());  // forced past it
      } else {
        REQUIRE(w.setTimeStep(0.9 * w.stableStepLimit()).ok());
      }
      Trace t = runTraced(w, 3000, 10);
      std::printf("e = 0.1: dt = %.3f / omega_n, finite %d, max speed %.3g m/s, rise %.3g of "
                  "%.3g J\n",
                  w.dt() / undamped, int(t.finite), t.maxSpeed, t.largestRise, t.energyScale);
      return t;
    });
  };
  const Trace one = run(1, 0.0), two = run(2, 0.0);
  requireStable(one, 1.5);
  CHECK(one.bytes == two.bytes);
  const Trace old = run(1, 0.9);
  CHECK((!old.finite || old.maxSpeed > 1.5 * kVref || old.largestRise > 0.01 * old.energyScale));
}

TEST_CASE("insertion with overlaps up to half a radius relaxes without explosion: speed capped, "
          "overlaps < 1e-4 d, then speed <= 0.1 m/s, 1 and 2 threads identical",
          "[hard][insertion]") {
  // 8 x 8 x 8 beads of radius 0.5 mm on a 0.8 mm lattice: overlaps 0.2 mm = 0.4 r, up to
  // 0.5 r with the jitter
  const Aabb box{Vec3::Zero(), Vec3(12e-3, 12e-3, 30e-3)};
  auto m = scenes::beadModel(1e5, 0.5, box);
  auto fill = [](World& w) {
    scenes::latticeBed(w, 8, 8, 8, 0.5e-3, 0.8e-3, Vec3(2.8e-3, 2.8e-3, 0.1e-3), 0.025e-3, 0.0, 3,
                       0.0);
  };
  SECTION("without relaxation the stored energy explodes the bed") {
    World w(m);
    fill(w);
    REQUIRE(w.resolveTimeStep().ok());
    REQUIRE(w.evaluateForces().ok());  // builds the list stats() measures overlaps from
    const double before = w.stats().maxOverlapRelative;
    // the sampling query (parallel) finds the same largest overlap as stats()
    CHECK(w.maxOverlap() == w.stats().maxOverlap);
    CHECK(w.maxOverlap() > 0.0);
    REQUIRE(w.step(100).ok());
    CHECK(w.maxOverlap() == w.stats().maxOverlap);
    std::printf("insertion, unrelaxed: largest overlap %.3f d, speed after 100 steps %.2f m/s\n",
                before, w.stats().maxSpeed);
    CHECK(before > 0.2);  // i.e. more than 0.4 r
    CHECK(w.stats().maxSpeed > 10.0);
  }
  SECTION("relaxOverlaps with a 0.5 m/s cap") {
    auto run = [&](int threads) {
      return atThreads(threads, [&] {
        World w(m);
        fill(w);
        OverlapRelaxOptions o;
        o.maxSpeed = 0.5;  // the default target, 1e-4 d, leaves a release speed of ~0.04 m/s
        auto r = relaxOverlaps(w, o);
        INFO((r ? std::string() : r.error().message));
        REQUIRE(r.ok());
        std::printf("insertion, relaxed: overlap %.3f d -> %.4f d in %lld steps (cap %.2f m/s)\n",
                    r->initialOverlap, r->finalOverlap, (long long)r->steps, r->speedCap);
        CHECK(r->initialOverlap > 0.2);
        CHECK(r->finalOverlap < 1e-4);
        CHECK(w.stats().maxSpeed == 0.0);
        // the relaxed bed then falls and settles like any loose bed: no stored energy left
        Trace t = runTraced(w, 3000, 20);
        std::printf("insertion, after: max speed %.3f m/s, rise %.3g of %.3g J\n", t.maxSpeed,
                    t.largestRise, t.energyScale);
        REQUIRE(t.finite);
        // what is left: the fall from rest (g t = 0.013 m/s over these 3000 steps) and the
        // release of the overlaps left (1e-4 d sqrt(k_n / m_eff) = 0.04 m/s)
        CHECK(t.maxSpeed <= 0.1);
        CHECK(t.largestRise <= 0.01 * t.energyScale);
        return t;
      });
    };
    const Trace one = run(1), two = run(2);
    CHECK(one.bytes == two.bytes);
  }
}

TEST_CASE("a size ratio of 10 in one bed: the neighbour list is the brute-force pair set, its "
          "build is O(N), and the bed stays stable",
          "[hard][polydisperse]") {
  // large beads (r = 1 mm) and small ones (r = 0.1 mm) at random non-overlapping positions
  auto makeWorld = [](int scale, uint64_t seed) {
    const double L = 6e-3 * std::cbrt(double(scale));
    const Aabb box{Vec3::Zero(), Vec3(L, L, 2 * L)};
    auto m = scenes::beadModel(1e5, 0.5, box);
    World w(m);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3> at;
    std::vector<double> rad;
    auto tryPlace = [&](double r, int count) {
      for (int placed = 0, tries = 0; placed < count && tries < 200 * count; ++tries) {
        const Vec3 x(r + (L - 2 * r) * u(rng), r + (L - 2 * r) * u(rng), r + (2 * L - 2 * r) * u(rng));
        bool free = true;
        for (std::size_t k = 0; k < at.size() && free; ++k) free = (x - at[k]).norm() > r + rad[k];
        if (!free) continue;
        at.push_back(x);
        rad.push_back(r);
        ++placed;
      }
    };
    tryPlace(1e-3, 12 * scale);
    tryPlace(0.1e-3, 1500 * scale);
    for (std::size_t k = 0; k < at.size(); ++k) w.addParticle(at[k], rad[k], 0);
    REQUIRE(w.resolveTimeStep().ok());
    return w;
  };
  World w = makeWorld(1, 11);
  REQUIRE(w.step(1).ok());
  const ParticleState& p = w.particles();
  const double skin = w.neighborStats().skin;
  // every pair closer than r_i + r_j + skin is in the list once, and no other pair is: the
  // neighbour room's list built on this bed holds exactly the brute-force set, and the
  // World's own list (built the same way at its last rebuild, one step ago) as many pairs
  std::vector<std::pair<int64_t, int64_t>> brute, listed;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double d = std::sqrt((p.x[i] - p.x[j]) * (p.x[i] - p.x[j]) +
                                 (p.y[i] - p.y[j]) * (p.y[i] - p.y[j]) +
                                 (p.z[i] - p.z[j]) * (p.z[i] - p.z[j]));
      if (d < p.radius[i] + p.radius[j] + skin)
        brute.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
    }
  auto buildList = [](const ParticleState& q, double sk, NeighborList& l) {
    double cutoff = 0.0;
    for (double r : q.radius) cutoff = std::max(cutoff, 2.0 * r);
    CellGrid g;
    g.build(q, cutoff + sk);
    l.build(q, g, sk);
  };
  NeighborList list;
  buildList(p, skin, list);
  list.forEachPair([&](std::size_t, int32_t i, int32_t j) {
    listed.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
  });
  std::sort(brute.begin(), brute.end());
  std::sort(listed.begin(), listed.end());
  std::printf("size ratio 10: %zu particles, %zu pairs within the cutoff\n", p.size(), brute.size());
  REQUIRE(brute.size() > 100);
  CHECK(listed == brute);
  CHECK(w.neighborStats().pairs == brute.size());

  // the search's work for N and 4N at the same density: distance tests per particle within
  // a factor 2 (a quadratic search is 4x; the small bed's walls cut more of its cells, so
  // it measured 405 and 525). Counted, not timed: a timing check fails
  // on a loaded machine, and speed belongs to the benchmarks (bench/).
  auto testsPerParticle = [&](const World& x) {
    NeighborList l;
    buildList(x.particles(), x.neighborStats().skin, l);
    return double(l.candidates) / double(x.particleCount());
  };
  World big = makeWorld(4, 12);
  REQUIRE(big.step(1).ok());
  const double c1 = testsPerParticle(w), c4 = testsPerParticle(big);
  std::printf("size ratio 10: %.1f distance tests per particle for %zu particles, %.1f for %zu\n",
              c1, w.particleCount(), c4, big.particleCount());
  CHECK(c1 > 1.0);
  CHECK(c4 < 2.0 * c1);

  // and the bed falls and settles stably
  Trace t = runTraced(w, 2000, 20);
  std::printf("size ratio 10: max speed %.3f m/s, rise %.3g of %.3g J\n", t.maxSpeed,
              t.largestRise, t.energyScale);
  REQUIRE(t.finite);
  CHECK(t.maxSpeed < 1.0);
  CHECK(t.largestRise <= 0.01 * t.energyScale);
}

TEST_CASE("a small bed at rest for 1e6 steps: no drift (< 1e-3 r), no creep (kinetic energy "
          "does not grow)",
          "[hard][rest]") {
  // 4 x 4 beads on the floor of a box exactly 4 d wide, 3 x 3 in the hollows above them:
  // a stable stack with every bead held by the walls or the layer below
  const double r = 0.5e-3, d = 2 * r;
  const Aabb box{Vec3::Zero(), Vec3(4 * d, 4 * d, 10 * d)};
  auto m = scenes::beadModel(1e5, 0.5, box);
  World w(m);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) w.addParticle(Vec3((i + 0.5) * d, (j + 0.5) * d, r), r, 0);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      w.addParticle(Vec3((i + 1.0) * d, (j + 1.0) * d, r + d / std::sqrt(2.0)), r, 0);
  REQUIRE(w.resolveTimeStep().ok());
  // settle the weight onto the contacts (a few hundred contact times)
  REQUIRE(w.step(50000).ok());
  const ParticleState& p = w.particles();
  std::vector<Vec3> start(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) start[p.id[i]] = Vec3(p.x[i], p.y[i], p.z[i]);
  const double k0 = w.stats().kineticTranslational + w.stats().kineticRotational;
  REQUIRE(w.step(1000000).ok());
  double drift = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    drift = std::max(drift, (Vec3(p.x[i], p.y[i], p.z[i]) - start[p.id[i]]).norm());
  const WorldStats s = w.stats();
  std::printf("rest: %zu beads, 1e6 steps (%.3g s simulated); drift %.3g m = %.3g r; kinetic "
              "%.3g J -> %.3g J; %zu + %zu contacts\n",
              p.size(), 1e6 * w.dt(), drift, drift / r, k0,
              s.kineticTranslational + s.kineticRotational, s.contacts, s.wallContacts);
  REQUIRE(allFinite(p));
  CHECK(drift < 1e-3 * r);
  CHECK(s.kineticTranslational + s.kineticRotational <= std::max(k0, 1e-20));
  CHECK(s.contacts >= 36);  // each upper bead on 4 below
}
