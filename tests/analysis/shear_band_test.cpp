// Shear-band detection (engine/analysis/shear_band.*): planted profiles with known peak,
// width and flow extent, and planted velocity fields (a jump and an erf band) through the
// whole coarse-graining pipeline, where the expected width follows from the kernel.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "analysis/fields.hpp"
#include "analysis/shear_band.hpp"

using namespace dem;

namespace {

constexpr double kD = 1e-3;  // m

// The 1-D marginal of the 3-D kernel, M1(x) = 2 pi int_|x|^rc W(r) r dr: the gamma_dot
// profile (times 2/V) that coarse graining makes of a velocity jump V.
double marginal(CgKernel k, double w, double x) {
  const double rc = cgKernelCutoff(k, w), a = std::abs(x);
  if (a >= rc) return 0.0;
  const int n = 4000;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = a + (i + 0.5) * (rc - a) / n;
    s += cgKernel(k, w, r) * r * (rc - a) / n;
  }
  return 2.0 * std::numbers::pi * s;
}

// xi where M1 falls to half its peak (bisection)
double marginalHalfWidth(CgKernel k, double w) {
  const double half = 0.5 * marginal(k, w, 0.0);
  double lo = 0.0, hi = cgKernelCutoff(k, w);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (marginal(k, w, m) > half ? lo : hi) = m;
  }
  return lo;
}

// A cubic lattice of touching spheres, nx x n x n, with velocity u_z = f(x).
template <class F>
ParticleState lattice(int nx, int n, F f) {
  ParticleState p;
  int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * kD;
        const std::size_t s = p.add(id++, x, (j + 0.5) * kD, (k + 0.5) * kD, 0.5 * kD, 2610.0, 0);
        p.vz[s] = f(x);
      }
  return p;
}

// gamma_dot, phi_local and |u| along x on the lattice's centre line
struct Line {
  std::vector<double> x, g, phi, speed;
};
Line centreLine(const ParticleState& p, double x0, double x1, double y, double z, double h,
                const CgParams& prm) {
  SectionSpec s;
  s.plane = SectionSpec::Plane::XZ;
  s.level = y;
  s.lo[0] = x0; s.hi[0] = x1;
  s.lo[1] = s.hi[1] = z;
  s.spacing = h;
  const SectionFields f = computeSection(p, s, prm);
  Line l;
  for (int i = 0; i < f.n[0]; ++i) {
    l.x.push_back(s.point(i, 0).x());
    l.g.push_back(f.gammaDot[i]);
    l.phi.push_back(f.phiLocal[i]);
    l.speed.push_back(std::abs(f.uz[i]));
  }
  return l;
}

}  // namespace

TEST_CASE("a planted Gaussian gamma_dot profile: peak, FWHM, phi in the band, flow extent",
          "[analysis][shear_band]") {
  const double xb = 54.3e-3, s = 4.25e-3, base = 0.2, A = 5.0;
  std::vector<double> xi, g, phi, speed;
  for (int i = 0; i <= 120; ++i) {
    const double x = i * 1e-3;
    xi.push_back(x);
    g.push_back(base + A * std::exp(-0.5 * (x - xb) * (x - xb) / (s * s)));
    // phi_local 0.585 in the band, 0.62 elsewhere; speed 1 to 68 mm, 0 from 78 mm
    phi.push_back(std::abs(x - xb) < 6e-3 ? 0.585 : 0.62);
    speed.push_back(x < 68e-3 ? 1.0 : x > 78e-3 ? 0.0 : (78e-3 - x) / 10e-3);
  }
  BandSearch bs;
  bs.from = 2e-3;
  bs.d50 = 0.8e-3;
  const ShearBand b = detectShearBand(xi, g, phi, speed, bs);
  REQUIRE(b.found);
  CHECK(b.position == Approx(xb).margin(0.05e-3));
  CHECK(b.peak == Approx(base + A).epsilon(0.01));
  CHECK(b.baseline == Approx(base).epsilon(0.01));
  const double fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * s;  // 10.01 mm
  CHECK(b.fwhm == Approx(fwhm).epsilon(0.01));
  CHECK(b.fwhmD50 == Approx(fwhm / 0.8e-3).epsilon(0.01));
  CHECK(0.5 * (b.left + b.right) == Approx(xb).margin(0.05e-3));
  CHECK(b.phiBand == Approx(0.585).margin(1e-12));
  CHECK(b.flowExtent == Approx(77e-3).margin(1e-9));  // |v|/V = 0.1 at 78 - 1 mm
}

