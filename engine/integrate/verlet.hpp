#pragma once
// Velocity Verlet (kick-drift-kick), symplectic for translation and rotation:
//   v += dt/2 F/m; x += dt v; (forces at the new positions) v += dt/2 F/m.
// Velocity-dependent forces (dashpots, history increments) see the half-step velocity, as
// in LAMMPS. Spheres need no orientation, so rotation integrates only w.
#include "core/thread_split.hpp"
#include "dem/math.hpp"
#include "dem/particle_state.hpp"

namespace dem {

// The sweeps split the particles between threads as `split` says (the pair forces' plan;
// core/thread_split.hpp), so that each thread integrates the particles whose forces it summed.
using KickKernel = void (*)(ParticleState&, double halfDt, const Vec3& gravity,
                            const ThreadSplit& split);

// The half-kick for a scene: gravity and rotation compiled in or out.
KickKernel selectKick(bool gravity, bool rotation);

// The same half-kick on particles [i0, i1), in the calling thread (the closing half-kick,
// done by each thread inside the forces' region: world/step_pipeline.cpp).
using KickRangeKernel = void (*)(ParticleState&, double halfDt, const Vec3& gravity, int64_t i0,
                                 int64_t i1);
KickRangeKernel selectKickRange(bool gravity, bool rotation);

// x += dt v.
void drift(ParticleState& p, double dt);

// The first half of a step in one sweep over the particles: the half-kick, the drift, and
// the largest squared displacement since the reference positions ref[0..2] (the neighbour
// list's, one per particle), NaN when a position is not finite.
// The same operations as kick then drift, so the same results bit for bit.
// The reference positions are single precision, relative to an origin (NeighborList).
struct ReferencePositions {
  const float *x, *y, *z;
  double origin[3];
};
using KickDriftKernel = double (*)(ParticleState&, double halfDt, double dt, const Vec3& gravity,
                                   const ReferencePositions& ref, const ThreadSplit& split);
KickDriftKernel selectKickDrift(bool gravity, bool rotation);

// The closing half-kick of one step and the first half of the next (half-kick, drift, and
// the largest squared displacement since ref, NaN when a position is not finite) on particles
// [i0, i1), in the calling thread, in one pass: the same operations as kickRange then
// kickDrift, so the same results bit for bit. Used inside the pair forces' region when
// nothing looks at the particles between the two steps (world/step_pipeline.cpp): the second
// sweep over the state, from memory on a large bed, is saved.
using KickKickDriftKernel = double (*)(ParticleState&, double halfDt, double dt,
                                       const Vec3& gravity, const ReferencePositions& ref,
                                       int64_t i0, int64_t i1);
KickKickDriftKernel selectKickKickDrift(bool gravity, bool rotation);

}  // namespace dem
