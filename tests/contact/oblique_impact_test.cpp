// Oblique impact of a sphere on a wall in the gross-sliding regime (Chung & Ooi 2011, test 4:
// alumina sphere, R = 2.5 mm, rho = 3900 kg/m^3, |v| = 3.9 m/s, mu = 0.092, e = 0.98).
// While the contact slides throughout, the tangential impulse is mu times the normal impulse
// (1 + e) m |v_n|, so
//   spin after rebound   w = -5 mu (1 + e) v_n / (2 R)      (v_n < 0: incoming normal velocity)
//   tangential ratio     v_t'/v_t = 1 - mu (1 + e) / tan(theta)
// for incidence theta (from the normal) above atan(3.5 mu (1 + e)) = 32.5 deg.
//
// Sign convention checked here: the sphere moves in +x towards the floor (normal +z); friction
// at the bottom point pushes -x, so the torque (-R e_z) x (-F e_x) = +R F e_y spins it forward:
// w_y > 0, the sense of forward rolling (v_x = w_y R).
//
// Stiffness: a linear k_n giving the Hertz overlap of Chung & Ooi's alumina (E = 380 GPa,
// nu = 0.23: about 10 um at 3.9 m/s normal incidence), and Mindlin's k_t/k_n = 2(1-nu)/(2-nu).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/world.hpp"
#include "scenes/materials.hpp"

using namespace dem;

namespace {

// Chung & Ooi's test 4: alumina spheres (density rho) over a plate of alumina, the floor wall
// at z = 0, with sliding friction and spin (both tests below).
std::shared_ptr<Model> sphereOnPlate(double rho, double kn, double kt, double e, double mu) {
  auto m = scenes::beadsAndWallModel({"alumina", rho}, "plate", scenes::pairParams(kn, kt, e, mu));
  m->effects.walls = m->effects.friction = m->effects.rotation = true;
  Wall floor;
  floor.name = "floor";
  floor.material = scenes::kWallMaterial;
  m->walls.push_back(floor);
  return m;
}

}  // namespace

TEST_CASE("oblique sphere-wall impact in the sliding regime matches the rigid-body impulse "
          "solution (Chung & Ooi test 4)", "[contact][oblique][wall]") {
  const double thetaDeg = GENERATE(40.0, 50.0, 60.0, 70.0, 80.0);
  const double R = 2.5e-3, rho = 3900, speed = 3.9, mu = 0.092, e = 0.98;
  const double nu = 0.23, kn = 4e7, kt = kn * 2 * (1 - nu) / (2 - nu);
  World w(sphereOnPlate(rho, kn, kt, e, mu));
  const double th = thetaDeg * std::numbers::pi / 180.0;
  const double vt = speed * std::sin(th), vn = -speed * std::cos(th);
  w.addParticle(Vec3(0, 0, R * 1.0001), R, scenes::kBeadMaterial, Vec3(vt, 0, vn));
  const double mass = 4.0 / 3.0 * std::numbers::pi * R * R * R * rho;
  const double l = std::log(e);
  const double tc = std::sqrt(std::numbers::pi * std::numbers::pi + l * l) / std::sqrt(kn / mass);
  REQUIRE(w.setTimeStep(tc / 1000).ok());
  // fly in (gap 0.25 um), bounce, and leave
  const auto& p = w.particles();
  bool touched = false;
  for (int s = 0; s < 20000; ++s) {
    REQUIRE(w.step().ok());
    const bool touching = p.z[0] < R;
    touched |= touching;
    if (touched && !touching) break;
  }
  REQUIRE(touched);
  REQUIRE(p.z[0] >= R);
  const double spin = -5.0 * mu * (1 + e) * vn / (2 * R);
  const double ratio = 1.0 - mu * (1 + e) / std::tan(th);
  std::printf("theta=%2.0f: w_y=%.3f (analytic %.3f, err %+.2e)  vt'/vt=%.5f (analytic %.5f, "
              "err %+.2e)  e_n=%.4f\n",
              thetaDeg, p.wy[0], spin, p.wy[0] / spin - 1, p.vx[0] / vt, ratio,
              (p.vx[0] / vt) / ratio - 1, -p.vz[0] / vn);
  CHECK(p.wy[0] > 0.0);  // forward spin
  CHECK(p.wy[0] == Approx(spin).epsilon(0.02));
  CHECK(p.vx[0] / vt == Approx(ratio).epsilon(0.02));
  CHECK(-p.vz[0] / vn == Approx(e).margin(2e-3));
  // planar impact: nothing out of the plane
  CHECK(p.vy[0] == 0.0);
  CHECK(p.wx[0] == 0.0);
  CHECK(p.wz[0] == 0.0);
}

TEST_CASE("below the sliding threshold the contact sticks and the rebound spin falls short of "
          "the sliding formula", "[contact][oblique][wall]") {
  // theta = 15 deg < 32.5 deg: the contact point stops slipping during the impact, so the
  // tangential impulse is below mu (1 + e) m |v_n| (guards against a slider that always slips)
  const double R = 2.5e-3, rho = 3900, speed = 3.9, mu = 0.092, e = 0.98;
  const double kn = 4e7, kt = kn * 2 * (1 - 0.23) / (2 - 0.23);
  World w(sphereOnPlate(rho, kn, kt, e, mu));
  const double th = 15.0 * std::numbers::pi / 180.0;
  const double vn = -speed * std::cos(th);
  w.addParticle(Vec3(0, 0, R * 1.0001), R, scenes::kBeadMaterial,
                Vec3(speed * std::sin(th), 0, vn));
  const double mass = 4.0 / 3.0 * std::numbers::pi * R * R * R * rho;
  REQUIRE(w.setTimeStep(std::numbers::pi / std::sqrt(kn / mass) / 1000).ok());
  REQUIRE(w.step(4000).ok());
  const auto& p = w.particles();
  REQUIRE(p.z[0] > R);
  const double slidingSpin = -5.0 * mu * (1 + e) * vn / (2 * R);
  CHECK(p.wy[0] > 0.0);
  CHECK(p.wy[0] < 0.9 * slidingSpin);
}
