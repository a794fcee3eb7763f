// The friction a World runs with is its own state (World::setFriction, restoreFriction): the
// model it was made from, and every other World made from that model, keep the model's; a
// checkpoint carries the switched friction.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "dem/world.hpp"
#include "scenes/materials.hpp"
#include "world/state_bytes.hpp"

using namespace dem;

namespace {

constexpr double kR = 0.5e-3, kOverlap = 1e-6, kSlide = 0.01;  // m, m, m/s

// Two spheres pressed together along z (overlap 1 um) sliding past each other along x at
// 2 x 10 mm/s, no gravity; mu_s 0.5, mu_r 0.1.
std::shared_ptr<const Model> slidingModel() {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  m->materials.setPair(g, g, scenes::pairParams(1e5, 2.5e4, 0.9, 0.5, 0.1));
  m->effects.friction = m->effects.rotation = m->effects.rolling = true;
  return m;
}

World slidingPair(std::shared_ptr<const Model> m) {
  World w(std::move(m));
  const double z = kR - 0.5 * kOverlap;
  w.addParticle(Vec3(0, 0, z), kR, 0, Vec3(kSlide, 0, 0));
  w.addParticle(Vec3(0, 0, -z), kR, 0, Vec3(-kSlide, 0, 0));
  REQUIRE(w.setTimeStep(1e-8).ok());  // 100 steps are 1e-6 s, an eighth of the contact
  return w;
}

// The size of the tangential part of the force on particle id 0 (the contact's only force):
// the force less its part along the centre line
double tangentialForce(const World& w) {
  const ParticleState& p = w.particles();
  const std::size_t a = test::slotOf(p, 0), b = test::slotOf(p, 1);
  const Vec3 n = Vec3(p.x[a] - p.x[b], p.y[a] - p.y[b], p.z[a] - p.z[b]).normalized();
  const Vec3 f(p.fx[a], p.fy[a], p.fz[a]);
  return (f - f.dot(n) * n).norm();
}

}  // namespace

TEST_CASE("a friction switch is the World's state: the model and other Worlds keep theirs, "
          "restoreFriction brings the model's back, a checkpoint carries it",
          "[world][friction]") {
  const auto m = slidingModel();
  World a = slidingPair(m), b = slidingPair(m);
  a.setFriction(0.0, 0.0);
  REQUIRE(a.step(100).ok());
  REQUIRE(b.step(100).ok());
  // mu_s = 0 caps the tangential force at 0 (what is left is the round-off of taking the
  // normal part away from a 0.1 N force); with the model's 0.5 the spring has stretched by
  // 2 v t = 2e-8 m in 100 steps, k_t 2.5e4 N/m x 2e-8 m = 5e-4 N (the cap, mu_s k_n overlap,
  // is 0.05 N): below 1e-4 N would be friction that was not there
  CHECK(tangentialForce(a) < 1e-12);
  CHECK(tangentialForce(b) > 1e-4);
  CHECK(m->materials.pair(0, 0).muS == 0.5);
  CHECK(m->materials.pair(0, 0).muR == 0.1);

  const std::string path = "/tmp/dem_friction_switch_" + std::to_string(getpid()) + ".ckpt";
  REQUIRE(a.saveCheckpoint(path).ok());
  auto back = World::loadCheckpoint(m, path);
  std::remove(path.c_str());
  REQUIRE(back.ok());
  World& a2 = *back;
  REQUIRE(a.step(100).ok());
  REQUIRE(a2.step(100).ok());
  CHECK(tangentialForce(a2) < 1e-12);
  CHECK(test::bytesById(a.particles()) == test::bytesById(a2.particles()));

  a.restoreFriction();
  REQUIRE(a.step(100).ok());
  CHECK(tangentialForce(a) > 1e-4);
}
