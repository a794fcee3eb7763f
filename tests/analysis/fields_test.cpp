// Coarse-grained fields, gamma_dot and phi_local (engine/analysis/fields.*, fields_probe.*)
// against analytic answers: lattices with planted velocity fields, lens volumes against
// quasi-Monte Carlo, the FCC volume fraction, a random periodic packing, and the probe in a
// World (files, schedule, a resumed run writing the same files).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <string>

#include "analysis/fields.hpp"
#include "analysis/fields_probe.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "scenes/materials.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"

using namespace dem;
namespace fs = std::filesystem;

namespace {

constexpr double kD = 1e-3;  // particle diameter, m
constexpr double kRho = 2610.0;
const double kPi = std::numbers::pi;

// A simple cubic lattice of n^3 spheres of diameter kD, spacing a, from the origin, with the
// velocity field v(x).
ParticleState cubicLattice(int n, double a, const std::function<Vec3(const Vec3&)>& v) {
  ParticleState p;
  int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        const std::size_t s = p.add(id++, x.x(), x.y(), x.z(), 0.5 * kD, kRho, 0);
        const Vec3 u = v(x);
        p.vx[s] = u.x();
        p.vy[s] = u.y();
        p.vz[s] = u.z();
      }
  return p;
}

SectionSpec section(SectionSpec::Plane pl, double level, double lo0, double hi0, double lo1,
                    double hi1, double h) {
  SectionSpec s;
  s.plane = pl;
  s.level = level;
  s.lo[0] = lo0; s.hi[0] = hi0;
  s.lo[1] = lo1; s.hi[1] = hi1;
  s.spacing = h;
  return s;
}

CgParams params(CgKernel k, double width, double R = 0.0) {
  CgParams c;
  c.kernel = k;
  c.width = width;
  c.phiRadius = R;
  return c;
}

// the 3-D Halton sequence (bases 2, 3, 5): a quasi-Monte Carlo point set
double radicalInverse(uint64_t i, int base) {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= base;
    r += f * double(i % base);
    i /= base;
  }
  return r;
}

}  // namespace

TEST_CASE("both kernels integrate to one and their gradient is dW/dr", "[analysis][fields]") {
  for (CgKernel k : {CgKernel::Gaussian, CgKernel::Lucy}) {
    const double w = 1.3e-3, rc = cgKernelCutoff(k, w);
    double integral = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * rc / n;
      integral += 4.0 * kPi * r * r * cgKernel(k, w, r) * rc / n;
    }
    CHECK(integral == Approx(1.0).epsilon(1e-6));
    CHECK(cgKernel(k, w, rc) == 0.0);
    CHECK(cgKernel(k, w, 0.999999 * rc) < 1e-4 * cgKernel(k, w, 0.0));  // continuous at rc
    for (double r : {0.2 * rc, 0.5 * rc, 0.8 * rc}) {
      const double h = 1e-7 * rc;
      const double fd = (cgKernel(k, w, r + h) - cgKernel(k, w, r - h)) / (2 * h);
      CHECK(cgKernelGradOverR(k, w, r) * r == Approx(fd).epsilon(1e-6));
    }
  }
}

