#include "analysis/fields.hpp"

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <sstream>

#include "core/parallel.hpp"

namespace dem {

namespace {

constexpr double kPi = std::numbers::pi;
// The Gaussian is cut at 3 standard deviations. Minus its first-order Taylor polynomial in r^2
// at the cut, it is 0 there with a zero slope (C1): a kernel with a kink at its cut aliases on
// a lattice (gradient errors of ~1% at w = d, against 1e-4 with the kink removed).
constexpr double kGaussCut = 3.0;
const double kGaussTail = std::exp(-0.5 * kGaussCut * kGaussCut);
// int_0^3w 4 pi r^2 W(r) dr = 4 pi w^3 kGaussNorm for the unnormalised
// W = exp(-r^2/2w^2) - T (1 + (rc^2 - r^2)/(2 w^2)), T = exp(-rc^2/2w^2), rc = 3w
const double kGaussNorm = std::sqrt(kPi / 2.0) * std::erf(kGaussCut / std::sqrt(2.0)) -
                          kGaussCut * kGaussTail -
                          kGaussTail * (std::pow(kGaussCut, 3) / 3.0 + std::pow(kGaussCut, 5) / 15.0);

}  // namespace

double cgKernel(CgKernel k, double w, double r) {
  if (k == CgKernel::Gaussian) {
    if (r >= kGaussCut * w) return 0.0;
    const double rc = kGaussCut * w;
    return (std::exp(-0.5 * r * r / (w * w)) - kGaussTail * (1.0 + 0.5 * (rc * rc - r * r) / (w * w))) /
           (4.0 * kPi * w * w * w * kGaussNorm);
  }
  // Lucy (1929): 105 / (16 pi c^3) (1 + 3s)(1 - s)^3
  const double s = r / w;
  if (s >= 1.0) return 0.0;
  const double q = 1.0 - s;
  return 105.0 / (16.0 * kPi * w * w * w) * (1.0 + 3.0 * s) * q * q * q;
}

double cgKernelGradOverR(CgKernel k, double w, double r) {
  if (k == CgKernel::Gaussian) {
    if (r >= kGaussCut * w) return 0.0;
    // d/dr of the above: (r/w^2) (T - exp(-r^2/2w^2))
    return (kGaussTail - std::exp(-0.5 * r * r / (w * w))) /
           (4.0 * kPi * w * w * w * kGaussNorm * w * w);
  }
  // dW/dr = -105 * 12 s (1 - s)^2 / (16 pi c^4), divided by r = s c
  const double s = r / w;
  if (s >= 1.0) return 0.0;
  const double q = 1.0 - s;
  return -315.0 * q * q / (4.0 * kPi * w * w * w * w * w);
}

double cgKernelCutoff(CgKernel k, double w) { return k == CgKernel::Gaussian ? kGaussCut * w : w; }

double sphereIntersectionVolume(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  if (d <= std::abs(R - r)) {
    const double m = std::min(R, r);
    return 4.0 / 3.0 * kPi * m * m * m;
  }
  // the lens of two cutting spheres (sum of two spherical caps)
  const double a = R + r - d;
  return kPi * a * a * (d * d + 2.0 * d * (R + r) - 3.0 * (R - r) * (R - r)) / (12.0 * d);
}

double maxShearRateXZ(const Mat3& g) {
  // Eqs. 12-14 (x = 0, z = 2), then Eq. 11
  const double exx = g(0, 0), ezz = g(2, 2), exz = 0.5 * (g(0, 2) + g(2, 0));
  const double h = 0.5 * (exx - ezz);
  return std::sqrt(h * h + exz * exz);
}

// --- sampler ------------------------------------------------------------------------------

FieldSampler::FieldSampler(const ParticleState& p, const Aabb& region, const CgParams& prm)
    : prm_(prm) {
  kernelCut_ = cgKernelCutoff(prm.kernel, prm.width);
  double rMax = 0.0;
  for (double r : p.radius) rMax = std::max(rMax, r);
  phiCut_ = prm.phiRadius > 0.0 ? prm.phiRadius + rMax : 0.0;
  const double cut = std::max(kernelCut_, phiCut_);
  // cells of half the longest reach: about 15 cut^3 searched per point instead of 27
  cell_ = 0.5 * cut;
  reachK_ = int(std::ceil(kernelCut_ / cell_));
  reachPhi_ = phiCut_ > 0.0 ? int(std::ceil(phiCut_ / cell_)) : 0;
  origin_ = region.lo - Vec3::Constant(cut);
  const Vec3 top = region.hi + Vec3::Constant(cut);
  for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil((top[a] - origin_[a]) / cell_)));

  // the particles that can reach the region, in id order, then binned (stable) by cell
  std::vector<int32_t> keep;
  std::vector<int64_t> cellOf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] < origin_.x() || p.y[i] < origin_.y() || p.z[i] < origin_.z() ||
        p.x[i] > top.x() || p.y[i] > top.y() || p.z[i] > top.z())
      continue;
    keep.push_back(int32_t(i));
  }
  std::sort(keep.begin(), keep.end(), [&](int32_t a, int32_t b) { return p.id[a] < p.id[b]; });
  const std::size_t cells = std::size_t(n_[0]) * n_[1] * n_[2];
  cellStart_.assign(cells + 1, 0);
  cellOf.resize(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const int32_t i = keep[k];
    int c[3];
    const double q[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(std::floor((q[a] - origin_[a]) / cell_)), 0, n_[a] - 1);
    cellOf[k] = (int64_t(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
    ++cellStart_[cellOf[k] + 1];
  }
  std::partial_sum(cellStart_.begin(), cellStart_.end(), cellStart_.begin());
  std::vector<int32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  const std::size_t m = keep.size();
  x_.resize(m); y_.resize(m); z_.resize(m);
  vx_.resize(m); vy_.resize(m); vz_.resize(m);
  mass_.resize(m); volume_.resize(m); radius_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const int32_t i = keep[k];
    const int32_t s = fill[cellOf[k]]++;
    x_[s] = p.x[i]; y_[s] = p.y[i]; z_[s] = p.z[i];
    vx_[s] = p.vx[i]; vy_[s] = p.vy[i]; vz_[s] = p.vz[i];
    const double r = p.radius[i];
    radius_[s] = r;
    volume_[s] = 4.0 / 3.0 * kPi * r * r * r;
    // fixed particles (invMass 0) weigh like their volume would at unit density
    mass_[s] = p.invMass[i] > 0.0 ? 1.0 / p.invMass[i] : volume_[s];
  }
}

