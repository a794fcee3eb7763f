// Tangential contact history (Eq. 3, delta_t accumulated since the contact began):
//  - it stays in the tangent plane, with its length kept, as the pair rotates rigidly, so a
//    static spring turns with the pair;
//  - it survives neighbour rebuilds and spatial re-sorts (a run that rebuilds and re-sorts at
//    every step is bit-identical to one that never re-sorts);
//  - a rebuild carries it into the history blocks it already has, so that no rebuild frees
//    or allocates one;
//  - it is dropped when the contact opens.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>

#include "dem/world.hpp"
#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"
#include "world/state_bytes.hpp"
#include "world/world_core.hpp"

using namespace dem;
using test::slotOf;

namespace {

// Two touching spheres (ids 0 and 1, no gravity) with friction and rolling compiled in; the
// pair results in `precision` (unset: the build's default).
std::shared_ptr<Model> pairModel(int sortEvery = 20,
                                 std::optional<PairResultPrecision> precision = {}) {
  auto m = std::make_shared<Model>();
  m->precision.pairResults = precision;
  const int g = m->materials.add({"glass", 2610});
  m->materials.setPair(g, g, scenes::pairParams(1e5, 2.5e4, 0.9, 0.5, 0.1));
  m->effects.friction = m->effects.rotation = m->effects.rolling = true;
  m->neighbor.sortEvery = sortEvery;
  return m;
}

// Places the pair with centre line along n (from particle 1 to particle 0) and overlap ov,
// centred at the origin, at rest.
void placePair(WorldCore& c, const Vec3& n, double r, double ov) {
  ParticleState& p = c.particles;
  const std::size_t a = slotOf(p, 0), b = slotOf(p, 1);
  const Vec3 xa = n * (r - 0.5 * ov), xb = -n * (r - 0.5 * ov);
  p.x[a] = xa.x(); p.y[a] = xa.y(); p.z[a] = xa.z();
  p.x[b] = xb.x(); p.y[b] = xb.y(); p.z[b] = xb.z();
  for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) {
    (*v)[a] = 0.0;
    (*v)[b] = 0.0;
  }
}

Vec3 historyOfPair(const WorldCore& c) {
  REQUIRE(c.list.pairs() == 1);
  const auto& pos = c.pairBuffer.posOf;
  return Vec3(c.history.value(pos, 0, 0), c.history.value(pos, 0, 1),
              c.history.value(pos, 0, 2));
}

// Adds two spheres of radius r to w, touching at rest along z with overlap ov, and
// evaluates them once (dt 1e-7 s).
WorldCore& touchingPair(World& w, double r, double ov) {
  w.addParticle(Vec3(0, 0, r), r, 0);
  w.addParticle(Vec3(0, 0, -r), r, 0);
  REQUIRE(w.setTimeStep(1e-7).ok());
  WorldCore& c = coreOf(w);
  placePair(c, Vec3::UnitZ(), r, ov);
  c.invalidate();
  c.computeForces();
  return c;
}

// The same pair with springs set: tangential x 2e-7 m, rolling x 1e-7 m.
WorldCore& sprungPair(World& w, double r, double ov) {
  WorldCore& c = touchingPair(w, r, ov);
  c.history.set(c.pairBuffer.posOf, 0, 0, 2e-7);
  c.history.set(c.pairBuffer.posOf, 0, 3, 1e-7);
  return c;
}

// How close a contact force that reaches a particle is to the law's value, relative to the
// force. The history and the law are double either way. A single-precision result rounds each
// component to within 2^-24 = 6.0e-8 of itself, so a force vector is off by at most 6.0e-8 of
// its length (and its component along any unit vector by as much): 1e-7 allows that and not
// twice it. A double result keeps the law's value (measured: 9e-16): 1e-12, the bound on the
// history itself, leaves room for the law's round-off.
// A wrong spring would be off by 5e-3 N, the spring force itself, in either.
double resultTolerance(const Model& m) {
  return m.precision.resolvedPairResults() == PairResultPrecision::Double ? 1e-12 : 1e-7;
}

// force on particle id 0
Vec3 forceOn0(const WorldCore& c) {
  const std::size_t a = slotOf(c.particles, 0);
  return Vec3(c.particles.fx[a], c.particles.fy[a], c.particles.fz[a]);
}

}  // namespace

