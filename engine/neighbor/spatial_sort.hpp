#pragma once
// Spatial sorting: particles re-ordered along a Morton (Z-order) curve of their cells, so
// neighbours sit close in memory and the pair loop's gathers hit cache.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

// The slot order that sorts particles by the Morton code of their grid cell (ties by id,
// so the order is deterministic).
std::vector<int32_t> mortonOrder(const ParticleState& p, const CellGrid& grid);

}  // namespace dem
