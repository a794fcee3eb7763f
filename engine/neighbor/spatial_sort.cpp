#include "neighbor/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dem {

namespace {
// Morton codes of the particles' cells.
std::vector<uint64_t> mortonKeys(const ParticleState& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  std::vector<uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const uint64_t cx = grid.coord(p.x[i], 0), cy = grid.coord(p.y[i], 1),
                   cz = grid.coord(p.z[i], 2);
    key[i] = spread3(cx) | spread3(cy) << 1 | spread3(cz) << 2;
  }
  return key;
}

// The slots sorted by (part, key, id).
template <class Part>
std::vector<int32_t> sortedBy(const ParticleState& p, const std::vector<Part>& part,
                              const std::vector<uint64_t>& key) {
  std::vector<int32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    if (part[a] != part[b]) return part[a] < part[b];
    return key[a] != key[b] ? key[a] < key[b] : p.id[a] < p.id[b];
  });
  return order;
}
}  // namespace

int longestAxis(const CellGrid& grid) {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (grid.dims[a] > grid.dims[axis]) axis = a;
  return axis;
}

std::vector<int32_t> mortonOrder(const ParticleState& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  const std::vector<uint64_t> key = mortonKeys(p, grid);
  // the part of the bed a particle lies in, along the longest axis: 0 below the median plane,
  // 1 below it within a cell of it, 2 above it within a cell, 3 above (the median itself
  // counts as above); slots run part by part, along the curve within each
  std::vector<uint8_t> part(n, 0);
  if (n > 1) {
    const int axis = longestAxis(grid);
    const std::vector<double>& c = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
    std::vector<double> v(c);
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(n / 2), v.end());
    const double median = v[n / 2];
    for (std::size_t i = 0; i < n; ++i) {
      const bool above = c[i] >= median, near = std::fabs(c[i] - median) < grid.cell;
      part[i] = uint8_t(above ? (near ? 2 : 3) : (near ? 1 : 0));
    }
  }
  return sortedBy(p, part, key);
}

std::vector<int32_t> slabOrder(const ParticleState& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  const int axis = longestAxis(grid);
  const std::vector<double>& c = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
  std::vector<int32_t> slab(n);
  for (std::size_t i = 0; i < n; ++i) slab[i] = grid.coord(c[i], axis);
  return sortedBy(p, slab, mortonKeys(p, grid));
}

std::vector<int32_t> spatialOrder(const ParticleState& p, const CellGrid& grid) {
  return p.size() < kSlabOrderMaxParticles ? slabOrder(p, grid) : mortonOrder(p, grid);
}

}  // namespace dem
