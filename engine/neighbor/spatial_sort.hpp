#pragma once
// Spatial sorting: particles re-ordered along a Morton (Z-order) curve of their cells, so
// neighbours sit close in memory and the pair loop's gathers hit cache.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

// The slot order that sorts particles by the Morton code of their grid cell (ties by id,
// so the order is deterministic), within the two halves of the median plane across the
// grid's longest axis: first the particles below the plane, those within one cell of it last,
// then those above it, those within one cell of it first.
// Why the halves: two threads split the slots near the middle (the pair plan balances
// their work), and every pair across that cut costs a trip between the cores for each line
// of state it reads. The plain curve's middle on a long box is a jagged cut along the short
// axes; the median plane is close to the smallest surface that halves the bed, and the
// layers at it, packed together, put the particles at a cut near it into fewer lines. On the
// plate drag (8,600 particles, 147 x 42 x 31 mm) a cut at the middle crossed 834 pairs and
// 1,935 lines of the 9 moving-state arrays with the plain curve; with the halves, 372 pairs
// and 684 lines, and with the layers packed, 504 lines; a fiftieth of the slots away from the
// middle, about 1,800, 1,000 and 800 (bench/split_lines.py). The halves made the 2-thread
// step 1.01-1.05x faster and the layers about 1% more (docs/performance.md, change 21). The
// forces do not depend on the slot order (the sums run in id order), and one thread loses
// nothing measurable: the pairs across the plane are a layer one cell thick.
std::vector<int32_t> mortonOrder(const ParticleState& p, const CellGrid& grid);

// The axis (0, 1, 2) along which the grid has the most cells (the first of equals).
int longestAxis(const CellGrid& grid);

}  // namespace dem