TEST_CASE("a uniformly translating lattice gives u exactly and phi = pi/6", "[analysis][fields]") {
  const Vec3 V(0.1, -0.03, 0.02);
  const int n = 16;
  const ParticleState p = cubicLattice(n, kD, [&](const Vec3&) { return V; });
  const double L = n * kD;
  for (CgKernel k : {CgKernel::Gaussian, CgKernel::Lucy}) {
    const double w = k == CgKernel::Gaussian ? kD : 3 * kD;
    // the whole block, edges included: u is a mass-weighted mean of equal velocities
    const SectionSpec s = section(SectionSpec::Plane::XZ, 0.5 * L, 0, L, 0, L, 0.5 * kD);
    const SectionFields f = computeSection(p, s, params(k, w));
    double phiErr = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      REQUIRE(std::isfinite(f.ux[i]));
      CHECK(std::abs(f.ux[i] - V.x()) <= 1e-14);
      CHECK(std::abs(f.uy[i] - V.y()) <= 1e-14);
      CHECK(std::abs(f.uz[i] - V.z()) <= 1e-14);
      CHECK(f.gammaDot[i] < 1e-9);
      // interior (beyond the kernel's reach of the block faces): phi of a cubic lattice
      const Vec3 q = s.point(int(i % f.n[0]), int(i / f.n[0]));
      const double m = cgKernelCutoff(k, w) + 0.5 * kD;
      if (q.x() > m && q.x() < L - m && q.z() > m && q.z() < L - m)
        phiErr = std::max(phiErr, std::abs(f.phi[i] / (kPi / 6.0) - 1.0));
    }
    INFO("kernel " << int(k) << ": largest relative phi error " << phiErr);
    // lattice aliasing of the kernel only: 1.6e-4 (Gaussian), 4.7e-4 (Lucy) here
    CHECK(phiErr < 1e-3);
  }
}

TEST_CASE("simple shear u_x = G z gives gamma_dot = G/2 away from the edges, in both sections",
          "[analysis][fields]") {
  const double G = 50.0;  // 1/s
  const int n = 24;
  const double L = n * kD;
  const ParticleState p = cubicLattice(n, kD, [&](const Vec3& x) { return Vec3(G * x.z(), 0, 0); });
  for (CgKernel k : {CgKernel::Gaussian, CgKernel::Lucy}) {
    const double w = k == CgKernel::Gaussian ? kD : 3 * kD;
    const double m = cgKernelCutoff(k, w) + 0.5 * kD;  // edge margin
    // vertical section (in-plane du_x/dz) and horizontal section (du_x/dz out of plane)
    for (SectionSpec::Plane pl : {SectionSpec::Plane::XZ, SectionSpec::Plane::XY}) {
      const SectionSpec s = section(pl, 0.5 * L, 0, L, 0, L, 0.5 * kD);
      const SectionFields f = computeSection(p, s, params(k, w));
      double worst = 0.0, edge = 0.0;
      int inner = 0;
      for (int j = 0; j < f.n[1]; ++j)
        for (int i = 0; i < f.n[0]; ++i) {
          const Vec3 q = s.point(i, j);
          const double g = f.gammaDot[std::size_t(j) * f.n[0] + i];
          const double err = std::abs(g / (0.5 * G) - 1.0);
          if ((q.array() > m).all() && (q.array() < L - m).all()) {
            worst = std::max(worst, err);
            ++inner;
          } else if (std::isfinite(g)) {
            edge = std::max(edge, err);
          }
        }
      INFO("kernel " << int(k) << " plane " << int(pl) << ": " << inner
                     << " inner points, worst relative error " << worst << " (edges " << edge << ")");
      REQUIRE(inner > 20);
      CHECK(worst < 0.02);  // the tolerance
      CHECK(worst < 0.01);  // what these kernels reach on a lattice (0.07-0.6%)
    }
  }
}

TEST_CASE("a rigid rotation has gamma_dot = 0 and u = omega x r", "[analysis][fields]") {
  const double W = 20.0;  // rad/s about y through the block centre
  const int n = 20;
  const double L = n * kD;
  const Vec3 c = Vec3::Constant(0.5 * L);
  const Vec3 omega(0, W, 0);
  const ParticleState p =
      cubicLattice(n, kD, [&](const Vec3& x) { return Vec3(omega.cross(x - c)); });
  const SectionSpec s = section(SectionSpec::Plane::XZ, 0.5 * L, 0, L, 0, L, 0.5 * kD);
  const SectionFields f = computeSection(p, s, params(CgKernel::Gaussian, kD));
  const double m = 3 * kD + 0.5 * kD;
  int inner = 0;
  double worstG = 0.0, worstU = 0.0;
  for (int j = 0; j < f.n[1]; ++j)
    for (int i = 0; i < f.n[0]; ++i) {
      const std::size_t k = std::size_t(j) * f.n[0] + i;
      // away from the block's faces (near them u = omega x (mean position - c), whose
      // gradient is not antisymmetric: a boundary artefact of coarse graining, docs/fields.md)
      const Vec3 q = s.point(i, j);
      if ((q.array() > m).all() && (q.array() < L - m).all()) {
        const Vec3 u = omega.cross(q - c);
        worstG = std::max(worstG, f.gammaDot[k]);
        worstU = std::max({worstU, std::abs(f.ux[k] - u.x()), std::abs(f.uz[k] - u.z())});
        ++inner;
      }
    }
  INFO(inner << " inner points: largest gamma_dot " << worstG / W << " W, largest |u - omega x r| "
             << worstU / (W * kD) << " W d");
  CHECK(inner > 20);
  // a shear rate mistaken from the rotation would be of order W / 2; lattice aliasing is 1e-3
  CHECK(worstG < 5e-3 * W);
  CHECK(worstU < 5e-3 * W * kD);
}

