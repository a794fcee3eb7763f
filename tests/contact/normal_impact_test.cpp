// Normal impact (Chung & Ooi 2011, test 3): a binary head-on impact of unequal spheres and a
// sphere-wall impact rebound with the configured restitution e, and last as long and push as
// hard as the damped linear oscillator of Eqs. (2) and (9) with the damping mass the engine
// uses (reduced mass for a pair, m_i for a wall).
//
// The integrator evaluates the dashpot with the half-step velocity, so the restitution error
// is first order in dt/t_c (e = 0.6: 0.5977 at t_c/100, 0.5998 at t_c/1000). The tests run at
// dt = t_c/2000, where every e in {0.3, 0.6, 0.9, 1} is within 1e-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/world.hpp"
#include "scenes/materials.hpp"
#include "world/state_bytes.hpp"

using namespace dem;
using dem::scenes::pairParams;
using dem::test::slotOf;

namespace {

constexpr double kStepsPerContact = 2000.0;

// The damped linear oscillator m x'' + eta x' + k x = 0, x(0) = 0, x'(0) = v0 (x: overlap).
struct Oscillator {
  double k, m, e, v0;
  double zeta() const {
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);  // Eq. (9) / 2
  }
  double omega0() const { return std::sqrt(k / m); }
  double contactTime() const {
    const double l = std::log(e);
    return std::sqrt(std::numbers::pi * std::numbers::pi + l * l) / omega0();
  }
  // largest repulsive force k x + eta x' over the contact, by dense sampling of the analytic
  // solution x = v0/wd exp(-beta t) sin(wd t)
  double peakForce() const {
    const double w0 = omega0(), z = zeta(), beta = z * w0, wd = w0 * std::sqrt(1 - z * z);
    const double eta = 2.0 * z * std::sqrt(k * m);
    double best = 0.0;
    const int n = 200000;
    for (int s = 0; s <= n; ++s) {
      const double t = contactTime() * s / n;
      const double ex = std::exp(-beta * t);
      const double x = v0 / wd * ex * std::sin(wd * t);
      const double xd = v0 * ex * (std::cos(wd * t) - beta / wd * std::sin(wd * t));
      best = std::max(best, k * x + eta * xd);
    }
    return best;
  }
};

struct ImpactResult {
  double restitution, duration, peakForce;
};

// Steps until the contact has opened; duration from the first to the last step with overlap.
template <class Overlap, class Force, class Rel>
ImpactResult runImpact(World& w, double vIn, Overlap overlap, Force force, Rel relSpeed) {
  int64_t first = -1, last = -1;
  double peak = 0.0;
  for (int64_t s = 0; s < int64_t(20 * kStepsPerContact); ++s) {
    REQUIRE(w.step().ok());
    if (overlap() > 0.0) {
      if (first < 0) first = s;
      last = s;
      peak = std::max(peak, force());
    } else if (first >= 0) {
      break;
    }
  }
  REQUIRE(first >= 0);
  return {relSpeed() / vIn, double(last - first + 1) * w.dt(), peak};
}

}  // namespace

TEST_CASE("binary normal impact: restitution, duration and peak force of the damped "
          "oscillator with the reduced mass", "[contact][normal]") {
  const double e = GENERATE(0.3, 0.6, 0.9, 1.0);
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const double kn = 1e5;
  m->materials.setPair(g, g, pairParams(kn, 0.25 * kn, e));
  World w(m);
  const double r1 = 0.4e-3, r2 = 0.7e-3, v0 = 0.2;
  // a gap of 1% of r1, closed in a few hundred steps
  const double gap = 0.01 * r1;
  w.addParticle(Vec3(0, 0, 0), r1, g, Vec3(v0, 0, 0));
  w.addParticle(Vec3(r1 + r2 + gap, 0, 0), r2, g, Vec3(-v0, 0, 0));
  const double m1 = 4.0 / 3.0 * std::numbers::pi * std::pow(r1, 3) * 2610;
  const double m2 = 4.0 / 3.0 * std::numbers::pi * std::pow(r2, 3) * 2610;
  const Oscillator osc{kn, m1 * m2 / (m1 + m2), e, 2 * v0};
  REQUIRE(w.setTimeStep(osc.contactTime() / kStepsPerContact).ok());
  // the engine's own contact time is the same formula (with the smallest particles twice)
  const auto& p = w.particles();
  auto a = [&] { return slotOf(p, 0); };
  auto b = [&] { return slotOf(p, 1); };
  const ImpactResult res = runImpact(
      w, 2 * v0, [&] { return r1 + r2 - (p.x[b()] - p.x[a()]); },
      [&] { return std::fabs(p.fx[a()]); }, [&] { return p.vx[b()] - p.vx[a()]; });
  std::printf("binary  e=%.1f: e_out/e_in=%.6f (err %.1e)  t_c=%.4e/%.4e  F=%.5f/%.5f N\n", e,
              res.restitution, res.restitution - e, res.duration, osc.contactTime(),
              res.peakForce, osc.peakForce());
  CHECK(res.restitution == Approx(e).margin(1e-3));
  CHECK(res.duration == Approx(osc.contactTime()).epsilon(0.01));
  CHECK(res.peakForce == Approx(osc.peakForce()).epsilon(0.01));
  // momentum is conserved exactly by the pair forces (equal and opposite)
  CHECK(m1 * p.vx[a()] + m2 * p.vx[b()] == Approx(m1 * v0 - m2 * v0).margin(1e-12));
}

