// World::stats(): energies, contact counts and overlaps, computed on request (the step itself
// measures nothing). Sums run on one thread in id order, so they depend neither on the
// thread count nor on the particles' slot order.
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"

#include "contact/wall_forces.hpp"
#include "dem/world.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

// The overlaps stats() and maxOverlap() measure (> 0 when touching).
inline double pairOverlap(const ParticleState& p, int32_t i, int32_t j) {
  const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  return p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
}

inline double wallOverlap(const ParticleState& p, int32_t i, const Wall& wl) {
  const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                      (p.y[i] - wl.point.y()) * wl.normal.y() +
                      (p.z[i] - wl.point.z()) * wl.normal.z();
  return p.radius[i] - dist;
}

}  // namespace

WorldStats World::stats() const {
  const WorldCore& c = *core_;
  const ParticleState& p = c.particles;
  const Model& m = c.model();
  WorldStats s;
  s.time = c.time;
  s.step = c.step;
  s.particles = p.size();
  // per-particle terms summed in id order: independent of slot order and thread count
  std::vector<int32_t> byId(c.nextId, -1);
  for (std::size_t i = 0; i < p.size(); ++i) byId[p.id[i]] = int32_t(i);
  for (int32_t i : byId) {
    if (i < 0) continue;
    const double mass = 1.0 / p.invMass[i];
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    s.kineticTranslational += 0.5 * mass * v2;
    s.kineticRotational += 0.5 / p.invInertia(std::size_t(i)) *
                           (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    if (m.effects.gravity)
      s.potentialGravity -= mass * (m.gravity.x() * p.x[i] + m.gravity.y() * p.y[i] +
                                    m.gravity.z() * p.z[i]);
    s.maxSpeed = std::max(s.maxSpeed, std::sqrt(v2));
  }
  // particle pairs in id order too: owners by id, each row's partners by id (the list's order)
  if (c.listValid) {
    const NeighborList& nl = c.list;
    const int nm = int(c.model().materials.size());
    for (const int32_t i : byId) {
      if (i < 0) continue;
      for (int32_t k = nl.rowStart[i]; k < nl.rowStart[i + 1]; ++k) {
        const int32_t j = nl.partner[k];
        const double ov = pairOverlap(p, i, j);
        if (ov <= 0.0) continue;
        ++s.contacts;
        s.elasticContact +=
            0.5 * c.tableView().rows[p.material[i] * nm + p.material[j]].kn * ov * ov;
        s.maxOverlap = std::max(s.maxOverlap, ov);
        s.maxOverlapRelative =
            std::max(s.maxOverlapRelative, ov / (2.0 * std::min(p.radius[i], p.radius[j])));
      }
    }
    // wall contacts by particle id as well (the candidates are in slot order)
    if (const WallContacts* w = c.findEffect<WallContacts>()) {
      for (const int32_t k : p.entriesInIdOrder(w->slot)) {
        const int32_t i = w->slot[k];
        const Wall& wl = m.walls[w->wall[k]];
        const double ov = wallOverlap(p, i, wl);
        if (ov <= 0.0) continue;
        ++s.wallContacts;
        s.elasticContact += 0.5 * c.tableView().rows[p.material[i] * nm + wl.material].kn * ov * ov;
        s.maxOverlap = std::max(s.maxOverlap, ov);
        s.maxOverlapRelative = std::max(s.maxOverlapRelative, ov / (2.0 * p.radius[i]));
      }
    }
  }
  return s;
}

double World::maxOverlap() const {
  const WorldCore& c = *core_;
  if (!c.listValid) return stats().maxOverlap;  // (stats counts only over a valid list)
  const ParticleState& p = c.particles;
  const NeighborList& nl = c.list;
  const int64_t n = nl.particles();
  double m = 0.0;  // a max: the same whatever the order or the thread count
#pragma omp parallel for schedule(static) reduction(max : m) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i)
    for (int32_t k = nl.rowStart[i]; k < nl.rowStart[i + 1]; ++k)
      m = std::max(m, pairOverlap(p, int32_t(i), nl.partner[k]));
  if (const WallContacts* w = c.findEffect<WallContacts>()) {
    const std::vector<Wall>& walls = c.model().walls;
    for (std::size_t k = 0; k < w->slot.size(); ++k)
      m = std::max(m, wallOverlap(p, w->slot[k], walls[w->wall[k]]));
  }
  return m;
}

}  // namespace dem
