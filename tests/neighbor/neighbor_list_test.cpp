// Verlet list with skin (neighbor_list.hpp): it holds exactly the pairs closer than
// r_i + r_j + skin (checked against brute force on a polydisperse set with a size ratio of
// 10), each once, owned by the smaller id and sorted; the World rebuilds it exactly when a
// particle has moved more than skin/2, and between rebuilds it never misses a contact.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "dem/world.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/neighbor_list.hpp"
#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

using PairSet = std::set<std::pair<int64_t, int64_t>>;

// brute force: every pair of ids closer than r_i + r_j + skin
PairSet bruteForce(const ParticleState& p, double skin) {
  PairSet out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const double c = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < c * c)
        out.emplace(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
    }
  return out;
}

// a random polydisperse set: 90% small (r = 0.1 mm), 10% large (r = 1 mm), overlaps allowed,
// ids shuffled with respect to slots
ParticleState randomSet(std::size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleState p;
  std::vector<int64_t> ids(n);
  for (std::size_t k = 0; k < n; ++k) ids[k] = int64_t(k);
  std::shuffle(ids.begin(), ids.end(), rng);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = u(rng) < 0.1 ? 1e-3 : 1e-4 * (1 + 0.2 * u(rng));
    p.add(ids[k], 8e-3 * u(rng), 8e-3 * u(rng), 4e-3 * u(rng), r, 2600, 0);
  }
  return p;
}

}  // namespace