TEST_CASE("sphere-sphere lens volumes agree with quasi-Monte Carlo to 1e-3", "[analysis][fields]") {
  const double R = 4.0, r = 0.5;  // in D50: the paper's probe sphere and a particle
  struct Case {
    double R, r, d;
  };
  const Case cases[] = {{R, r, R - r + 0.05}, {R, r, R - 0.2}, {R, r, R}, {R, r, R + 0.3},
                        {R, r, R + r - 0.05}, {1.0, 1.0, 0.3}, {1.0, 1.0, 1.5}, {1.0, 0.7, 1.2}};
  const int N = 1 << 20;
  for (const Case& c : cases) {
    // points in the small sphere's bounding cube, centred at distance d along x
    const double s = std::min(c.R, c.r);
    const Vec3 small = c.r <= c.R ? Vec3(c.d, 0, 0) : Vec3::Zero();
    const Vec3 big = c.r <= c.R ? Vec3::Zero() : Vec3(c.d, 0, 0);
    const double rb = std::max(c.R, c.r);
    int64_t in = 0;
    for (int i = 1; i <= N; ++i) {
      const Vec3 q = small + s * Vec3(2 * radicalInverse(i, 2) - 1, 2 * radicalInverse(i, 3) - 1,
                                      2 * radicalInverse(i, 5) - 1);
      if ((q - small).squaredNorm() < s * s && (q - big).squaredNorm() < rb * rb) ++in;
    }
    const double mc = 8 * s * s * s * double(in) / N;
    const double v = sphereIntersectionVolume(c.R, c.r, c.d);
    INFO("R " << c.R << " r " << c.r << " d " << c.d << ": lens " << v << " QMC " << mc);
    CHECK(std::abs(v - mc) / (4.0 / 3.0 * kPi * s * s * s) < 1e-3);
    CHECK(sphereIntersectionVolume(c.r, c.R, c.d) == Approx(v).epsilon(1e-12));  // symmetric
  }
  // the limits: contained, touching from outside, and continuity at both
  CHECK(sphereIntersectionVolume(R, r, R - r) == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(1e-12));
  CHECK(sphereIntersectionVolume(R, r, R - r + 1e-9) == Approx(4.0 / 3.0 * kPi * r * r * r).epsilon(1e-6));
  CHECK(sphereIntersectionVolume(R, r, R + r) == 0.0);
  CHECK(sphereIntersectionVolume(R, r, R + r - 1e-9) < 1e-12);
  CHECK(sphereIntersectionVolume(R, r, 0.0) == Approx(4.0 / 3.0 * kPi * r * r * r));
}

