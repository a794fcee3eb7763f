#pragma once
// Spatial sorting: particles re-ordered along a Morton (Z-order) curve of their cells, so
// neighbours sit close in memory and the pair loop's gathers hit cache.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

// The slot order that sorts particles by the Morton code of their grid cell (ties by id,
// so the order is deterministic), within two halves: first the particles below the median
// of their coordinate along the grid's longest axis, then the rest.
// Why the halves: two threads split the slots near the middle (the pair plan balances
// their work), and every pair across that cut costs a trip between the cores for each line
// of state it reads. The plain curve's middle on a long box is a jagged cut along the short
// axes; the median plane is close to the smallest surface that halves the bed. On the
// plate drag (8,600 particles, 147 x 42 x 31 mm) a cut at the middle crossed 834 pairs and
// 1,935 lines of the 9 moving-state arrays with the plain curve; with the halves, 372 pairs
// and 684 lines at the plane, about 500 and 1,000 a fiftieth of the slots away from it
// (bench/split_lines.py). The 2-thread step runs 1.01-1.05x faster (docs/performance.md,
// change 21). The forces do not depend on the slot order (the sums run in id order), and one
// thread loses nothing measurable: the pairs across the plane are a layer one cell thick.
std::vector<int32_t> mortonOrder(const ParticleState& p, const CellGrid& grid);

// The axis (0, 1, 2) along which the grid has the most cells (the first of equals).
int longestAxis(const CellGrid& grid);

}  // namespace dem