TEST_CASE("a static tangential spring turns with a rigidly rotating pair, its length kept",
          "[contact][history]") {
  const PairResultPrecision precision =
      GENERATE(PairResultPrecision::Single, PairResultPrecision::Double);
  INFO("pair results: " << pairResultPrecisionName(precision));
  World w(pairModel(20, precision));
  const double tol = resultTolerance(w.model());
  const double r = 0.5e-3, ov = 1e-6;
  WorldCore& c = touchingPair(w, r, ov);
  // a tangential spring along x, well inside the Coulomb limit (0.5 * kn * ov = 0.05 N)
  const Vec3 h0(2e-7, 0, 0);
  const double kt = 2.5e4;
  // the history is stored as seen by the pair's owner (the smaller id, particle 0): its
  // normal points from particle 1 to particle 0
  for (int q = 0; q < 3; ++q) c.history.set(c.pairBuffer.posOf, 0, q, h0[q]);

  SECTION("rotation in the plane of n and the spring: the spring turns exactly with it") {
    // rotate about y by 60 deg in 600 steps (n = e_z turns towards e_x, and so should h)
    const int steps = 600;
    const double total = std::numbers::pi / 3;
    for (int s = 1; s <= steps; ++s) {
      const Eigen::AngleAxisd rot(total * s / steps, Vec3::UnitY());
      placePair(c, rot * Vec3::UnitZ(), r, ov);
      c.computeForces();
      const Vec3 hs = historyOfPair(c), ns = rot * Vec3::UnitZ();
      CHECK(std::fabs(hs.dot(ns)) < 1e-12 * h0.norm());
      CHECK(hs.norm() == Approx(h0.norm()).epsilon(1e-12));
    }
    const Eigen::AngleAxisd rot(total, Vec3::UnitY());
    const Vec3 expected = rot * h0, n = rot * Vec3::UnitZ();
    CHECK((historyOfPair(c) - expected).norm() < 1e-12 * h0.norm());
    // the tangential force is -k_t h (no slip, no dashpot at rest): it turned with the pair,
    // to the precision of the pair results (resultTolerance), where the history itself is
    // exact to 1e-12
    const Vec3 f = forceOn0(c);
    const Vec3 ft = f - f.dot(n) * n;
    // (bench/pair_precision.sh reads this line)
    std::printf("rotating spring, pair results %s: |F_t + k_t h| / |F| = %.3e, "
                "|F_n / (k_n ov) - 1| = %.3e\n", pairResultPrecisionName(precision),
                (ft + kt * expected).norm() / f.norm(), std::fabs(f.dot(n) / (1e5 * ov) - 1.0));
    CHECK((ft + kt * expected).norm() < tol * f.norm());
    CHECK(f.dot(n) == Approx(1e5 * ov).epsilon(tol));
  }

  SECTION("rotation about an axis normal to n but oblique to the spring: it follows the "
          "rigid rotation") {
    // the axis stays normal to n (the centre line turns; the pair does not twist about n)
    const Vec3 axis(std::cos(0.5), std::sin(0.5), 0.0);
    const int steps = 1000;
    const double total = 1.0;  // rad
    for (int s = 1; s <= steps; ++s) {
      const Eigen::AngleAxisd rot(total * s / steps, axis);
      placePair(c, rot * Vec3::UnitZ(), r, ov);
      c.computeForces();
    }
    const Eigen::AngleAxisd rot(total, axis);
    const Vec3 hs = historyOfPair(c), n = rot * Vec3::UnitZ();
    CHECK(std::fabs(hs.dot(n)) < 1e-12 * h0.norm());
    CHECK(hs.norm() == Approx(h0.norm()).epsilon(1e-12));
    // projection plus rescaling is the rigid rotation to first order in the step angle
    CHECK((hs - rot * h0).norm() < 2e-3 * h0.norm());
    // and the component along the axis (unchanged by the rotation) is kept
    CHECK(hs.dot(axis) == Approx(h0.dot(axis)).epsilon(2e-3));
  }
}

TEST_CASE("contact history is dropped when the contact opens", "[contact][history]") {
  World w(pairModel());
  const double r = 0.5e-3, ov = 1e-6;
  WorldCore& c = sprungPair(w, r, ov);
  // open the contact by a gap well inside the skin, so the pair stays in the list
  placePair(c, Vec3::UnitZ(), r, -0.1 * c.skin);
  c.computeForces();
  REQUIRE(c.list.pairs() == 1);
  for (int q = 0; q < c.history.width; ++q)
    CHECK(c.history.value(c.pairBuffer.posOf, 0, q) == 0.0);
  CHECK(c.historyByIds().empty());
  CHECK(forceOn0(c).norm() == 0.0);
  // close it again at rest: only the normal spring, no memory of the old spring
  placePair(c, Vec3::UnitZ(), r, ov);
  c.computeForces();
  const Vec3 f = forceOn0(c);
  CHECK(f.x() == 0.0);
  CHECK(f.y() == 0.0);
  CHECK(f.z() == Approx(1e5 * ov).epsilon(resultTolerance(w.model())));
  const std::size_t a = slotOf(c.particles, 0);
  CHECK(c.particles.tx[a] == 0.0);
  CHECK(c.particles.ty[a] == 0.0);
}