TEST_CASE("phi_local of an FCC lattice is 0.7405 within 1% at R = 4 and 8 D50", "[analysis][fields]") {
  // touching spheres of diameter kD: cubic cell a = sqrt(2) d, 4 spheres per cell
  const double a = std::sqrt(2.0) * kD;
  const int n = 18;
  ParticleState p;
  int64_t id = 0;
  const double basis[4][3] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& b : basis)
          p.add(id++, (i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a, 0.5 * kD, kRho, 0);
  const double phiFcc = kPi / (3.0 * std::sqrt(2.0));
  const double L = n * a;
  std::mt19937_64 rng(7);
  for (double R : {4.0 * kD, 8.0 * kD}) {
    // random points at least R + r inside the block
    const double m = R + kD;
    std::uniform_real_distribution<double> u(m, L - m);
    std::vector<Vec3> pts;
    for (int i = 0; i < 40; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
    Aabb box;
    box.lo = Vec3::Constant(m);
    box.hi = Vec3::Constant(L - m);
    const FieldSampler s(p, box, params(CgKernel::Gaussian, kD, R));
    double worst = 0.0;
    for (const PointFields& f : s.evaluate(pts)) worst = std::max(worst, std::abs(f.phiLocal / phiFcc - 1.0));
    INFO("R = " << R / kD << " d: worst relative deviation " << worst);
    CHECK(worst < 0.01);
  }
}

TEST_CASE("phi_local of a random periodic packing agrees with its bulk phi within 2%",
          "[analysis][fields]") {
  // a random dense packing without a simulation: random centres in a periodic box, then
  // overlaps pushed apart (Jacobi sweeps) until the largest is under 0.2% of d
  const int N = 3000;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> rad(N);
  double vol = 0.0;
  for (double& r : rad) {
    r = 0.5 * kD * (0.9 + 0.2 * U(rng));
    vol += 4.0 / 3.0 * kPi * r * r * r;
  }
  const double phiBulk = 0.55;
  const double L = std::cbrt(vol / phiBulk);
  std::vector<Vec3> x(N);
  for (Vec3& q : x) q = L * Vec3(U(rng), U(rng), U(rng));
  const int nc = int(L / (1.1 * kD));
  const double cs = L / nc;
  double worst = 1.0;
  int sweeps = 0;
  std::vector<Vec3> dx(N);
  std::vector<std::vector<int>> cells(std::size_t(nc) * nc * nc);
  for (; sweeps < 2000 && worst > 2e-3 * kD; ++sweeps) {
    for (auto& c : cells) c.clear();
    auto cellOf = [&](const Vec3& q, int a) { return std::clamp(int(q[a] / cs), 0, nc - 1); };
    for (int i = 0; i < N; ++i)
      cells[(std::size_t(cellOf(x[i], 2)) * nc + cellOf(x[i], 1)) * nc + cellOf(x[i], 0)].push_back(i);
    std::fill(dx.begin(), dx.end(), Vec3::Zero());
    worst = 0.0;
    for (int i = 0; i < N; ++i) {
      const int c0 = cellOf(x[i], 0), c1 = cellOf(x[i], 1), c2 = cellOf(x[i], 2);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dxx = -1; dxx <= 1; ++dxx) {
            const int cx = (c0 + dxx + nc) % nc, cy = (c1 + dy + nc) % nc, cz = (c2 + dz + nc) % nc;
            for (int j : cells[(std::size_t(cz) * nc + cy) * nc + cx]) {
              if (j == i) continue;
              Vec3 d = x[i] - x[j];
              for (int a = 0; a < 3; ++a) d[a] -= L * std::round(d[a] / L);  // minimum image
              const double dist = d.norm(), ov = rad[i] + rad[j] - dist;
              if (ov <= 0.0) continue;
              worst = std::max(worst, ov);
              dx[i] += 0.3 * ov * d / dist;
            }
          }
    }
    for (int i = 0; i < N; ++i)
      for (int a = 0; a < 3; ++a) x[i][a] = std::fmod(x[i][a] + dx[i][a] + L, L);
  }
  INFO("relaxation: " << sweeps << " sweeps, largest overlap " << worst / kD << " d");
  REQUIRE(worst <= 2e-3 * kD);
  // the periodic images within reach of the box, so every point sees a homogeneous bed
  const double R = 4.0 * kD, reach = R + 0.55 * kD;
  ParticleState p;
  int64_t id = 0;
  for (int i = 0; i < N; ++i)
    for (int sz = -1; sz <= 1; ++sz)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sx = -1; sx <= 1; ++sx) {
          const Vec3 q = x[i] + L * Vec3(sx, sy, sz);
          if ((q.array() > -reach).all() && (q.array() < L + reach).all())
            p.add(id++, q.x(), q.y(), q.z(), rad[i], kRho, 0);
        }
  std::vector<Vec3> pts;
  const int g = 6;
  for (int k = 0; k < g; ++k)
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) pts.push_back(L * Vec3((i + 0.37) / g, (j + 0.61) / g, (k + 0.23) / g));
  Aabb box;
  box.lo = Vec3::Zero();
  box.hi = Vec3::Constant(L);
  const FieldSampler s(p, box, params(CgKernel::Gaussian, kD, R));
  double sum = 0.0, sum2 = 0.0;
  for (const PointFields& f : s.evaluate(pts)) {
    sum += f.phiLocal;
    sum2 += f.phiLocal * f.phiLocal;
  }
  const double mean = sum / pts.size();
  const double rms = std::sqrt(std::max(0.0, sum2 / pts.size() - mean * mean));
  INFO("bulk phi " << phiBulk << ", mean phi_local " << mean << ", rms " << rms << " over "
                   << pts.size() << " points");
  CHECK(std::abs(mean / phiBulk - 1.0) < 0.02);
  CHECK(rms / phiBulk < 0.04);  // R = 4 d holds about 280 particles: 2.5% here
}