TEST_CASE("the neighbour list holds every pair within r_i + r_j + skin (brute force, size "
          "ratio 10)", "[neighbor]") {
  const double skin = GENERATE(2e-5, 1e-4);
  ParticleState p = randomSet(2000, 42);
  CellGrid g;
  double rMax = 0;
  for (double r : p.radius) rMax = std::max(rMax, r);
  g.build(p, 2 * rMax + skin);
  NeighborList nl;
  nl.build(p, g, skin);
  const PairSet expected = bruteForce(p, skin);
  PairSet got;
  nl.forEachPair([&](std::size_t k, int32_t i, int32_t j) {
    // owned by the smaller id; the owner implied by the row is the one a search finds
    CHECK(p.id[i] < p.id[j]);
    CHECK(nl.ownerOf(k) == i);
    got.emplace(p.id[i], p.id[j]);
  });
  CHECK(nl.sameSlots(p));
  CHECK(nl.pairs() == got.size());  // no duplicates
  CHECK(got == expected);
  CHECK(expected.size() > 1000);  // the test is not vacuous
  // rows sorted by partner id; each particle's in-pairs sorted by owner id, every pair once
  // on each side; the summation order (own row, then in-pairs) is fixed by ids
  std::vector<int> seenAsPartner(nl.pairs(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto partnerId = [&](int32_t k) { return p.id[std::size_t(nl.partner[std::size_t(k)])]; };
    for (int32_t k = nl.rowStart[i] + 1; k < nl.rowStart[i + 1]; ++k)
      CHECK(partnerId(k - 1) < partnerId(k));
    int64_t lastId = -1;
    for (int32_t q = nl.inStart[i]; q < nl.inStart[i + 1]; ++q) {
      const int32_t k = nl.inPair[q];
      ++seenAsPartner[std::size_t(k)];
      CHECK(nl.partner[k] == int32_t(i));
      const int64_t ownerId = p.id[std::size_t(nl.ownerOf(std::size_t(k)))];
      CHECK(ownerId > lastId);
      lastId = ownerId;
    }
    if (nl.rowStart[i] < nl.rowStart[i + 1]) CHECK(partnerId(nl.rowStart[i]) > lastId);
  }
  CHECK(nl.inStart.back() == int32_t(nl.pairs()));
  CHECK(std::count(seenAsPartner.begin(), seenAsPartner.end(), 1) == int64_t(nl.pairs()));
}

// The build finds each pair once, from whichever end comes first in the grid's order, on
// whichever thread holds that end, and then places it in its owner's row: the arrays must not
// depend on how many threads found them.
TEST_CASE("the neighbour list's arrays are the same on 1, 2 and 3 threads", "[neighbor]") {
  ParticleState p = randomSet(6000, 7);
  CellGrid g;
  g.build(p, 2 * 1e-3 + 1e-4);
  const int saved = omp_get_max_threads();
  std::vector<NeighborList> lists(3);
  for (int t = 1; t <= 3; ++t) {
    omp_set_num_threads(t);
    lists[std::size_t(t - 1)].build(p, g, 1e-4);
  }
  omp_set_num_threads(saved);
  const NeighborList& one = lists[0];
  REQUIRE(one.pairs() > 5000);
  for (int t = 2; t <= 3; ++t) {
    INFO(t << " threads");
    const NeighborList& l = lists[std::size_t(t - 1)];
    CHECK(l.rowStart == one.rowStart);
    CHECK(l.partner == one.partner);
    CHECK(l.inStart == one.inStart);
    CHECK(l.inPair == one.inPair);
    CHECK(l.candidates == one.candidates);
  }
}

TEST_CASE("a stray particle far away widens the cells instead of breaking the list",
          "[neighbor]") {
  ParticleState p = randomSet(500, 3);
  p.add(100000, 50.0, -30.0, 10.0, 1e-4, 2600, 0);  // 50 m away
  const double skin = 5e-5;
  CellGrid g;
  g.build(p, 2e-3 + skin);
  CHECK(g.cellCount() <= int64_t(4 * p.size()));
  NeighborList nl;
  nl.build(p, g, skin);
  PairSet got;
  nl.forEachPair([&](std::size_t, int32_t i, int32_t j) { got.emplace(p.id[i], p.id[j]); });
  CHECK(got == bruteForce(p, skin));
}

TEST_CASE("the World rebuilds exactly when a particle has moved more than skin/2",
          "[neighbor]") {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  m->materials.setPair(g, g, scenes::pairParams(1e5, 2.5e4, 0.9));
  m->neighbor.skin = 1e-4;
  World w(m);
  const double v = 0.37, dt = 1e-6;
  w.addParticle(Vec3(0, 0, 0), 0.5e-3, g, Vec3(v, 0, 0));
  w.addParticle(Vec3(0, 0.1, 0), 0.5e-3, g);  // far away, at rest
  REQUIRE(w.setTimeStep(dt).ok());
  REQUIRE(w.step().ok());
  REQUIRE(w.neighborStats().skin == 1e-4);
  // a rebuild at step s happens when the drift since the last build exceeds skin/2
  std::vector<int64_t> at;
  int64_t builds = w.neighborStats().rebuilds;
  for (int s = 0; s < 2000; ++s) {
    REQUIRE(w.step().ok());
    if (w.neighborStats().rebuilds != builds) at.push_back(w.stepCount());
    builds = w.neighborStats().rebuilds;
  }
  const int64_t every = int64_t(std::floor(0.5 * 1e-4 / (v * dt))) + 1;  // 136 steps
  REQUIRE(at.size() >= 10);
  for (std::size_t k = 1; k < at.size(); ++k) {
    // allow one step either way for rounding of the accumulated position
    CHECK(std::llabs(at[k] - at[k - 1] - every) <= 1);
  }
}

TEST_CASE("between rebuilds the list never misses a contact (shaken polydisperse box, size "
          "ratio 10)", "[neighbor]") {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int wm = m->materials.add({"wall", 0.0});
  m->materials.setPair(g, g, scenes::pairParams(2e3, 5e2, 0.5, 0.3));
  m->materials.setPair(g, wm, scenes::pairParams(2e3, 5e2, 0.5, 0.3));
  m->effects.gravity = m->effects.walls = m->effects.friction = m->effects.rotation = true;
  Aabb box;
  box.lo = Vec3(0, 0, 0);
  box.hi = Vec3(8e-3, 8e-3, 8e-3);
  scenes::addBoxWalls(*m, box, wm);
  m->neighbor.sortEvery = 2;
  m->timeStep.fractionOfContactTime = 0.02;
  World w(m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // 300 small (0.1 mm) and 12 large (1 mm) spheres, non-overlapping, falling
  int placed = 0;
  std::vector<Vec3> xs;
  std::vector<double> rs;
  while (placed < 312) {
    const double r = placed % 26 == 0 ? 1e-3 : 1e-4;
    const Vec3 x(r + (8e-3 - 2 * r) * u(rng), r + (8e-3 - 2 * r) * u(rng),
                 r + (8e-3 - 2 * r) * u(rng));
    bool ok = true;
    for (std::size_t k = 0; k < xs.size() && ok; ++k) ok = (xs[k] - x).norm() > r + rs[k];
    if (!ok) continue;
    xs.push_back(x);
    rs.push_back(r);
    w.addParticle(x, r, g, Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1));
    ++placed;
  }
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.setTimeStep(0.3 * w.stableStepLimit()).ok());
  // stats() counts the touching pairs it finds in the World's list (each pair once: the
  // list's own tests): a contact the list missed makes the count fall short of the brute
  // force's
  int touching = 0;
  const int64_t b0 = w.neighborStats().rebuilds;
  for (int s = 0; s < 6000; ++s) {
    REQUIRE(w.step().ok());
    if (s % 20 != 0) continue;
    const PairSet contacts = bruteForce(w.particles(), 0.0);
    touching += int(contacts.size());
    CHECK(w.stats().contacts == contacts.size());
  }
  CHECK(w.neighborStats().rebuilds - b0 > 5);  // it did rebuild (and re-sort) along the way
  CHECK(touching > 100);
}
