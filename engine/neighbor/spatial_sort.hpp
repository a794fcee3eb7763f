#pragma once
// Spatial sorting: particles re-ordered so that neighbours sit close in memory and the pair
// loop's gathers hit cache: in slabs across the bed on a bed that fits in the caches, along a
// Morton (Z-order) curve of the cells on a larger one (spatialOrder).
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

// Spreads the low 21 bits of v so two zero bits separate each: spread3(x) | spread3(y) << 1 |
// spread3(z) << 2 is the 3-D Morton code of cell (x, y, z).
inline uint64_t spread3(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The slot order of a bed too large for the caches (spatialOrder): by the Morton code of
// the particles' grid cells (ties by id, so the order is deterministic), within the two
// halves of the median plane across the grid's longest axis: first the particles below the
// plane, those within one cell of it last, then those above it, those within one cell of it
// first.
// Why the halves: two threads split the slots near the middle (the pair plan balances
// their work), and every pair across that cut costs a trip between the cores for each line
// of state it reads. The plain curve's middle on a long box is a jagged cut along the short
// axes; the median plane is close to the smallest surface that halves the bed, and the
// layers at it, packed together, put the particles at a cut near it into fewer lines. On the
// plate drag (8,600 particles, 147 x 42 x 31 mm) a cut at the middle crossed 834 pairs and
// 1,935 lines of the 9 moving-state arrays with the plain curve; with the halves, 372 pairs
// and 684 lines, and with the layers packed, 504 lines; a fiftieth of the slots away from the
// middle, about 1,800, 1,000 and 800 (bench/split_lines.py). The halves made the 2-thread
// drag 1.01-1.05x faster and the layers about 1% more (docs/performance.md#median-halves; the
// drag itself, below kSlabOrderMaxParticles, is sorted in slabs). The forces do not depend on
// the slot order (the sums run in id order), and one thread loses nothing measurable: the
// pairs across the plane are a layer one cell thick.
std::vector<int32_t> mortonOrder(const ParticleState& p, const CellGrid& grid);

// The slot order by slab, one cell thick across the grid's longest axis, then by the Morton
// code of the cell within the slab (ties by id, so the order is deterministic).
// Why, on a bed that fits in the caches: a pair's particles lie in one slab or two next to
// each other, so every partner, and every in-pair result the sums read, is at most about two
// slabs of slots away (the plate drag's slabs hold about 220 particles), where the Morton
// curve's jumps put some of them thousands of slots away. And any cut of the slots between
// threads is a plane, with a partial slab at it, wherever the pair plan puts it: the plan's
// cut follows the threads' paces, and in the plate drag sat at 0.53-0.55 of the slots, past
// the median halves' layers. Measured against mortonOrder (docs/performance.md#slab-order):
// 1.006-1.054x on 1 thread and 1.035-1.070x on 2 at 1e4 and 15,000 particles at rest; on a
// bed of 1e5, 0.96-0.99x, the slabs holding thousands of particles, so large beds keep the
// Morton curve.
std::vector<int32_t> slabOrder(const ParticleState& p, const CellGrid& grid);

// Beds of fewer particles than this are sorted in slabs, larger ones along the Morton curve.
inline constexpr std::size_t kSlabOrderMaxParticles = 32768;

// The order the engine re-sorts a bed into (WorldCore::rebuild): slabOrder below
// kSlabOrderMaxParticles, mortonOrder from there up. Either is a function of the positions
// alone, so the slots are the same for any thread count.
std::vector<int32_t> spatialOrder(const ParticleState& p, const CellGrid& grid);

// The axis (0, 1, 2) along which the grid has the most cells (the first of equals).
int longestAxis(const CellGrid& grid);

}  // namespace dem
