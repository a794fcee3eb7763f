#pragma once
// Linked cells: particles binned into a uniform grid by a counting sort (no per-cell
// allocation). Cells are at least one cutoff wide, so every partner of a particle lies in the
// 27 cells around it. The grid spans the particles' current bounding box, so a particle far
// outside the container costs memory only up to a cap (cells are widened past it).
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"

namespace dem {

struct CellGrid {
  double lo[3] = {0, 0, 0};
  double cell = 0.0;  // cell edge, m
  int dims[3] = {1, 1, 1};
  std::vector<int32_t> cellStart;  // size cells+1
  std::vector<int32_t> cellItems;  // particle indices, grouped by cell
  std::vector<int32_t> cellOf;     // cell of each particle

  // Bins all particles with cells of at least minCell.
  void build(const ParticleState& p, double minCell);
  int64_t cellCount() const { return int64_t(dims[0]) * dims[1] * dims[2]; }
  int coord(double v, int axis) const {
    int c = int((v - lo[axis]) / cell);
    return c < 0 ? 0 : (c >= dims[axis] ? dims[axis] - 1 : c);
  }
};

}  // namespace dem
