// Time-step limits (integrate/time_step.hpp): the contact time of the damped oscillator, the
// stability limit (half of velocity Verlet's bound for the stiffest damped contact mode), the
// bound itself against the integrator run on one damped oscillator, and a step above the limit
// refused with a message that states it.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "dem/world.hpp"
#include "integrate/time_step.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

std::shared_ptr<Model> model(bool friction, double e = 0.9) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  m->materials.setPair(g, g, scenes::pairParams(1e5, 2.5e4, e, 0.3));
  m->effects.friction = m->effects.rotation = friction;
  m->sourceFile = "scene.yaml";
  return m;
}

}  // namespace

TEST_CASE("the stability limit and contact time follow the smallest particles' oscillator",
          "[integrate][time_step]") {
  const bool friction = GENERATE(false, true);
  World w(model(friction));
  const double r = 0.4e-3, big = 0.6e-3;
  w.addParticle(Vec3(0, 0, 0), big, 0);
  w.addParticle(Vec3(0.01, 0, 0), r, 0);
  REQUIRE(w.setTimeStep(1e-8).ok());
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2610;
  const double mEff = 0.5 * m;  // two of the smallest particles
  const double l = std::log(0.9);
  CHECK(w.contactTime() ==
        Approx(std::sqrt(std::numbers::pi * std::numbers::pi + l * l) / std::sqrt(1e5 / mEff))
            .epsilon(1e-12));
  // normal mode k_n / m_eff; tangential mode with rotation k_t (1/m_eff + 2 r^2 / I), where
  // r^2/I = 5/(2m): 2.5e4 * 7/m = 1.75e5/m < k_n * 2/m = 2e5/m, and its damping ratio,
  // zeta_n sqrt(3.5) = 0.063, is too small to make up for that, so the normal mode rules:
  // (sqrt(1 + zeta^2) - zeta) / omega with zeta = -ln e / sqrt(pi^2 + ln^2 e) = 0.0335
  const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  const double omega = std::sqrt(1e5 / mEff);
  CHECK(w.stableStepLimit() ==
        Approx((std::sqrt(1 + zeta * zeta) - zeta) / omega).epsilon(1e-12));
  CHECK(w.stableStepLimit() * omega == Approx(0.967).epsilon(1e-3));
}

TEST_CASE("strong damping lowers the limit: at e = 0.1 the tangential mode rules",
          "[integrate][time_step]") {
  World w(model(true, 0.1));
  const double r = 0.4e-3;
  w.addParticle(Vec3(0, 0, 0), r, 0);
  w.addParticle(Vec3(0.01, 0, 0), r, 0);
  REQUIRE(w.setTimeStep(1e-8).ok());
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2610;
  const double omegaN = std::sqrt(1e5 / (0.5 * m));
  const double l = std::log(0.1);
  const double zetaN = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);  // 0.591
  // tangential with both spins: inverse mass 7/m, damping mass m/2, so zeta_t = zeta_n
  // sqrt(3.5) = 1.106 and omega_t = sqrt(2.5e4 * 7 / m) = 0.935 omega_n
  const double zetaT = zetaN * std::sqrt(3.5), omegaT = std::sqrt(2.5e4 * 7.0 / m);
  CHECK(w.stableStepLimit() ==
        Approx((std::sqrt(1 + zetaT * zetaT) - zetaT) / omegaT).epsilon(1e-12));
  // 0.41 / omega_n: 2.4 times below the undamped 1/omega_n the engine allowed before
  CHECK(w.stableStepLimit() * omegaN == Approx(0.412).epsilon(2e-3));
}

TEST_CASE("stepBound is half of the step where the integrator's damped oscillator diverges",
          "[integrate][time_step]") {
  // the engine's scheme on x'' = -omega^2 x - 2 zeta omega v, the dashpot on the half-step
  // velocity (verlet.hpp): stable just below 2 stepBound, growing without bound just above
  auto grows = [](double omega, double zeta, double dt) {
    double x = 1.0, vh = 0.0;
    for (int n = 0; n < 20000; ++n) {
      const double a = -omega * omega * x - 2.0 * zeta * omega * vh;
      vh += dt * a;  // the second half-kick of step n and the first of n + 1
      x += dt * vh;
    }
    return std::fabs(x) > 1e3 || !std::isfinite(x);
  };
  for (double zeta : {0.0, 0.0335, 0.591, 1.106, 2.0}) {
    const double omega = 1e5, bound = 2.0 * stepBound(omega, zeta);
    INFO("zeta " << zeta);
    CHECK_FALSE(grows(omega, zeta, 0.99 * bound));
    CHECK(grows(omega, zeta, 1.01 * bound));
  }
}

TEST_CASE("a step above World::stableStepLimit() is refused with a message stating the limit",
          "[integrate][time_step]") {
  World w(model(true));
  w.addParticle(Vec3(0, 0, 0), 0.4e-3, 0);
  w.addParticle(Vec3(0.01, 0, 0), 0.4e-3, 0);
  REQUIRE(w.setTimeStep(1e-8).ok());
  const double limit = w.stableStepLimit();
  REQUIRE(limit > 0);
  const Status s = w.setTimeStep(1.5 * limit);
  REQUIRE_FALSE(s.ok());
  std::ostringstream expected;
  expected << limit;
  INFO(s.error().message);
  CHECK(s.error().message.find(expected.str()) != std::string::npos);
  CHECK(s.error().message.find("stability limit") != std::string::npos);
  CHECK(s.error().message.find("scene.yaml") != std::string::npos);
  CHECK(w.dt() == 1e-8);  // the old step is kept
  // at the limit it is accepted
  CHECK(w.setTimeStep(limit).ok());
  // zero, negative and non-finite steps are refused too
  CHECK_FALSE(w.setTimeStep(0.0).ok());
  CHECK_FALSE(w.setTimeStep(-1e-7).ok());
  CHECK_FALSE(w.setTimeStep(std::numeric_limits<double>::quiet_NaN()).ok());
}

TEST_CASE("a fraction of the contact time above the limit is refused by resolveTimeStep",
          "[integrate][time_step]") {
  auto m = model(false);
  m->timeStep.fractionOfContactTime = 0.5;  // t_c/2 > 1/omega = t_c/pi (about)
  World w(m);
  w.addParticle(Vec3(0, 0, 0), 0.4e-3, 0);
  const Status s = w.resolveTimeStep();
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("stability limit") != std::string::npos);
  // and stepping refuses too, rather than running unstable
  CHECK_FALSE(w.step().ok());
}

TEST_CASE("a state that is no longer finite stops the run with an error",
          "[integrate][time_step]") {
  World w(model(false));
  w.addParticle(Vec3(0, 0, 0), 0.4e-3, 0);
  w.addParticle(Vec3(0.01, 0, 0), 0.4e-3, 0);
  REQUIRE(w.setTimeStep(1e-7).ok());
  REQUIRE(w.step(10).ok());
  w.editParticles().vx[0] = std::numeric_limits<double>::quiet_NaN();
  const Status s = w.step(10);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("finite") != std::string::npos);
  CHECK(w.stepCount() <= 11);
}
