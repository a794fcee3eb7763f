// Overlap relaxation with a speed cap (overlap_relax.hpp).
#include "prepare/overlap_relax.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "world/world_core.hpp"

namespace dem {

namespace {

// caps |v| and r |omega| of every particle at vmax; each particle on its own, so the result
// is independent of the thread count
void capSpeeds(ParticleState& p, double vmax) {
  const double v2max = vmax * vmax;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (v2 > v2max) {
      const double s = vmax / std::sqrt(v2);
      p.vx[i] *= s;
      p.vy[i] *= s;
      p.vz[i] *= s;
    }
    const double r = p.radius[i];
    const double w2 = (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) * r * r;
    if (w2 > v2max) {
      const double s = vmax / std::sqrt(w2);
      p.wx[i] *= s;
      p.wy[i] *= s;
      p.wz[i] *= s;
    }
  }
}

}  // namespace

Result<OverlapRelaxReport> relaxOverlaps(World& world, const OverlapRelaxOptions& o) {
  OverlapRelaxReport rep;
  if (world.particleCount() == 0) return rep;
  if (world.dt() == 0.0) {
    Status s = world.resolveTimeStep();
    if (!s) return s.error();
  }
  WorldCore& c = coreOf(world);
  double rMin = 1e300;
  for (double r : c.particles.radius) rMin = std::min(rMin, r);
  rep.speedCap = o.maxSpeed > 0.0 ? o.maxSpeed : 0.01 * rMin / world.dt();
  const int64_t every = std::max<int64_t>(1, o.checkEvery);
  // the first measurement needs the lists: one force pass at the start positions
  if (!c.forcesValid) c.computeForces();
  rep.initialOverlap = world.stats().maxOverlapRelative;
  rep.finalOverlap = rep.initialOverlap;
  while (rep.finalOverlap >= o.targetOverlap) {
    if (rep.steps >= o.maxSteps) {
      std::ostringstream s;
      s << world.model().sourceFile << ": overlap relaxation: after " << rep.steps
        << " steps the largest overlap is still " << 100.0 * rep.finalOverlap
        << "% of a diameter (target " << 100.0 * o.targetOverlap
        << "%); the particles may be packed too densely for their region, or the target is "
           "below the overlap their weight causes (m g / k_n)";
      return Error{s.str()};
    }
    for (int64_t k = 0; k < every; ++k) {
      Status s = world.step(1);
      if (!s) return s.error();
      capSpeeds(c.particles, rep.speedCap);
    }
    rep.steps += every;
    rep.finalOverlap = world.stats().maxOverlapRelative;
  }
  // at rest: the run starts from the relaxed positions with no kinetic energy
  ParticleState& p = c.particles;
  std::fill(p.vx.begin(), p.vx.end(), 0.0);
  std::fill(p.vy.begin(), p.vy.end(), 0.0);
  std::fill(p.vz.begin(), p.vz.end(), 0.0);
  std::fill(p.wx.begin(), p.wx.end(), 0.0);
  std::fill(p.wy.begin(), p.wy.end(), 0.0);
  std::fill(p.wz.begin(), p.wz.end(), 0.0);
  c.forcesValid = false;  // dashpots saw the old velocities
  return rep;
}

}  // namespace dem
