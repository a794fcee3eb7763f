#include "study/plate_drag_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dem/packing.hpp"

namespace dem {

namespace {

// the mean over the box's y-columns of bins about `bin` wide, per x bin
std::vector<double> meanOverY(const ParticleState& p, const Aabb& box, int nx, double bin) {
  const int ny = std::max(1, int(std::round((box.hi.y() - box.lo.y()) / bin)));
  const SurfaceMap m = measureSurface(p, box, nx, ny);
  std::vector<double> h(nx, 0.0);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) h[i] += m.height[std::size_t(j) * nx + i];
    h[i] /= ny;
  }
  return h;
}

}  // namespace

SurfaceProfile surfaceProfile(const ParticleState& p, const Aabb& container, double yc,
                              double halfWidth, double bin) {
  Aabb band = container;
  band.lo.y() = yc - halfWidth;
  band.hi.y() = yc + halfWidth;
  const int nx = std::max(1, int(std::round((band.hi.x() - band.lo.x()) / bin)));
  SurfaceProfile out;
  for (int i = 0; i < nx; ++i)
    out.x.push_back(band.lo.x() + (i + 0.5) * (band.hi.x() - band.lo.x()) / nx);
  out.h = meanOverY(p, band, nx, bin);
  out.hFull = meanOverY(p, container, nx, bin);
  return out;
}

void countParticleVolume(const ParticleState& ps, const Aabb& container, SurfaceProfile& p) {
  const std::size_t nx = p.x.size();
  p.volume.assign(nx, 0.0);
  const double lo = container.lo.x(), w = (container.hi.x() - lo) / double(nx);
  for (const int32_t i : ps.slotsInIdOrder()) {  // sums in id order (packing.cpp)
    const double c = ps.x[i], r = ps.radius[i];
    const long b0 = std::max(0L, long(std::floor((c - r - lo) / w)));
    const long b1 = std::min(long(nx) - 1, long(std::floor((c + r - lo) / w)));
    for (long b = b0; b <= b1; ++b)
      p.volume[std::size_t(b)] += sphereSliceVolume(c, r, lo + double(b) * w, lo + double(b + 1) * w);
  }
}

}  // namespace dem
