#pragma once
// Relaxing an insertion with large overlaps (particles read from a file, or placed by a host,
// overlapping by up to half a radius) without an explosion.
//
// How: the contact law is left as it is, and so is the step; during the relaxation every
// particle's speed (and the surface speed r |omega| of its spin) is capped at `maxSpeed` at
// the end of each step. A contact with overlap delta stores (1/2) k_n delta^2; released in one
// contact time it would launch the pair at delta sqrt(k_n / m), which for delta = r/2 is far
// above any bed speed (metres per second for glass beads, and the launched particle breaks
// through walls and tools). With the cap the pairs are pushed apart at most at maxSpeed, so
// each step moves a particle by at most about maxSpeed dt (the default: 1% of the smallest
// radius per step), the stored energy goes into the cap (the cap only ever removes kinetic
// energy), and the overlaps drain in a few thousand steps. Once the largest overlap is below
// `targetOverlap` (relative to the smaller diameter) every velocity and spin is set to zero.
//
// The relaxation advances the World's step count and time (it is preparation: start the
// run's clock after it). Results do not depend on the thread count.
#include <cstdint>

#include "dem/error.hpp"
#include "dem/world.hpp"

namespace dem {

struct OverlapRelaxOptions {
  double maxSpeed = 0.0;        // m/s; 0: 0.01 r_min / dt
  // done when every overlap < this * the smaller diameter. What is left is released at about
  // targetOverlap d sqrt(k_n / m_eff) when the run starts (1e-4 d: 0.04 m/s for 1 mm glass
  // beads at k_n = 1e5 N/m; 1e-2 d would be 4 m/s, an explosion of its own)
  double targetOverlap = 1e-4;
  int64_t maxSteps = 200000;    // gives up (with an error naming the overlap left) after this
  int64_t checkEvery = 20;      // steps between overlap measurements
};

struct OverlapRelaxReport {
  int64_t steps = 0;
  double initialOverlap = 0.0;  // largest overlap / smaller diameter, before
  double finalOverlap = 0.0;    // after
  double speedCap = 0.0;        // m/s used
};

Result<OverlapRelaxReport> relaxOverlaps(World& world, const OverlapRelaxOptions& options = {});

}  // namespace dem