namespace {

// A lattice of separated spheres (no contacts) translating at V in a World with no gravity.
std::shared_ptr<Model> driftModel(double L) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", kRho});
  m->materials.setPair(g, g, scenes::pairParams(1e3, 250, 0.9));
  m->effects.gravity = false;
  m->gravity = Vec3::Zero();
  m->container.lo = Vec3::Zero();
  m->container.hi = Vec3::Constant(L);
  m->timeStep.dt = 1e-5;
  REQUIRE(m->validate().ok());
  return m;
}

void fillDrift(World& w, int n, double a, const Vec3& V) {
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        w.addParticle(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), 0.5 * kD, 0, V);
}

FieldSpec driftSpec(double V) {
  FieldSpec f;
  f.rate = 1.0 / (10 * 1e-5);  // every 10 steps
  f.sectionEvery = 2;
  f.spacing = 1.0;
  f.width = 1.0;
  f.speed = V;
  f.windowFrom = 0.0;
  f.windowTo = 1.0;
  return f;
}

std::string slurp(const std::string& path) {
  auto t = io::readFile(path);
  return t ? *t : std::string();
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("the field probe samples at its rate, writes its files and resumes identically",
          "[analysis][fields]") {
  const int n = 12;
  const double a = 1.2 * kD, L = n * a, V = 0.05;
  const std::string dir = std::string(DEM_BINARY_DIR) + "/test_out/fields_probe";
  fs::remove_all(dir);
  auto m = driftModel(L);

  // a drifting lattice with a probe writing into `out`
  auto probedDrift = [&](World& w, const std::string& out) {
    fillDrift(w, n, a, Vec3(V, 0, 0));
    REQUIRE(w.resolveTimeStep().ok());
    auto probe = makeFieldProbe(driftSpec(V), out);
    REQUIRE(probe.ok());
    FieldProbe* f = probe->get();
    w.addEffect(std::move(*probe));
    return f;
  };
  // run A: 50 steps straight through, a checkpoint at step 30
  World w(m);
  FieldProbe* fp = probedDrift(w, dir + "/a");
  REQUIRE(w.step(30).ok());
  REQUIRE(w.saveCheckpoint(dir + "/a.ckpt").ok());
  REQUIRE(w.step(20).ok());
  REQUIRE(fp->finish().ok());
  // run B's folder: run A's files as they were at the end (so centreline.csv is longer than
  // at the checkpoint and must be cut back), less a frame and the band records it must redo
  fs::copy(dir + "/a", dir + "/b", fs::copy_options::recursive);
  fs::remove(dir + "/b/xz_0002.csv");
  fs::remove(dir + "/b/bands.csv");
  // samples at steps 1, 11, 21, 31, 41 (the first is the reference); frames at 0, 2, 4
  CHECK(fp->samples() == 5);
  CHECK(fp->frames() == 3);
  CHECK(fp->stepsPerSample() == 10);
  CHECK(fp->d50() == Approx(kD));
  const int nx = int(std::lround(L / kD));
  const std::string ca = slurp(dir + "/a/centreline.csv");
  CHECK(lines(ca) == 1 + 5 * nx);
  for (const char* f : {"fields.json", "frames.csv", "xz_0000.vti", "xy_0002.csv", "sections_xz.pvd",
                        "bands.csv", "window_profile.csv", "shear_band.json"})
    CHECK(fs::exists(dir + "/a/" + f));
  const std::string vti = slurp(dir + "/a/xz_0001.vti");
  CHECK(vti.find("<ImageData WholeExtent=\"0 " + std::to_string(nx - 1) + " 0 0 0 ") != std::string::npos);
  CHECK(vti.find("Name=\"delta_phi\"") != std::string::npos);
  // a uniformly drifting lattice: |v|/V = 1 inside, gamma_dot = 0, Delta_phi about 0
  const PlateFrameAverage& avg = fp->windowAverage();
  int checked = 0;
  for (std::size_t b = 0; b < avg.bins(); ++b) {
    if (avg.count(b, FieldProbe::kSpeed) == 0) continue;
    CHECK(avg.mean(b, FieldProbe::kSpeed) == Approx(1.0).epsilon(1e-12));
    CHECK(avg.mean(b, FieldProbe::kGammaDot) < 1e-9);
    ++checked;
  }
  CHECK(checked > nx / 2);

  // run B: from the checkpoint, a fresh probe in the copied folder, to the same step
  Result<World> wb = World::loadCheckpoint(m, dir + "/a.ckpt", [&](World& x) {
    auto pb = makeFieldProbe(driftSpec(V), dir + "/b");
    REQUIRE(pb.ok());
    x.addEffect(std::move(*pb));
  });
  REQUIRE(wb.ok());
  FieldProbe* fb = wb->findEffect<FieldProbe>();
  REQUIRE(fb != nullptr);
  REQUIRE(wb->step(20).ok());
  REQUIRE(fb->finish().ok());
  CHECK(fb->samples() == 5);
  CHECK(slurp(dir + "/b/centreline.csv") == ca);
  CHECK(slurp(dir + "/b/xz_0002.csv") == slurp(dir + "/a/xz_0002.csv"));
  CHECK(slurp(dir + "/b/bands.csv") == slurp(dir + "/a/bands.csv"));

  // run C: one step a call, which never begins a step inside the one before: the probe saw the
  // particles in step at its samples in run A too (FieldProbe::touchesParticlesAt)
  CHECK(w.stepCounts().fused == 50 - 2 - 5);  // all but the calls' last steps and samples
  World wc(m);
  FieldProbe* fc = probedDrift(wc, dir + "/c");
  for (int k = 0; k < 50; ++k) REQUIRE(wc.step(1).ok());
  REQUIRE(fc->finish().ok());
  CHECK(wc.stepCounts().fused == 0);
  CHECK(slurp(dir + "/c/centreline.csv") == ca);
  CHECK(slurp(dir + "/c/xz_0002.csv") == slurp(dir + "/a/xz_0002.csv"));
}

TEST_CASE("the probe follows a moving plate: X, the plate frame, mid depth, the plate mask",
          "[analysis][fields]") {
  // a 5 x 4 x 6 mm plate moving at V along x beside a lattice it never touches
  const int n = 12;
  const double a = 1.2 * kD, L = n * a, V = 0.1;
  auto m = scenes::toolModel(false, false, false, 1e3);
  m->container.lo = Vec3(-6e-3, 0, 0);
  m->container.hi = Vec3::Constant(L);
  m->timeStep.dt = 1e-5;
  World w(m);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) w.addParticle(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), 0.5 * kD, 0);
  ToolSpec ts = scenes::toolSpecFrom(scenes::boxMesh(Vec3(0, -2e-3, 0), Vec3(1e-3, 2e-3, 6e-3)));
  ts.name = "plate";
  ts.position = Vec3(-5e-3, 0.5 * L, 5e-3);
  ts.motion.kind = ToolMotionSpec::Kind::Ramp;
  ts.motion.velocity = Vec3(V, 0, 0);
  REQUIRE(addTool(w, ts).ok());
  REQUIRE(w.resolveTimeStep().ok());
  const std::string dir = std::string(DEM_BINARY_DIR) + "/test_out/fields_plate";
  fs::remove_all(dir);
  FieldSpec f = driftSpec(V);
  f.tool = "plate";
  f.startTime = 10e-5;  // the reference at the 10th step
  auto probe = makeFieldProbe(f, dir);
  REQUIRE(probe.ok());
  FieldProbe* fp = probe->get();
  w.addEffect(std::move(*probe));
  REQUIRE(w.step(40).ok());
  REQUIRE(fp->finish().ok());
  REQUIRE(fp->samples() == 4);  // steps 10, 20, 30, 40
  for (const BandSample& b : fp->bands()) CHECK(b.X == Approx(V * b.t).epsilon(1e-9));
  CHECK(fp->bands().front().t == Approx(10e-5).epsilon(1e-9));
  // the line: y at the plate centre, z half way between the tip and the measured surface
  const std::string meta = slurp(dir + "/fields.json");
  CHECK(io::jsonNumber(meta, "line_y_m") == Approx(0.5 * L));
  CHECK(io::jsonNumber(meta, "plate_tip_z_m") == Approx(5e-3));
  CHECK(io::jsonNumber(meta, "surface_m") == Approx(L - 0.1 * kD).epsilon(1e-9));
  CHECK(io::jsonNumber(meta, "line_z_m") == Approx(0.5 * (5e-3 + L - 0.1 * kD)).epsilon(1e-9));
  // xi = x - (the plate's leading face now)
  std::FILE* c = std::fopen((dir + "/centreline.csv").c_str(), "r");
  REQUIRE(c);
  char line[512];
  REQUIRE(std::fgets(line, sizeof line, c));
  int rows = 0;
  double t, X, x, xi;
  while (std::fgets(line, sizeof line, c) && std::sscanf(line, "%lf,%lf,%lf,%lf", &t, &X, &x, &xi) == 4) {
    CHECK(x - xi == Approx(-4e-3 + V * t).epsilon(1e-6));
    ++rows;
  }
  std::fclose(c);
  CHECK(rows == 4 * int(std::lround((L + 6e-3) / kD)));
  // the section marks the points inside the plate, and only those
  const std::string sec = slurp(dir + "/xz_0000.csv");
  std::size_t at = sec.find('\n') + 1;
  int inside = 0;
  while (at < sec.size()) {
    const std::size_t end = sec.find('\n', at);
    const std::string row = sec.substr(at, end - at);
    double px = 0, pz = 0;
    std::sscanf(row.c_str(), "%lf,%lf", &px, &pz);
    const bool in = row.back() == '1';
    const double front = -4e-3 + V * 10e-5;
    CHECK(in == (px > front - 1e-3 && px < front && pz > 5e-3 && pz < 11e-3));
    inside += in;
    at = end + 1;
  }
  CHECK(inside == 6);  // 1 x 6 points of the 1 mm grid
}

TEST_CASE("a bad field spec is an error naming the field", "[analysis][fields]") {
  FieldSpec f;
  f.rate = 0.0;
  auto p = makeFieldProbe(f, std::string(DEM_BINARY_DIR) + "/test_out/fields_bad");
  REQUIRE_FALSE(p.ok());
  CHECK(p.error().message.find("rate") != std::string::npos);
  f = FieldSpec{};
  f.width = -1;
  CHECK(validateFieldSpec(f).error().message.find("width") != std::string::npos);
}
