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

}  // namespace

TEST_CASE("the spatial sort halves the bed at the median plane of its longest axis and "
          "follows the Morton curve within each half", "[neighbor]") {
  const int longest = GENERATE(0, 1, 2);
  double size[3] = {30e-3, 20e-3, 12e-3};
  std::swap(size[0], size[longest]);  // the 30 mm side along `longest`
  const std::size_t n = 5001;  // odd: the median particle goes to the upper half
  const ParticleState p = box(n, size[0], size[1], size[2], 11 + uint64_t(longest));
  CellGrid grid;
  grid.build(p, 2e-3);
  REQUIRE(longestAxis(grid) == longest);
  const std::vector<int32_t> order = mortonOrder(p, grid);

  // a permutation, the same on a second call
  std::vector<int32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  std::vector<int32_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  REQUIRE(sorted == all);
  CHECK(mortonOrder(p, grid) == order);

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
  double size[3] = {40e-3, 15e-3, 10e-3};
  std::swap(size[0], size[longest]);  // the 40 mm side along `longest`
  const std::size_t n = 4000;
  const ParticleState p = box(n, size[0], size[1], size[2], 3 + uint64_t(longest));
  CellGrid grid;
  grid.build(p, 2e-3);
  REQUIRE(longestAxis(grid) == longest);
  const std::vector<int32_t> order = slabOrder(p, grid);
  std::vector<int32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  std::vector<int32_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  REQUIRE(sorted == all);
  CHECK(slabOrder(p, grid) == order);

  // the slab (the cell along the longest axis) never decreases along the slots, and every
  // slab of the grid holds some particles
  int last = -1, slabs = 0;
  bool ascending = true;
  for (std::size_t k = 0; k < n; ++k) {
    const int s = grid.coord(coordinate(p, longest, std::size_t(order[k])), longest);
    ascending = ascending && s >= last;
    slabs += s != last;
    last = s;
  }
  CHECK(ascending);
  CHECK(slabs == grid.dims[longest]);
  // so a cut anywhere is a plane: the particles before a cut at 0.37 of the slots and those
  // after it overlap along the longest axis by at most one slab
  const std::size_t cut = std::size_t(0.37 * double(n));
  double beforeMax = -1.0, afterMin = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double c = coordinate(p, longest, std::size_t(order[k]));
    if (k < cut) beforeMax = std::max(beforeMax, c);
    else afterMin = std::min(afterMin, c);
  }
  CHECK(beforeMax - afterMin < grid.cell);
  // within a slab, consecutive slots are close: the Morton curve of its cells
  const double spacing = std::cbrt(size[0] * size[1] * size[2] / double(n));
  CHECK(meanStep(p, order, 0, n) < 3.0 * spacing);

  // the engine's order: slabs for this bed, the Morton halves for one of 32768 particles
  CHECK(spatialOrder(p, grid) == order);
  const ParticleState big = box(kSlabOrderMaxParticles, size[0], size[1], size[2], 9);
  CellGrid bigGrid;
  bigGrid.build(big, 2e-3);
  CHECK(spatialOrder(big, bigGrid) == mortonOrder(big, bigGrid));
  CHECK(spatialOrder(big, bigGrid) != slabOrder(big, bigGrid));
}
