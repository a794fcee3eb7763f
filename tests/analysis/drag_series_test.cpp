// The plate-drag measurements on synthetic series with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/drag_series.hpp"

using namespace dem;

TEST_CASE("200 Hz averaging returns the impulse-mean force of each window", "[analysis]") {
  DragAverager avg(200.0);
  const double dt = 1e-5;
  // F = 2 + sin(2 pi 50 t): each 5 ms window's mean must match the analytic window mean
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * dt;
    avg.add(t, dt, 0.1 * t, 2.0 + std::sin(2 * M_PI * 50 * t), 0, 0);
  }
  REQUIRE(avg.samples().size() == 4);
  for (std::size_t i = 0; i < avg.samples().size(); ++i) {
    const DragSample& s = avg.samples()[i];
    const double a = 0.005 * i, b = a + 0.005;
    const double exact = 2.0 + (std::cos(2 * M_PI * 50 * a) - std::cos(2 * M_PI * 50 * b)) /
                                   (2 * M_PI * 50 * 0.005);
    CHECK(s.fx == Approx(exact).margin(2e-3));  // midpoint-rule error only
    CHECK(s.X == Approx(0.1 * s.t).margin(1e-9));
  }
}

TEST_CASE("steady mean, sigma and the initial-yield peak of a planted series", "[analysis]") {
  std::vector<DragSample> s;
  // rises to a peak of 3 N at X = 4 mm, falls to 2 N at 10 mm, then oscillates +-0.5 N
  for (int k = 0; k <= 4000; ++k) {
    DragSample d;
    d.X = k * 1e-4;
    if (d.X <= 0.004)
      d.fx = 3.0 * d.X / 0.004;
    else if (d.X <= 0.010)
      d.fx = 3.0 - (d.X - 0.004) / 0.006;
    else
      d.fx = 2.0 + 0.5 * std::sin(2 * M_PI * d.X / 0.01);
    s.push_back(d);
  }
  const DragSummary r = summarizeDrag(s, 0.26 - 1e-9, 0.36 + 1e-9, 0.010);
  CHECK(r.meanDrag == Approx(2.0).margin(1e-3));
  CHECK(r.sigmaDrag == Approx(0.5 / std::sqrt(2.0)).epsilon(0.01));  // rms of a sine
  CHECK(r.fmax == Approx(3.0));
  CHECK(r.f10 == Approx(2.0).margin(1e-6));
  CHECK(r.fmaxOverF10 == Approx(1.5).epsilon(1e-6));
  CHECK(r.steadySamples == 1001);
}

TEST_CASE("a monotonic rise gives F_max / F_D(10 mm) = 1", "[analysis]") {
  std::vector<DragSample> s;
  for (int k = 0; k <= 300; ++k) s.push_back({0.0, k * 1e-4, 1.0 + k * 0.01, 0, 0});
  const DragSummary r = summarizeDrag(s, 0.02, 0.03, 0.010);
  CHECK(r.fmaxOverF10 == Approx(1.0));
}

TEST_CASE("line fit recovers slope, zero crossing and its uncertainty", "[analysis]") {
  // y = 2 (x - 0.593) with noise of 1e-3: the zero crossing is 0.593
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<double> x, y;
  for (int k = 0; k < 40; ++k) {
    x.push_back(0.58 + 0.06 * k / 39.0);
    y.push_back(2.0 * (x.back() - 0.593) + noise(rng));
  }
  const LineFit f = fitLine(x, y);
  CHECK(f.b == Approx(2.0).epsilon(0.02));
  CHECK(f.zero == Approx(0.593).margin(3 * f.sZero + 1e-6));
  CHECK(f.sZero > 0.0);
  CHECK(f.sZero < 1e-3);  // 40 points with 1e-3 noise over a 0.06 span pin it to ~1e-4
}

TEST_CASE("phi_f from the trough: a falling surface means compaction", "[analysis]") {
  // layer 80 mm deep at 0.60 compacts to 0.62: the surface falls by 80 (1 - 0.60/0.62) mm
  const double dh = -0.080 * (1.0 - 0.60 / 0.62);
  CHECK(volumeFractionAfterDrag(0.60, 0.080, dh) == Approx(0.62).epsilon(1e-12));
  CHECK(volumeFractionAfterDrag(0.60, 0.080, +0.002) < 0.60);
}

TEST_CASE("phi_f counted: material carried out of the section is not mistaken for compaction",
          "[analysis]") {
  // a layer of area A = 0.08 (per unit length) at 0.60 keeps its packing, but a tenth of it
  // is carried away: the surface falls by 0.1 A, the particles lose 0.1 A x 0.60
  const double A = 0.080, phi0 = 0.60;
  const double dA = -0.1 * A, dAp = -0.1 * A * phi0;
  CHECK(volumeFractionAfterDragCounted(phi0, A, dA, dAp) == Approx(0.60).epsilon(1e-12));
  // the balance that assumes the particles stay sees 0.667: compaction that did not happen
  CHECK(volumeFractionAfterDrag(phi0, A, dA) == Approx(0.60 / 0.9).epsilon(1e-12));
  // with no transport the two agree
  const double dh = -A * (1.0 - 0.60 / 0.62);
  CHECK(volumeFractionAfterDragCounted(phi0, A, dh, 0.0) ==
        Approx(volumeFractionAfterDrag(phi0, A, dh)).epsilon(1e-15));
  // carried away while dilating: 5% less particle volume in a bulk that fell by only 2%
  CHECK(volumeFractionAfterDragCounted(phi0, A, -0.02 * A, -0.05 * A * phi0) < phi0);
  // the sign of phi_f - phi_0 does not depend on the assumed swept area
  for (double a : {0.5 * A, A, 2.0 * A})
    CHECK(volumeFractionAfterDragCounted(phi0, a, -0.004, -0.002) > phi0);  // -0.002 > 0.6 * -0.004
}
