// A sphere launched sliding on a floor under gravity (v0, w0 = 0).
//  Phase 1, Coulomb slider Eq. (4): it decelerates at mu g and spins up at 5 mu g / (2 R)
//  until the contact point stops slipping at t = 2 v0 / (7 mu g), v = 5/7 v0; without rolling
//  resistance it then rolls on at constant speed.
//  Phase 2, Iwashita-Oda rolling resistance Eqs. (7)-(8), torque limit R mu_r m g: while
//  sliding the spin-up is 5 (mu - mu_r) g / (2 R); once rolling it decelerates at
//  (5/7) mu_r g to rest.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dem/world.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

constexpr double kR = 1e-3, kRho = 2610, kKn = 1e4, kG = 9.81, kMu = 0.3, kV0 = 0.05;

struct Sample {
  double t, v, slip;  // slip: contact-point velocity v - w R
};

// Runs the sphere for duration seconds and samples every step.
std::vector<Sample> launch(bool rolling, double muR, double duration) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", kRho});
  const int f = m->materials.add({"floor", 0.0});
  m->materials.setPair(g, g, scenes::pairParams(kKn, 0.25 * kKn, 0.5, kMu, muR));
  m->materials.setPair(g, f, scenes::pairParams(kKn, 0.25 * kKn, 0.5, kMu, muR));
  m->effects.walls = m->effects.friction = m->effects.rotation = m->effects.gravity = true;
  m->effects.rolling = rolling;
  m->gravity = Vec3(0, 0, -kG);
  Wall floor;
  floor.material = f;
  m->walls.push_back(floor);
  World w(m);
  const double mass = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kRho;
  // start at the static overlap m g / k_n so the normal force is m g from the first step
  w.addParticle(Vec3(0, 0, kR - mass * kG / kKn), kR, g, Vec3(kV0, 0, 0));
  const double tc = std::numbers::pi / std::sqrt(kKn / mass);
  REQUIRE(w.setTimeStep(tc / 30).ok());
  std::vector<Sample> out;
  const auto& p = w.particles();
  const int64_t n = int64_t(duration / w.dt());
  out.reserve(n);
  for (int64_t s = 0; s < n; ++s) {
    REQUIRE(w.step().ok());
    out.push_back({w.time(), p.vx[0], p.vx[0] - p.wy[0] * kR});
  }
  return out;
}

// least-squares slope of v(t) over samples with t in [t0, t1]
double slope(const std::vector<Sample>& s, double t0, double t1) {
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (const Sample& q : s)
    if (q.t >= t0 && q.t <= t1) {
      n += 1;
      st += q.t;
      sv += q.v;
      stt += q.t * q.t;
      stv += q.t * q.v;
    }
  return (n * stv - st * sv) / (n * stt - st * st);
}

// first time the slip falls below a small fraction of v0
double rollingStart(const std::vector<Sample>& s) {
  for (const Sample& q : s)
    if (q.slip < 1e-3 * kV0) return q.t;
  return -1.0;
}

}  // namespace

TEST_CASE("a sliding sphere decelerates at mu g and rolls at 5/7 v0 from t = 2 v0/(7 mu g)",
          "[contact][friction][rolling]") {
  const double tRoll = 2 * kV0 / (7 * kMu * kG);
  const auto s = launch(false, 0.0, 2.5 * tRoll);
  const double a = slope(s, 0.1 * tRoll, 0.9 * tRoll);
  const double t1 = rollingStart(s);
  REQUIRE(t1 > 0);
  double v1 = 0;
  for (const Sample& q : s)
    if (q.t <= t1) v1 = q.v;
  std::printf("sliding: a=%.5f (analytic %.5f)  t_roll=%.5e (analytic %.5e)  v_roll/v0=%.5f "
              "(5/7=%.5f)  v_end/v0=%.5f\n",
              a, -kMu * kG, t1, tRoll, v1 / kV0, 5.0 / 7, s.back().v / kV0);
  CHECK(a == Approx(-kMu * kG).epsilon(0.01));
  CHECK(t1 == Approx(tRoll).epsilon(0.02));
  CHECK(v1 / kV0 == Approx(5.0 / 7).epsilon(0.005));
  // without rolling resistance it rolls on without slowing
  CHECK(s.back().v / kV0 == Approx(5.0 / 7).epsilon(0.005));
  CHECK(std::fabs(s.back().slip) < 1e-3 * kV0);
}

TEST_CASE("with Iwashita-Oda rolling resistance a rolling sphere decelerates at (5/7) mu_r g "
          "to rest", "[contact][friction][rolling]") {
  const double muR = 0.05;
  // sliding phase: a = -mu g, spin-up 5 (mu - mu_r) g / (2 R)
  const double t1 = kV0 / (kG * (kMu + 2.5 * (kMu - muR)));
  const double v1 = kV0 - kMu * kG * t1;
  const double aRoll = -5.0 / 7.0 * muR * kG;
  const double tStop = t1 - v1 / aRoll;
  const auto s = launch(true, muR, 1.2 * tStop);
  const double tr = rollingStart(s);
  const double a = slope(s, t1 + 0.1 * (tStop - t1), t1 + 0.8 * (tStop - t1));
  double ts = -1;
  for (const Sample& q : s)
    if (q.v <= 0.0) {
      ts = q.t;
      break;
    }
  double vMaxAfter = 0;
  for (const Sample& q : s)
    if (q.t > ts + 0.05 * tStop) vMaxAfter = std::max(vMaxAfter, std::fabs(q.v));
  std::printf("rolling: t_roll=%.5e (analytic %.5e)  a=%.5f (analytic %.5f)  t_stop=%.5e "
              "(analytic %.5e)  |v| after stop < %.2e\n",
              tr, t1, a, aRoll, ts, tStop, vMaxAfter);
  CHECK(tr == Approx(t1).epsilon(0.03));
  CHECK(a == Approx(aRoll).epsilon(0.03));
  REQUIRE(ts > 0);
  CHECK(ts == Approx(tStop).epsilon(0.03));
  // at rest it stays at rest (the rolling spring holds it)
  CHECK(vMaxAfter < 0.01 * kV0);
}
