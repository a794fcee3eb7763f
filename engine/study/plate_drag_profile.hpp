#pragma once
// The free surface along x in a plate's band and over the container's width, with the
// particle volume per x bin: what phi_f is measured from, before and after the drag
// (study/plate_drag_phases.hpp, measurePlateDrag).
#include <vector>

#include "dem/math.hpp"
#include "dem/particle_state.hpp"

namespace dem {

// Per x bin, the mean over y-columns of the top of the highest particle, in the plate's band
// |y - yc| <= halfWidth (h, the trough) and over the container's whole width (hFull, which
// also sees the berms the plate pushed aside).
struct SurfaceProfile {
  std::vector<double> x, h, hFull;  // m: bin centres and heights
  // particle volume per x bin over the container's whole width and height, m^3 (empty where a
  // run resumed from files written before it was recorded)
  std::vector<double> volume;
};

// The surface on bins of about `bin` metres along the container's x extent; no volume.
SurfaceProfile surfaceProfile(const ParticleState& p, const Aabb& container, double yc,
                              double halfWidth, double bin);

// Fills profile.volume: each particle's volume split exactly between the x bins it spans (the
// profile's bins, equal widths over the container), so a particle that moves a little moves
// a little volume, not all of it from one bin to the next. Sums in id order.
void countParticleVolume(const ParticleState& p, const Aabb& container, SurfaceProfile& profile);

}  // namespace dem
