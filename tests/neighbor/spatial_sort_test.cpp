// Spatial sort (neighbor/spatial_sort.hpp): the order is a permutation, deterministic; its
// first half lies below the median plane across the longest axis and its second half above
// (the cut two threads share is that plane), whichever axis is the longest, with the layers
// within one cell of the plane next to each other at the middle; and within each half it
// follows the Morton curve, so consecutive slots stay close in space. The slab order (beds
// that fit in the caches) runs slab by slab across the longest axis instead.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "neighbor/cell_grid.hpp"
#include "neighbor/spatial_sort.hpp"

using namespace dem;

namespace {

// n spheres of r = 0.5 mm at random in a box of the given size, ids in slot order
ParticleState box(std::size_t n, double lx, double ly, double lz, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleState p;
  for (std::size_t k = 0; k < n; ++k)
    p.add(int64_t(k), lx * u(rng), ly * u(rng), lz * u(rng), 0.5e-3, 2600, 0);
  return p;
}

double coordinate(const ParticleState& p, int axis, std::size_t i) {
  return axis == 0 ? p.x[i] : axis == 1 ? p.y[i] : p.z[i];
}

// mean distance between the particles of consecutive slots of `order` in [a, b)
double meanStep(const ParticleState& p, const std::vector<int32_t>& order, std::size_t a,
                std::size_t b) {
  double sum = 0.0;
  for (std::size_t k = a + 1; k < b; ++k) {
    const std::size_t i = std::size_t(order[k - 1]), j = std::size_t(order[k]);
    sum += std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
  }
  return sum / double(b - a - 1);
}

// true when order holds each of 0 .. order.size() - 1 once
bool isPermutation(std::vector<int32_t> order) {
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != int32_t(k)) return false;
  return true;
}

// n spheres at random in a box of sides a > b > c with its side a along `longest`, and their
// grid of 2 mm cells (whose longest axis is then `longest`)
struct Bed {
  double size[3];
  ParticleState p;
  CellGrid grid;
};
Bed bedAlong(int longest, double a, double b, double c, std::size_t n, uint64_t seed) {
  Bed bed{{a, b, c}, {}, {}};
  std::swap(bed.size[0], bed.size[longest]);
  bed.p = box(n, bed.size[0], bed.size[1], bed.size[2], seed);
  bed.grid.build(bed.p, 2e-3);
  return bed;
}

}  // namespace

TEST_CASE("the spatial sort halves the bed at the median plane of its longest axis and "
          "follows the Morton curve within each half", "[neighbor]") {
  const int longest = GENERATE(0, 1, 2);
  const std::size_t n = 5001;  // odd: the median particle goes to the upper half
  const Bed bed = bedAlong(longest, 30e-3, 20e-3, 12e-3, n, 11 + uint64_t(longest));
  const ParticleState& p = bed.p;
  const CellGrid& grid = bed.grid;
  const double* size = bed.size;
  REQUIRE(longestAxis(grid) == longest);
  const std::vector<int32_t> order = mortonOrder(p, grid);

  // a permutation, the same on a second call
  REQUIRE(isPermutation(order));
  CHECK(mortonOrder(p, grid) == order);
  std::vector<int32_t> all(n);
  std::iota(all.begin(), all.end(), 0);

  // slots [0, n / 2) below the plane, the rest at or above it
  const std::size_t half = n / 2;
  double belowMax = -1.0, aboveMin = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = coordinate(p, longest, std::size_t(order[k]));
    if (k < half) belowMax = std::max(belowMax, c);
    else aboveMin = std::min(aboveMin, c);
  }
  CHECK(belowMax < aboveMin);

  // the particles within one cell of the plane: last in the lower half, first in the upper
  // (so the flags along the slots run 0..0 1..1 | 1..1 0..0), and there are some on each side
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = coordinate(p, longest, i);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(half), v.end());
  const double median = v[half];
  int changes = 0, nearBelow = 0, nearAbove = 0;
  bool last = false;
  for (std::size_t k = 0; k < n; ++k) {
    const bool near = std::fabs(coordinate(p, longest, std::size_t(order[k])) - median) < grid.cell;
    if (k > 0 && near != last) ++changes;
    (k < half ? nearBelow : nearAbove) += near;
    last = near;
  }
  CHECK(changes == 2);
  CHECK(nearBelow > 100);
  CHECK(nearAbove > 100);

  // within each half consecutive slots are neighbours on the curve: a step of a few
  // mean spacings (1.1 mm here), against about 11 for a random order
  const double spacing = std::cbrt(size[0] * size[1] * size[2] / double(n));
  for (const auto [a, b] : {std::pair<std::size_t, std::size_t>{0, half}, {half, n}}) {
    INFO("slots " << a << " to " << b);
    CHECK(meanStep(p, order, a, b) < 3.0 * spacing);
  }
  CHECK(meanStep(p, all, 0, n) > 8.0 * spacing);  // (the test's own yardstick: unsorted)
}

TEST_CASE("the slab order runs slab by slab across the longest axis, along the Morton curve "
          "within each, and is the engine's order below kSlabOrderMaxParticles",
          "[neighbor]") {
  const int longest = GENERATE(0, 2);
  const std::size_t n = 4000;
  const Bed bed = bedAlong(longest, 40e-3, 15e-3, 10e-3, n, 3 + uint64_t(longest));
  REQUIRE(longestAxis(bed.grid) == longest);
  const std::vector<int32_t> order = slabOrder(bed.p, bed.grid);
  REQUIRE(isPermutation(order));
  CHECK(slabOrder(bed.p, bed.grid) == order);

  // the slab (the cell along the longest axis) never decreases along the slots, and every
  // slab of the grid holds some particles
  int last = -1, slabs = 0;
  bool ascending = true;
  for (std::size_t k = 0; k < n; ++k) {
    const int s = bed.grid.coord(coordinate(bed.p, longest, std::size_t(order[k])), longest);
    ascending = ascending && s >= last;
    slabs += s != last;
    last = s;
  }
  CHECK(ascending);
  CHECK(slabs == bed.grid.dims[longest]);
  // so a cut anywhere is a plane: the particles before a cut at 0.37 of the slots and those
  // after it overlap along the longest axis by at most one slab
  const std::size_t cut = std::size_t(0.37 * double(n));
  double beforeMax = -1.0, afterMin = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = coordinate(bed.p, longest, std::size_t(order[k]));
    if (k < cut) beforeMax = std::max(beforeMax, c);
    else afterMin = std::min(afterMin, c);
  }
  CHECK(beforeMax - afterMin < bed.grid.cell);
  // within a slab, consecutive slots are close: the Morton curve of its cells
  const double spacing = std::cbrt(bed.size[0] * bed.size[1] * bed.size[2] / double(n));
  CHECK(meanStep(bed.p, order, 0, n) < 3.0 * spacing);

  // the engine's order: slabs for this bed, the Morton halves for one of 32768 particles
  CHECK(spatialOrder(bed.p, bed.grid) == order);
  const Bed big = bedAlong(longest, 40e-3, 15e-3, 10e-3, kSlabOrderMaxParticles, 9);
  CHECK(spatialOrder(big.p, big.grid) == mortonOrder(big.p, big.grid));
  CHECK(spatialOrder(big.p, big.grid) != slabOrder(big.p, big.grid));
}