PointFields FieldSampler::evaluate(const Vec3& q) const {
  PointFields out;
  const double kc2 = kernelCut_ * kernelCut_;
  const double R = prm_.phiRadius;
  const int reach = std::max(reachK_, reachPhi_);
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = int(std::floor((q[a] - origin_[a]) / cell_));
  double phi = 0.0, M = 0.0, lens = 0.0;
  Vec3 P = Vec3::Zero(), G = Vec3::Zero();
  Mat3 S = Mat3::Zero();
  const CgKernel kind = prm_.kernel;
  const double w = prm_.width;
  // cells in a fixed order, particles of a cell in id order: the sums do not depend on
  // the slot order or the thread that evaluates the point
  for (int cz = std::max(0, c[2] - reach); cz <= std::min(n_[2] - 1, c[2] + reach); ++cz)
    for (int cy = std::max(0, c[1] - reach); cy <= std::min(n_[1] - 1, c[1] + reach); ++cy) {
      const int64_t row = (int64_t(cz) * n_[1] + cy) * n_[0];
      const int x0 = std::max(0, c[0] - reach), x1 = std::min(n_[0] - 1, c[0] + reach);
      if (x0 > x1) continue;
      for (int32_t s = cellStart_[row + x0]; s < cellStart_[row + x1 + 1]; ++s) {
        const Vec3 d(q.x() - x_[s], q.y() - y_[s], q.z() - z_[s]);
        const double r2 = d.squaredNorm();
        if (r2 < kc2) {
          const double r = std::sqrt(r2);
          const double W = cgKernel(kind, w, r);
          const Vec3 g = cgKernelGradOverR(kind, w, r) * d;
          const Vec3 v(vx_[s], vy_[s], vz_[s]);
          phi += volume_[s] * W;
          M += mass_[s] * W;
          P += mass_[s] * W * v;
          S += mass_[s] * v * g.transpose();
          G += mass_[s] * g;
        }
        if (R > 0.0) {
          const double reachR = R + radius_[s];
          if (r2 < reachR * reachR) lens += sphereIntersectionVolume(R, radius_[s], std::sqrt(r2));
        }
      }
    }
  out.phi = phi;
  if (R > 0.0) out.phiLocal = lens / (4.0 / 3.0 * kPi * R * R * R);
  if (phi >= prm_.minPhi && M > 0.0) {
    out.u = P / M;
    // grad u = (grad p - u (x) grad rho) / rho: the exact derivative of u = p / rho
    out.gradU = (S - out.u * G.transpose()) / M;
    out.gammaDot = maxShearRateXZ(out.gradU);
  }
  return out;
}

