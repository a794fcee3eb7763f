#pragma once
// Glass beads with steel walls and tools at the limits of stiffness, damping and friction, on
// lattices: the hard-case tests' scenes.
#include <cstdint>
#include <memory>

#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/world.hpp"

namespace dem::scenes {

// Glass beads (kBeadMaterial) and steel (kWallMaterial: walls and tools), k_t = k_n / 4;
// every effect on except tools, which the tool tests switch on; g = 9.81 m/s^2, dt 0.05 t_c.
// A box of six walls when `box` is non-empty, without its z+ wall when `openTop` (the hard
// tests: stability, guards, tools, bad input).
std::shared_ptr<Model> beadModel(double kn, double e, const Aabb& box, double muS = 0.3,
                                 double muR = 0.03, bool openTop = false);

// nx * ny * nz beads of radius r (times 1 +- sizeJitter) on a cubic lattice of `spacing`
// starting at lo + spacing/2, each displaced by up to `jitter` and given a random velocity
// of up to v0 per component. Returns the number added (the hard tests' beds).
int latticeBed(World& w, int nx, int ny, int nz, double r, double spacing, const Vec3& lo,
               double jitter, double v0, uint64_t seed, double sizeJitter = 0.05);

}  // namespace dem::scenes