TEST_CASE("sphere-wall normal impact: restitution, duration and peak force with damping "
          "mass m_i", "[contact][normal][wall]") {
  const double e = GENERATE(0.3, 0.6, 0.9, 1.0);
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int s = m->materials.add({"steel", 0.0});
  const double kn = 2e5;
  m->materials.setPair(g, g, pairParams(kn, 0.25 * kn, e));
  m->materials.setPair(g, s, pairParams(kn, 0.25 * kn, e));
  m->effects.walls = true;
  Wall floor;
  floor.name = "floor";
  floor.material = s;
  m->walls.push_back(floor);
  World w(m);
  const double r = 0.5e-3, v0 = 0.3;
  w.addParticle(Vec3(0, 0, 1.01 * r), r, g, Vec3(0, 0, -v0));
  const double mass = 4.0 / 3.0 * std::numbers::pi * std::pow(r, 3) * 2610;
  const Oscillator osc{kn, mass, e, v0};
  REQUIRE(w.setTimeStep(osc.contactTime() / kStepsPerContact).ok());
  const auto& p = w.particles();
  const ImpactResult res = runImpact(
      w, v0, [&] { return r - p.z[0]; }, [&] { return std::fabs(p.fz[0]); },
      [&] { return p.vz[0]; });
  std::printf("wall    e=%.1f: e_out/e_in=%.6f (err %.1e)  t_c=%.4e/%.4e  F=%.5f/%.5f N\n", e,
              res.restitution, res.restitution - e, res.duration, osc.contactTime(),
              res.peakForce, osc.peakForce());
  CHECK(res.restitution == Approx(e).margin(1e-3));
  CHECK(res.duration == Approx(osc.contactTime()).epsilon(0.01));
  CHECK(res.peakForce == Approx(osc.peakForce()).epsilon(0.01));
}

TEST_CASE("restitution error is first order in dt/t_c (half-step dashpot velocity)",
          "[contact][normal]") {
  // documents the trade-off: the error shrinks at least tenfold from t_c/100 to t_c/1000
  // (measured 3.8e-3 and 2.3e-4; from t_c/1000 to t_c/2000 it halves: first order)
  auto run = [](double stepsPerContact) {
    auto m = std::make_shared<Model>();
    const int g = m->materials.add({"glass", 2610});
    m->materials.setPair(g, g, pairParams(1e5, 2.5e4, 0.6));
    World w(m);
    const double r = 0.4e-3, v0 = 0.1;
    w.addParticle(Vec3(-1.001 * r, 0, 0), r, g, Vec3(v0, 0, 0));
    w.addParticle(Vec3(1.001 * r, 0, 0), r, g, Vec3(-v0, 0, 0));
    const double mEff = 0.5 * 4.0 / 3.0 * std::numbers::pi * std::pow(r, 3) * 2610;
    const Oscillator osc{1e5, mEff, 0.6, 2 * v0};
    REQUIRE(w.setTimeStep(osc.contactTime() / stepsPerContact).ok());
    REQUIRE(w.step(int64_t(3 * stepsPerContact)).ok());
    const auto& p = w.particles();
    return (p.vx[slotOf(p, 1)] - p.vx[slotOf(p, 0)]) / (2 * v0);
  };
  const double err100 = std::fabs(run(100) - 0.6), err1000 = std::fabs(run(1000) - 0.6);
  std::printf("e=0.6 restitution error: %.2e at t_c/100, %.2e at t_c/1000\n", err100, err1000);
  CHECK(err100 < 5e-3);
  CHECK(err1000 < 5e-4);
  CHECK(err100 / err1000 > 8.0);
  CHECK(err100 / err1000 < 30.0);
}
