// Bed packing measures (engine/include/dem/packing.hpp, engine/analysis/packing.cpp) against analytic answers: the part of a
// sphere inside a box (half, quarter and eighth at a face, edge and corner; the cap at any
// depth; the eight boxes around a point summing to the sphere), the FCC and simple cubic
// fractions in windows of whole cells at any offset, and phi_0 of a lattice bed whose slab
// face cuts a row of beads, where only the exact part of each cut bead gives the right value.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "dem/packing.hpp"
#include "dem/world.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

const double kPi = std::numbers::pi;

Aabb box(const Vec3& lo, const Vec3& hi) {
  Aabb b;
  b.lo = lo;
  b.hi = hi;
  return b;
}

// volume of the cap of a sphere of radius r beyond a plane at distance a from its centre
double capVolume(double r, double a) {
  if (a >= r) return 0.0;
  if (a <= -r) return 4.0 / 3.0 * kPi * r * r * r;
  return kPi * (r - a) * (r - a) * (2.0 * r + a) / 3.0;
}

// volume fraction of spheres of radius r at the points of `sites` (one lattice cell of edge
// a, repeated) inside the window [lo, lo + size]
double latticeFraction(const std::vector<Vec3>& sites, double a, double r, const Vec3& lo,
                       const Vec3& size) {
  const Aabb w = box(lo, lo + size);
  double v = 0.0;
  const int n = int(std::ceil(size.maxCoeff() / a)) + 2;
  const Vec3 base = a * (lo / a).array().floor().matrix() - Vec3::Constant(a);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        for (const Vec3& s : sites) v += sphereBoxVolume(base + a * (Vec3(i, j, k) + s), r, w);
  return v / size.prod();
}

}  // namespace

TEST_CASE("the part of a sphere inside a box: half, quarter and eighth, the cap at any depth, "
          "and the eight boxes around any point add up to the sphere",
          "[analysis][packing]") {
  const double r = 0.7, V = 4.0 / 3.0 * kPi * r * r * r;
  const Vec3 c(0.1, -0.2, 0.3);
  const double far = 10.0;
  CHECK(sphereBoxVolume(c, r, box(c - Vec3::Constant(far), c + Vec3::Constant(far))) ==
        Approx(V).epsilon(1e-14));
  CHECK(sphereBoxVolume(c, r, box(c + Vec3(r, -far, -far), c + Vec3::Constant(far))) == 0.0);
  CHECK(sphereBoxVolume(c, r, box(Vec3(c.x(), -far, -far), Vec3::Constant(far))) ==
        Approx(V / 2).epsilon(1e-12));
  CHECK(sphereBoxVolume(c, r, box(Vec3(c.x(), c.y(), -far), Vec3::Constant(far))) ==
        Approx(V / 4).epsilon(1e-12));
  CHECK(sphereBoxVolume(c, r, box(c, Vec3::Constant(far))) == Approx(V / 8).epsilon(1e-12));
  // a cap behind a plane normal to each axis, at depths from a sliver to nearly the whole
  for (int axis = 0; axis < 3; ++axis)
    for (double a : {-0.999, -0.9, -0.5, -0.1, -1e-3, 0.0, 1e-3, 0.1, 0.5, 0.9, 0.999}) {
      Vec3 lo = Vec3::Constant(-far), hi = Vec3::Constant(far);
      lo[axis] = c[axis] + a * r;
      INFO("axis " << axis << ", plane at " << a << " r");
      CHECK(sphereBoxVolume(c, r, box(lo, hi)) == Approx(capVolume(r, a * r)).margin(1e-12 * V));
    }
  // any point splits a box around the sphere into eight boxes; their parts add up to it
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.1 * r, 1.1 * r);
  double worst = 0.0;
  for (int t = 0; t < 2000; ++t) {
    const Vec3 q = c + Vec3(u(rng), u(rng), u(rng));
    double sum = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 lo, hi;
      for (int d = 0; d < 3; ++d) {
        const bool upper = (corner >> d) & 1;
        lo[d] = upper ? q[d] : c[d] - far;
        hi[d] = upper ? c[d] + far : q[d];
      }
      sum += sphereBoxVolume(c, r, box(lo, hi));
    }
    worst = std::max(worst, std::fabs(sum - V) / V);
  }
  CHECK(worst < 1e-11);
}

TEST_CASE("FCC and simple cubic lattices have phi = pi / (3 sqrt 2) and pi / 6 in any window "
          "of whole cells, at any offset",
          "[analysis][packing]") {
  // the window's faces cut beads at every offset; a lattice is periodic, so the parts cut
  // off at one face are the parts missing at the other, and only exact parts give the value
  const double a = 1.0;
  const std::vector<Vec3> fcc{{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const std::vector<Vec3> sc{{0, 0, 0}};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    const Vec3 lo(u(rng), u(rng), u(rng));
    INFO("window at " << lo.transpose());
    CHECK(latticeFraction(fcc, a, a / (2 * std::sqrt(2.0)), lo, Vec3(2, 3, 2)) ==
          Approx(kPi / (3 * std::sqrt(2.0))).epsilon(1e-10));
    CHECK(latticeFraction(sc, a, 0.5 * a, lo, Vec3(3, 2, 4)) == Approx(kPi / 6).epsilon(1e-10));
  }
}

TEST_CASE("phi_0 of a simple cubic bed counts the exact part of the beads its slab face cuts",
          "[analysis][packing]") {
  // nx x ny x nz touching beads of diameter d on the floor; the footprint reaches d/4 past
  // the last row in x, so with columns of 2 d the slab runs from 2 d to (nx - 1.75) d in x,
  // whole cells in y and z, and its x+ face cuts the beads of the row at (nx - 1.5) d, centre
  // outside, each in a cap of height d/4: 5/32 of a bead. Counting beads by their centres
  // reads (pi/6) (nx - 4) / (nx - 3.75), 4% low for nx = 8.
  const int nx = 8, ny = 7, nz = 9;
  const double d = 1e-3;
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2500});
  m->materials.setPair(g, g, scenes::pairParams(1e3, 2.5e2, 0.5));
  m->timeStep.fractionOfContactTime = 0.1;
  REQUIRE(m->validate().ok());
  World w(m);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) w.addParticle(Vec3(i + 0.5, j + 0.5, k + 0.5) * d, 0.5 * d, g);
  const Aabb footprint = box(Vec3::Zero(), Vec3((nx + 0.25) * d, ny * d, 50 * d));
  const PackingStats s = measurePacking(w, footprint, 2 * d);
  CHECK(s.surface == Approx(nz * d).epsilon(1e-12));
  CHECK(s.phi == Approx(kPi / 6 * (nx - 4 + 5.0 / 32.0) / (nx - 3.75)).epsilon(1e-10));
  // the whole bed under its surface: nx ny nz beads in (nx + 1/4) d x ny d x nz d
  CHECK(s.phiUnderSurface == Approx(kPi / 6 * nx / (nx + 0.25)).epsilon(1e-12));
}