TEST_CASE("a profile that only falls away from the plate has no band", "[analysis][shear_band]") {
  std::vector<double> xi, g;
  for (int i = 0; i <= 100; ++i) {
    xi.push_back(i * 1e-3);
    g.push_back(std::exp(-xi.back() / 20e-3));
  }
  BandSearch bs;
  bs.from = 2e-3;
  const ShearBand b = detectShearBand(xi, g, {}, {}, bs);
  CHECK_FALSE(b.found);
  CHECK(b.position == Approx(2e-3));
  CHECK(std::isnan(b.flowExtent));
  // and NaN (no material) ends a half-maximum walk: the band is not closed
  std::vector<double> h(xi.size(), std::nan(""));
  for (int i = 40; i <= 60; ++i) h[i] = (60 - i) / 20.0;  // highest next to the NaN
  CHECK_FALSE(detectShearBand(xi, h, {}, {}, bs).found);
}

TEST_CASE("band statistics over a window and plate-frame averages", "[analysis][shear_band]") {
  std::vector<BandSample> s;
  for (int k = 0; k < 10; ++k) {
    BandSample b;
    b.X = k * 0.01;
    b.band.found = k % 2 == 0;
    b.band.position = 0.05 + (k % 4 == 0 ? 0.001 : -0.001);
    b.band.fwhm = 0.01;
    b.band.phiBand = 0.58;
    b.band.flowExtent = 0.07;
    s.push_back(b);
  }
  const BandStats st = summarizeBands(s, 0.015, 0.085);  // X = 0.02 .. 0.08
  CHECK(st.samples == 7);
  CHECK(st.found == 4);  // k = 2, 4, 6, 8
  CHECK(st.position == Approx(0.05));
  CHECK(st.positionStd == Approx(0.001));
  CHECK(st.fwhm == Approx(0.01));
  CHECK(st.phiBand == Approx(0.58));
  CHECK(st.flowExtent == Approx(0.07));

  PlateFrameAverage avg(1e-3, -0.01, 0.01, 1);
  const std::vector<double> xa = {-2e-3, 0.0, 2e-3}, va = {1.0, 2.0, 3.0};
  const std::vector<double> xb = {0.0, 2e-3, 4e-3}, vb = {4.0, std::nan(""), 6.0};
  avg.add(xa, {&va});
  avg.add(xb, {&vb});
  CHECK(avg.profiles() == 2);
  auto bin = [&](double x) { return std::size_t(std::lround(x / 1e-3) + 10); };
  CHECK(avg.xi(bin(2e-3)) == Approx(2e-3));
  CHECK(avg.mean(bin(0.0), 0) == Approx(3.0));
  CHECK(avg.mean(bin(2e-3), 0) == Approx(3.0));  // the NaN is skipped
  CHECK(avg.count(bin(2e-3), 0) == 1);
  CHECK(std::isnan(avg.mean(bin(1e-3), 0)));
}

