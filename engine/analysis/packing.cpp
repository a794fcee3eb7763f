#include "dem/packing.hpp"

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

namespace {

// insertion sort of a few values (the cut points below)
void sortFew(double* a, int n) {
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && a[j] < a[j - 1]; --j) std::swap(a[j], a[j - 1]);
}

// Area of the disk of radius rho about the origin inside the rectangle [x0, x1] x [y0, y1]:
// the x integral of the disk's chord clipped to [y0, y1], exact piece by piece between the
// abscissae where the chord's ends meet y0 or y1.
double diskRectArea(double rho, double x0, double x1, double y0, double y1) {
  const double a = std::max(x0, -rho), b = std::min(x1, rho);
  if (b <= a || y1 <= -rho || y0 >= rho) return 0.0;
  const double rr = rho * rho;
  auto h = [&](double x) { return std::sqrt(std::max(0.0, rr - x * x)); };
  // antiderivative of h
  auto H = [&](double x) {
    const double t = std::clamp(x / rho, -1.0, 1.0);
    return 0.5 * (x * h(x) + rr * std::asin(t));
  };
  double cut[6] = {a, b};
  int n = 2;
  for (double y : {y0, y1})
    if (std::fabs(y) < rho) {
      const double xc = std::sqrt(rr - y * y);
      for (double x : {-xc, xc})
        if (x > a && x < b) cut[n++] = x;
    }
  sortFew(cut, n);
  double area = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const double u = cut[k], v = cut[k + 1];
    if (v <= u) continue;
    const double hm = h(0.5 * (u + v));
    // on this piece the chord's top is y1 or the circle, its bottom y0 or the circle
    const bool topFlat = y1 < hm, bottomFlat = y0 > -hm;
    const double top = topFlat ? y1 : hm, bottom = bottomFlat ? y0 : -hm;
    if (top <= bottom) continue;
    const double circle = H(v) - H(u);
    area += (topFlat ? y1 * (v - u) : circle) - (bottomFlat ? y0 * (v - u) : -circle);
  }
  return area;
}

// Gauss-Legendre nodes and weights on [0, 1]
constexpr int kGauss = 8;
struct Gauss {
  double x[kGauss], w[kGauss];
  Gauss() {
    for (int i = 0; i < kGauss; ++i) {
      double t = std::cos(std::numbers::pi * (i + 0.75) / (kGauss + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = t;
        for (int k = 2; k <= kGauss; ++k) {
          const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kGauss * (t * p1 - p0) / (t * t - 1.0);
        const double step = p1 / dp;
        t -= step;
        if (std::fabs(step) < 1e-16) break;
      }
      x[i] = 0.5 * (1.0 - t);
      w[i] = 1.0 / ((1.0 - t * t) * dp * dp);
    }
  }
};

}  // namespace

double sphereBoxVolume(const Vec3& c, double r, const Aabb& b) {
  const double x0 = b.lo.x() - c.x(), x1 = b.hi.x() - c.x();
  const double y0 = b.lo.y() - c.y(), y1 = b.hi.y() - c.y();
  const double z0 = std::max(b.lo.z() - c.z(), -r), z1 = std::min(b.hi.z() - c.z(), r);
  if (z1 <= z0 || x1 <= -r || x0 >= r || y1 <= -r || y0 >= r) return 0.0;
  // only the z planes cut it: the exact slice
  if (x0 <= -r && x1 >= r && y0 <= -r && y1 >= r) return sphereSliceVolume(0.0, r, z0, z1);
  // heights where a slice's disk (radius sqrt(r^2 - z^2)) starts to reach an edge or a corner
  // of the rectangle: the slice area is smooth between them
  double cut[2 + 2 * 8] = {z0, z1};
  int n = 2;
  auto reach = [&](double dist2) {
    if (dist2 >= r * r) return;
    const double z = std::sqrt(r * r - dist2);
    for (double s : {-z, z})
      if (s > z0 && s < z1) cut[n++] = s;
  };
  for (double x : {x0, x1}) reach(x * x);
  for (double y : {y0, y1}) reach(y * y);
  for (double x : {x0, x1})
    for (double y : {y0, y1}) reach(x * x + y * y);
  sortFew(cut, n);
  // on each piece the area is smooth inside but for (z - z*)^(3/2) ends, which the smoothstep
  // z = u + (v - u)(3t^2 - 2t^3) flattens; adaptive Gauss-Legendre in t takes care of the
  // disk radius sqrt(r^2 - z^2), whose branch point lies just past a piece ending near a pole
  static const Gauss g;
  double vol = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const double u = cut[k], v = cut[k + 1];
    if (v <= u) continue;
    auto f = [&](double t) {
      const double z = u + (v - u) * t * t * (3.0 - 2.0 * t);
      const double dz = (v - u) * 6.0 * t * (1.0 - t);
      return dz * diskRectArea(std::sqrt(std::max(0.0, r * r - z * z)), x0, x1, y0, y1);
    };
    auto rule = [&](double a, double b) {
      double sum = 0.0;
      for (int i = 0; i < kGauss; ++i) sum += g.w[i] * f(a + (b - a) * g.x[i]);
      return (b - a) * sum;
    };
    const double tol = 1e-13 * r * r * r;
    auto adapt = [&](auto& self, double a, double b, double whole, int depth) -> double {
      const double m = 0.5 * (a + b), left = rule(a, m), right = rule(m, b);
      if (depth == 0 || std::fabs(left + right - whole) < tol) return left + right;
      return self(self, a, m, left, depth - 1) + self(self, m, b, right, depth - 1);
    };
    vol += adapt(adapt, 0.0, 1.0, rule(0.0, 1.0), 20);
  }
  return vol;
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
  Aabb interior;
  interior.lo = Vec3(x0, y0, z0);
  interior.hi = Vec3(x1, y1, z1);
  double vol = 0.0, slab = 0.0;
  for (const int32_t i : p.slotsInIdOrder()) {  // sums in id order: the same after a re-sort
    if (p.x[i] < f.lo.x() || p.x[i] > f.hi.x() || p.y[i] < f.lo.y() || p.y[i] > f.hi.y())
      continue;
    const double r = p.radius[i];
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    // each bead's exact part inside the slab, on all six faces: counting beads whole by their
    // centres reads high where a wall's layering puts a row of centres just inside the slab's
    // side (by 0.01-0.02 in a bed 9 beads wide), and scatters by a bead's volume in a slab
    // a few beads wide
    slab += sphereBoxVolume(Vec3(p.x[i], p.y[i], p.z[i]), r, interior);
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
