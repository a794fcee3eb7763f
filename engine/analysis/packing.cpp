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

PackingStats measurePacking(const World& w, const Aabb& f, double column) {
  const ParticleState& p = w.particles();
  PackingStats s;
  const int nx = std::max(1, int(std::round((f.hi.x() - f.lo.x()) / column)));
  const int ny = std::max(1, int(std::round((f.hi.y() - f.lo.y()) / column)));
  const SurfaceMap m = measureSurface(p, f, nx, ny);
  s.surface = m.mean();
  double vol = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] < f.lo.x() || p.x[i] > f.hi.x() || p.y[i] < f.lo.y() || p.y[i] > f.hi.y())
      continue;
    vol += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  const double bulk = (f.hi.x() - f.lo.x()) * (f.hi.y() - f.lo.y()) * (s.surface - f.lo.z());
  s.phi = bulk > 0.0 ? vol / bulk : 0.0;
  const WorldStats st = w.stats();
  s.contacts = st.contacts;
  s.coordination = p.size() ? 2.0 * double(st.contacts) / double(p.size()) : 0.0;
  return s;
}

}  // namespace dem