std::vector<PointFields> FieldSampler::evaluate(const std::vector<Vec3>& pts) const {
  std::vector<PointFields> out(pts.size());
  const int64_t n = int64_t(pts.size());
#pragma omp parallel for schedule(dynamic, 16) if (n * int64_t(x_.size()) > kParallelMin * 64)
  for (int64_t k = 0; k < n; ++k) out[k] = evaluate(pts[k]);
  return out;
}

// --- sections ------------------------------------------------------------------------------

int SectionSpec::count(int a) const {
  const double len = hi[a] - lo[a];
  return len > 0.0 && spacing > 0.0 ? std::max(1, int(std::lround(len / spacing))) : 1;
}

double SectionSpec::step(int a) const {
  const double len = hi[a] - lo[a];
  return len > 0.0 ? len / count(a) : spacing;
}

Vec3 SectionSpec::point(int i, int j) const {
  const double a = hi[0] > lo[0] ? lo[0] + (i + 0.5) * step(0) : lo[0];
  const double b = hi[1] > lo[1] ? lo[1] + (j + 0.5) * step(1) : lo[1];
  return plane == Plane::XZ ? Vec3(a, level, b) : Vec3(a, b, level);
}

std::vector<Vec3> SectionSpec::points() const {
  std::vector<Vec3> p;
  p.reserve(std::size_t(count(0)) * count(1));
  for (int j = 0; j < count(1); ++j)
    for (int i = 0; i < count(0); ++i) p.push_back(point(i, j));
  return p;
}

Aabb SectionSpec::bounds() const {
  const Vec3 near = point(0, 0), far = point(count(0) - 1, count(1) - 1);
  Aabb b;
  b.lo = near.cwiseMin(far);
  b.hi = near.cwiseMax(far);
  return b;
}

SectionFields computeSection(const FieldSampler& s, const SectionSpec& spec) {
  SectionFields f;
  f.spec = spec;
  f.n[0] = spec.count(0);
  f.n[1] = spec.count(1);
  const std::vector<PointFields> v = s.evaluate(spec.points());
  const std::size_t n = v.size();
  f.ux.resize(n); f.uy.resize(n); f.uz.resize(n);
  f.phi.resize(n); f.gammaDot.resize(n); f.phiLocal.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    f.ux[k] = v[k].u.x();
    f.uy[k] = v[k].u.y();
    f.uz[k] = v[k].u.z();
    f.phi[k] = v[k].phi;
    f.gammaDot[k] = v[k].gammaDot;
    f.phiLocal[k] = v[k].phiLocal;
  }
  return f;
}

SectionFields computeSection(const ParticleState& p, const SectionSpec& spec,
                             const CgParams& prm) {
  return computeSection(FieldSampler(p, spec.bounds(), prm), spec);
}

double medianDiameter(const ParticleState& p) {
  if (p.size() == 0) return 0.0;
  std::vector<double> d(p.radius);
  const std::size_t mid = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + mid, d.end());
  return 2.0 * d[mid];
}

// --- output --------------------------------------------------------------------------------

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

}  // namespace