TEST_CASE("contact history survives neighbour rebuilds and spatial re-sorts bit for bit",
          "[contact][history][neighbor]") {
  // a shaken cluster with friction and rolling: world A keeps its list until the
  // displacement criterion and never re-sorts; world B rebuilds and re-sorts every step
  auto build = [](int sortEvery) {
    auto m = pairModel(sortEvery);
    m->effects.gravity = true;
    m->effects.walls = true;
    const int wm = m->materials.add({"wall", 0.0});
    m->materials.setPair(0, wm, scenes::pairParams(1e5, 2.5e4, 0.9, 0.5, 0.1));
    Aabb box;
    box.lo = Vec3(0, 0, 0);
    box.hi = Vec3(6e-3, 6e-3, 20e-3);
    scenes::addBoxWalls(*m, box, wm);
    m->timeStep.fractionOfContactTime = 0.02;
    return m;
  };
  auto mA = build(0), mB = build(1);
  World a(mA), b(mB);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  // particles on a jittered lattice, ids in an order unrelated to space
  const double r = 0.5e-3;
  std::vector<Vec3> pos;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        pos.emplace_back(0.6e-3 + 1.1e-3 * i + 0.02e-3 * u(rng),
                         0.6e-3 + 1.1e-3 * j + 0.02e-3 * u(rng), 0.6e-3 + 1.1e-3 * k);
  std::shuffle(pos.begin(), pos.end(), rng);
  for (const Vec3& x : pos) {
    const Vec3 v(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    a.addParticle(x, r * (1 + 0.04 * u(rng)), 0, v);
  }
  // same particles in b (same order, same radii: copy from a by id)
  for (int64_t id = 0; id < int64_t(a.particleCount()); ++id) {
    const auto& p = a.particles();
    const std::size_t s = slotOf(p, id);
    b.addParticle(Vec3(p.x[s], p.y[s], p.z[s]), p.radius[s], 0, Vec3(p.vx[s], p.vy[s], p.vz[s]));
  }
  REQUIRE(a.resolveTimeStep().ok());
  REQUIRE(a.setTimeStep(0.2 * a.stableStepLimit()).ok());
  REQUIRE(b.setTimeStep(a.dt()).ok());
  bool sawHistory = false, sawPermutation = false;
  for (int s = 0; s < 5000; ++s) {
    coreOf(b).listValid = false;  // force a rebuild (and, with sortEvery = 1, a re-sort)
    REQUIRE(a.step().ok());
    REQUIRE(b.step().ok());
    if (s % 250 == 0) {
      sawHistory |= !coreOf(b).historyByIds().empty();
      for (std::size_t i = 0; i < b.particleCount(); ++i)
        sawPermutation |= b.particles().id[i] != a.particles().id[i];
      REQUIRE(test::bytesById(a.particles()) == test::bytesById(b.particles()));
    }
  }
  CHECK(sawHistory);
  CHECK(sawPermutation);
  CHECK(coreOf(b).list.builds > 10 * coreOf(a).list.builds);
  CHECK(test::bytesById(a.particles()) == test::bytesById(b.particles()));
}

TEST_CASE("a rebuild carries the history into the blocks it already has, and the steps after "
          "it keep them", "[contact][history][neighbor]") {
  // a resting pair with a tangential and a rolling spring, its list rebuilt before every
  // evaluation: the springs come through each carry unchanged, and the carry keeps each
  // history block with its size, so that neither it nor the evaluations after it free or
  // allocate one (before, each rebuild did three times)
  World w(pairModel());
  const double r = 0.5e-3, ov = 1e-6;
  WorldCore& c = sprungPair(w, r, ov);
  // each block's memory and size, last's then next's
  auto blocks = [&] {
    std::vector<std::pair<const double*, int64_t>> v;
    for (const auto* set : {&c.history.last, &c.history.next})
      for (const HistoryBlock& b : *set) v.emplace_back(b.data.data(), b.cap);
    return v;
  };
  for (int k = 0; k < 12; ++k) {
    const auto before = blocks();
    c.rebuild();
    if (k > 0) CHECK(blocks() == before);  // (the first evaluation made only `last`)
    c.computeForces();
    CHECK(c.history.value(c.pairBuffer.posOf, 0, 0) == 2e-7);
    CHECK(c.history.value(c.pairBuffer.posOf, 0, 3) == 1e-7);
    for (int q : {1, 2, 4, 5}) CHECK(c.history.value(c.pairBuffer.posOf, 0, q) == 0.0);
    if (k > 0) {  // last and next swapped: the same blocks, the same sizes
      auto now = blocks(), was = before;
      std::sort(now.begin(), now.end());
      std::sort(was.begin(), was.end());
      CHECK(now == was);
    }
  }
  CHECK(c.list.builds >= 13);
  CHECK(blocks().size() == 2);
}
