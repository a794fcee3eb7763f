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
  // Bulk volume fraction: the particle volume in the bed's interior slab (the footprint inset
  // by one column from its sides, from one column above the floor to one column below the
  // mean free surface; spheres cut by the slab's faces count their exact part) over the
  // slab's volume. Free of the wall, floor and rough-surface layers, which in a scaled bed
  // only a few tens of diameters deep would otherwise bias phi low by several percent.
  double phi = 0.0;
  // Particle volume over the whole bed volume under the mean free surface (the simple
  // definition; biased low by the surface roughness, about r / bed depth).
  double phiUnderSurface = 0.0;
  double surface = 0.0;      // mean free-surface height, m
  double coordination = 0.0;  // Z: particle-particle contacts per particle (2 C / N)
  std::size_t contacts = 0;
};

// Volume of a sphere (centre height zc, radius r) between the planes z = a and z = b.
double sphereSliceVolume(double zc, double r, double a, double b);

// Volume of the sphere (centre c, radius r) inside the box b, m^3: exact where only the z
// planes cut it, else the z integral of the exact disk-rectangle area by adaptive
// Gauss-Legendre between the heights where the cut changes shape (to about 1e-12 r^3).
double sphereBoxVolume(const Vec3& c, double r, const Aabb& b);

// phi and phiUnderSurface over the footprint (floor at footprint.lo.z), with surface columns
// and slab margins about `column` wide (two mean diameters is a good choice); Z from the
// touching particle pairs.
PackingStats measurePacking(const World& w, const Aabb& footprint, double column);

}  // namespace dem