std::string sectionVti(const SectionFields& f, const SectionExtras& ex) {
  const SectionSpec& s = f.spec;
  const bool xz = s.plane == SectionSpec::Plane::XZ;
  const std::size_t n = f.size();
  // the arrays, in VTK's point order (x fastest, then y, then z): first in-plane axis fastest
  struct Arr {
    std::string name;
    int comps;
    std::vector<double> v;
  };
  std::vector<Arr> arrays;
  Arr vel{"velocity", 3, {}};
  Arr spd{"speed_over_V", 1, {}};
  vel.v.reserve(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    vel.v.insert(vel.v.end(), {f.ux[k], f.uy[k], f.uz[k]});
    spd.v.push_back(std::sqrt(f.ux[k] * f.ux[k] + f.uy[k] * f.uy[k] + f.uz[k] * f.uz[k]) /
                    ex.speedScale);
  }
  arrays.push_back(std::move(vel));
  arrays.push_back(std::move(spd));
  arrays.push_back({"phi_cg", 1, f.phi});
  arrays.push_back({"gamma_dot", 1, f.gammaDot});
  arrays.push_back({"phi_local", 1, f.phiLocal});
  if (!ex.deltaPhi.empty()) arrays.push_back({"delta_phi", 1, ex.deltaPhi});
  if (!ex.insideTool.empty())
    arrays.push_back({"inside_tool", 1, std::vector<double>(ex.insideTool.begin(), ex.insideTool.end())});

  const Vec3 o = s.point(0, 0);
  const double h0 = s.step(0), h1 = s.step(1);
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  const std::string ext = xz ? "0 " + std::to_string(f.n[0] - 1) + " 0 0 0 " + std::to_string(f.n[1] - 1)
                             : "0 " + std::to_string(f.n[0] - 1) + " 0 " + std::to_string(f.n[1] - 1) + " 0 0";
  x << "  <ImageData WholeExtent=\"" << ext << "\" Origin=\"" << num(o.x()) << " " << num(o.y())
    << " " << num(o.z()) << "\" Spacing=\"" << num(h0) << " " << num(xz ? h0 : h1) << " "
    << num(xz ? h1 : h0) << "\">\n";
  x << "    <Piece Extent=\"" << ext << "\">\n      <PointData Scalars=\"phi_local\" Vectors=\"velocity\">\n";
  std::string blob;
  for (const Arr& a : arrays) {
    x << "        <DataArray type=\"Float64\" Name=\"" << a.name << "\"";
    if (a.comps != 1) x << " NumberOfComponents=\"" << a.comps << "\"";
    x << " format=\"appended\" offset=\"" << blob.size() << "\"/>\n";
    const uint64_t bytes = a.v.size() * sizeof(double);
    blob.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    blob.append(reinterpret_cast<const char*>(a.v.data()), bytes);
  }
  x << "      </PointData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n_";
  x.write(blob.data(), std::streamsize(blob.size()));
  x << "\n  </AppendedData>\n</VTKFile>\n";
  return x.str();
}

std::string sectionCsv(const SectionFields& f, const SectionExtras& ex) {
  const bool xz = f.spec.plane == SectionSpec::Plane::XZ;
  std::string out = xz ? "x_m,z_m" : "x_m,y_m";
  out += ",ux_m_per_s,uy_m_per_s,uz_m_per_s,speed_over_V,phi_cg,gamma_dot_per_s,phi_local";
  if (!ex.deltaPhi.empty()) out += ",delta_phi";
  if (!ex.insideTool.empty()) out += ",inside_tool";
  out += "\n";
  char b[512];
  for (int j = 0; j < f.n[1]; ++j)
    for (int i = 0; i < f.n[0]; ++i) {
      const std::size_t k = std::size_t(j) * f.n[0] + i;
      const Vec3 p = f.spec.point(i, j);
      const double sp =
          std::sqrt(f.ux[k] * f.ux[k] + f.uy[k] * f.uy[k] + f.uz[k] * f.uz[k]) / ex.speedScale;
      int m = std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", p.x(),
                            xz ? p.z() : p.y(), f.ux[k], f.uy[k], f.uz[k], sp, f.phi[k],
                            f.gammaDot[k], f.phiLocal[k]);
      out.append(b, std::size_t(m));
      // (two appends: for "," + std::string&&, GCC 12 warns a false -Wrestrict)
      if (!ex.deltaPhi.empty()) {
        out += ',';
        out += num(ex.deltaPhi[k]);
      }
      if (!ex.insideTool.empty()) out += ex.insideTool[k] ? ",1" : ",0";
      out += "\n";
    }
  return out;
}

}  // namespace dem