TEST_CASE("a planted velocity jump is found at the jump, as wide as the kernel makes it",
          "[analysis][shear_band]") {
  // u_z = V for x < xb, 0 beyond: coarse graining turns the jump into gamma_dot =
  // (V/2) M1(x - xb), M1 the kernel's 1-D marginal (FWHM 2.179 w for the Gaussian)
  const double V = 0.1, xb = 30.0 * kD;
  const ParticleState p = lattice(60, 14, [&](double x) { return x < xb ? V : 0.0; });
  for (CgKernel k : {CgKernel::Gaussian, CgKernel::Lucy}) {
    const double w = k == CgKernel::Gaussian ? 1.5 * kD : 5.0 * kD;
    CgParams prm;
    prm.kernel = k;
    prm.width = w;
    prm.phiRadius = 4.0 * kD;
    Line l = centreLine(p, 10 * kD, 50 * kD, 7 * kD, 7 * kD, 0.25 * kD, prm);
    for (double& v : l.speed) v /= V;
    BandSearch bs;
    bs.d50 = kD;
    const ShearBand b = detectShearBand(l.x, l.g, l.phi, l.speed, bs);
    const double fwhm = 2.0 * marginalHalfWidth(k, w);
    INFO("kernel " << int(k) << ": band at " << b.position / kD << " d, FWHM " << b.fwhm / kD
                   << " d, expected " << fwhm / kD << " d");
    REQUIRE(b.found);
    CHECK(b.position == Approx(xb).margin(0.05 * kD));
    CHECK(b.fwhm == Approx(fwhm).epsilon(0.02));
    CHECK(b.peak == Approx(0.5 * V * marginal(k, w, 0.0)).epsilon(0.02));
    CHECK(b.phiBand == Approx(std::numbers::pi / 6.0).epsilon(0.02));  // the cubic lattice
    // the flow region is the moving half: |u|/V falls through 0.1 just before the jump's
    // far side (xi measured from the line's start here, not from a plate)
    CHECK(b.flowExtent > xb);
    CHECK(b.flowExtent < xb + cgKernelCutoff(k, w));
  }
  // the C1-cut Gaussian's marginal: FWHM 2.179 w; Lucy's: 0.738 c
  CHECK(2.0 * marginalHalfWidth(CgKernel::Gaussian, 1.0) == Approx(2.1786).epsilon(1e-3));
  CHECK(2.0 * marginalHalfWidth(CgKernel::Lucy, 1.0) == Approx(0.7385).epsilon(1e-3));
}

TEST_CASE("a planted band of width 4 d has the FWHM of the band and kernel combined",
          "[analysis][shear_band]") {
  // u_z = (V/2) erfc((x - xb) / (sqrt(2) s)): gamma_dot is a Gaussian of std s; the kernel
  // widens it to std sqrt(s^2 + sigma_M^2), sigma_M = 0.868 w the marginal's std
  const double V = 0.1, xb = 40.3 * kD, s = 4.0 * kD, w = 1.0 * kD;
  const ParticleState p = lattice(80, 12, [&](double x) {
    return 0.5 * V * std::erfc((x - xb) / (std::sqrt(2.0) * s));
  });
  CgParams prm;
  prm.width = w;
  const Line l = centreLine(p, 15 * kD, 65 * kD, 6 * kD, 6 * kD, 0.5 * kD, prm);
  BandSearch bs;
  bs.from = 16 * kD;
  bs.d50 = kD;
  const ShearBand b = detectShearBand(l.x, l.g, l.phi, l.speed, bs);
  REQUIRE(b.found);
  const double sm = 0.8677 * w;
  const double fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * std::sqrt(s * s + sm * sm);
  INFO("band at " << b.position / kD << " d, FWHM " << b.fwhmD50 << " D50, expected "
                  << fwhm / kD << " (the band alone " << 2.3548 * s / kD << ")");
  CHECK(b.position == Approx(xb).margin(0.1 * kD));
  CHECK(b.fwhm == Approx(fwhm).epsilon(0.02));
  CHECK(b.fwhmD50 == Approx(fwhm / kD).epsilon(0.02));
  CHECK(b.peak == Approx(0.5 * V / (std::sqrt(2.0 * std::numbers::pi) * std::sqrt(s * s + sm * sm)))
                      .epsilon(0.03));
}
