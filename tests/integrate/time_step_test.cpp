// Time-step limits (integrate/time_step.hpp): the contact time of the damped oscillator, the
// stability limit 1/omega of the stiffest contact mode, and a step above it refused with a
// message that states the limit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "dem/world.hpp"
#include "world/physics_scenes.hpp"
#include "world/world_core.hpp"

using namespace dem;

namespace {

std::shared_ptr<Model> model(bool friction) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  m->materials.setPair(g, g, test::pairParams(1e5, 2.5e4, 0.9, 0.3));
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
  // r^2/I = 5/(2m): 2.5e4 * 7/m = 1.75e5/m < k_n * 2/m = 2e5/m, so the normal mode rules
  CHECK(w.stableStepLimit() == Approx(1.0 / std::sqrt(1e5 / mEff)).epsilon(1e-12));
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
  w.core().particles.vx[0] = std::numeric_limits<double>::quiet_NaN();
  const Status s = w.step(10);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("finite") != std::string::npos);
  CHECK(w.stepCount() <= 11);
}
