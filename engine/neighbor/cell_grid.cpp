#include "neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

void CellGrid::build(const ParticleState& p, double minCell) {
  const std::size_t n = p.size();
  double hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = 0.0;
    hi[a] = 0.0;
  }
  if (n > 0) {
    double l[3] = {p.x[0], p.y[0], p.z[0]}, h[3] = {p.x[0], p.y[0], p.z[0]};
    for (std::size_t i = 1; i < n; ++i) {
      const double c[3] = {p.x[i], p.y[i], p.z[i]};
      for (int a = 0; a < 3; ++a) {
        l[a] = std::min(l[a], c[a]);
        h[a] = std::max(h[a], c[a]);
      }
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = l[a];
      hi[a] = h[a];
    }
  }
  // cap the grid at a few cells per particle: a stray particle far away widens cells
  // instead of allocating a huge empty grid
  const double maxCells = std::max<double>(64.0, 4.0 * double(n));
  cell = minCell;
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      // clamped in double first: a runaway particle must widen cells, not overflow an int
      dims[a] = std::max(1, int(std::min(std::floor((hi[a] - lo[a]) / cell) + 1.0, 1e9)));
      total *= dims[a];
    }
    if (total <= maxCells) break;
    cell *= 1.25;
  }
  const int64_t nc = cellCount();
  cellOf.resize(n);
  cellStart.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = (coord(p.z[i], 2) * dims[1] + coord(p.y[i], 1)) * dims[0] + coord(p.x[i], 0);
    cellOf[i] = c;
    ++cellStart[c + 1];
  }
  for (int64_t c = 0; c < nc; ++c) cellStart[c + 1] += cellStart[c];
  cellItems.resize(n);
  std::vector<int32_t> fill(cellStart.begin(), cellStart.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cellItems[fill[cellOf[i]]++] = int32_t(i);
}

}  // namespace dem
