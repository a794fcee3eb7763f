#include "analysis/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dem {

double SurfaceMap::mean() const {
  double s = 0.0;
  for (double h : height) s += h;
  return height.empty() ? 0.0 : s / double(height.size());
}

SurfaceMap measureSurface(const ParticleState& p, const Aabb& f, int nx, int ny) {
  SurfaceMap m;
  m.lo[0] = f.lo.x();
  m.lo[1] = f.lo.y();
  m.hi[0] = f.hi.x();
  m.hi[1] = f.hi.y();
  m.nx = std::max(1, nx);
  m.ny = std::max(1, ny);
  m.height.assign(std::size_t(m.nx) * m.ny, f.lo.z());
  const double sx = m.nx / (m.hi[0] - m.lo[0]), sy = m.ny / (m.hi[1] - m.lo[1]);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int cx = int(std::floor((p.x[i] - m.lo[0]) * sx));
    const int cy = int(std::floor((p.y[i] - m.lo[1]) * sy));
    if (cx < 0 || cy < 0 || cx >= m.nx || cy >= m.ny) continue;
    double& h = m.height[std::size_t(cy) * m.nx + cx];
    h = std::max(h, p.z[i] + p.radius[i]);
  }
  return m;
}

double sphereSliceVolume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc, hi = std::min(b, zc + r) - zc;
  if (hi <= lo) return 0.0;
  // pi * integral of (r^2 - u^2) du from lo to hi
  return std::numbers::pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0);
}

PackingStats measurePacking(const World& w, const Aabb& f, double column) {
  const ParticleState& p = w.particles();
  PackingStats s;
  const int nx = std::max(1, int(std::round((f.hi.x() - f.lo.x()) / column)));
  const int ny = std::max(1, int(std::round((f.hi.y() - f.lo.y()) / column)));
  const SurfaceMap m = measureSurface(p, f, nx, ny);
  s.surface = m.mean();
  // the interior slab, one column in from the sides, floor and surface
  const double x0 = f.lo.x() + column, x1 = f.hi.x() - column;
  const double y0 = f.lo.y() + column, y1 = f.hi.y() - column;
  const double z0 = f.lo.z() + column, z1 = s.surface - column;
  double vol = 0.0, slab = 0.0;
  for (const int32_t i : p.slotsInIdOrder()) {  // sums in id order: the same after a re-sort
    if (p.x[i] < f.lo.x() || p.x[i] > f.hi.x() || p.y[i] < f.lo.y() || p.y[i] > f.hi.y())
      continue;
    const double r = p.radius[i];
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    // lateral cut by centre (unbiased on average), vertical cut exact
    if (p.x[i] >= x0 && p.x[i] < x1 && p.y[i] >= y0 && p.y[i] < y1)
      slab += sphereSliceVolume(p.z[i], r, z0, z1);
  }
  const double bulk = (f.hi.x() - f.lo.x()) * (f.hi.y() - f.lo.y()) * (s.surface - f.lo.z());
  s.phiUnderSurface = bulk > 0.0 ? vol / bulk : 0.0;
  const double slabVol = (x1 - x0) * (y1 - y0) * (z1 - z0);
  s.phi = (x1 > x0 && y1 > y0 && z1 > z0) ? slab / slabVol : s.phiUnderSurface;
  const WorldStats st = w.stats();
  s.contacts = st.contacts;
  s.coordination = p.size() ? 2.0 * double(st.contacts) / double(p.size()) : 0.0;
  return s;
}

}  // namespace dem
