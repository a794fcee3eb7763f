#pragma once
// Bulk packing measures of a bed: the free surface, the bulk volume fraction phi under it and
// the coordination number Z (paper §3-4).
#include <vector>

#include "dem/math.hpp"
#include "dem/world.hpp"

namespace dem {

// Height of the free surface on a regular nx x ny grid of columns over the footprint
// [lo, hi] (x, y): the top (z + r) of the highest particle whose centre lies in the column.
// Empty columns get the floor height.
struct SurfaceMap {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  int nx = 0, ny = 0;
  std::vector<double> height;  // nx * ny, row-major in x
  double mean() const;
};
SurfaceMap measureSurface(const ParticleState& p, const Aabb& footprint, int nx, int ny);

struct PackingStats {
  double phi = 0.0;          // particle volume / bulk volume under the mean free surface
  double surface = 0.0;      // mean free-surface height, m
  double coordination = 0.0;  // Z: particle-particle contacts per particle (2 C / N)
  std::size_t contacts = 0;
};

// phi from the bed volume between the floor (footprint.lo.z) and the mean free surface over
// the footprint, using columns about `column` wide; Z from the touching pairs.
PackingStats measurePacking(const World& w, const Aabb& footprint, double column);

}  // namespace dem
