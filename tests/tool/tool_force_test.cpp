// Tool forces and torques, frames, thin shells with side memory, solids pushing out,
// motion, the host API, checkpoints and thread-count independence.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <random>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"
#include "tool/mesh_files.hpp"
#include "tool/tool_motion.hpp"
#include "world/state_bytes.hpp"

using namespace dem;

namespace {

constexpr double kR = 1e-3;

// A 40 x 140 x 5 mm plate lying flat, top face at z = 0 (tool frame = world at identity).
ToolMeshData flatPlate() {
  return scenes::boxMesh(Vec3(-0.02, -0.07, -0.005), Vec3(0.02, 0.07, 0.0));
}

double restHeight(double r) { return r - scenes::glassSphereMass(r) * 9.81 / 1e5; }

}  // namespace

TEST_CASE("a particle resting on a tool face puts m g on the tool, with the analytic torque",
          "[tool][force]") {
  auto m = scenes::toolModel(true, true, true);
  World w(m);
  const double dx = 0.011, dy = -0.031;
  w.addParticle(Vec3(dx, dy, restHeight(kR)), kR, 0);
  ToolSpec s = scenes::toolSpecFrom(flatPlate());
  s.report.point = Vec3(0, 0, -0.0025);  // the plate's centre
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(2e-6).ok());
  REQUIRE(w.step(2000).ok());
  const double mg = scenes::glassSphereMass(kR) * 9.81;
  const ToolWrench f = toolWrench(w, *t);
  CHECK(f.world.force.z() == Approx(-mg).epsilon(1e-9));
  CHECK(std::fabs(f.world.force.x()) < 1e-12 * mg);
  // torque about the centre: (dx, dy, 0.0025) x (0, 0, -m g)
  CHECK(f.world.torque.x() == Approx(-dy * mg).epsilon(1e-6));
  CHECK(f.world.torque.y() == Approx(dx * mg).epsilon(1e-6));
  CHECK(std::fabs(f.world.torque.z()) < 1e-12);
  CHECK((f.tool.force - f.world.force).norm() < 1e-15);
  // the impulse-consistent mean over a call is the same at rest
  resetToolMean(w, *t);
  REQUIRE(w.step(100).ok());
  CHECK(toolMeanWrench(w, *t).world.force.z() == Approx(-mg).epsilon(1e-9));
  // one contact, on a top-face triangle, which carries the load
  const auto c = toolContacts(w, *t);
  REQUIRE(c.size() == 1);
  const auto loads = toolTriangleLoads(w, *t);
  CHECK(loads[c[0].triangle].normal == Approx(mg).epsilon(1e-9));
  CHECK(loads[c[0].triangle].shear < 1e-9 * mg);
  const std::string vtu = test::scratchDir("force") + "/plate.vtu";
  CHECK(writeToolVtu(w, *t, vtu).ok());
}

namespace {

// A spinning particle hits the edge of a moving, turning box; everything is expressed after
// a rigid map (R0, x0) of the whole scene. Returns per-step particle force/torque and tool
// wrench, mapped back by R0^T.
struct Trace {
  std::vector<Vec3> f, t, tf, tt;
};

Trace edgeImpact(const Mat3& R0, const Vec3& x0) {
  auto m = scenes::toolModel(true, true, true);
  m->gravity = R0 * Vec3(0, 0, -9.81);
  World w(m);
  w.addParticle(x0 + R0 * Vec3(0.0205, 0.0, 0.0018), kR, 0, R0 * Vec3(-0.2, 0.05, -0.3));
  {
    ParticleState& p = w.editParticles();
    const Vec3 spin = R0 * Vec3(20, -40, 10);
    p.wx[0] = spin.x(), p.wy[0] = spin.y(), p.wz[0] = spin.z();
  }
  ToolSpec s = scenes::toolSpecFrom(flatPlate());
  s.position = x0;
  s.orientation = Quat(R0);
  s.report.point = Vec3(0.01, 0.0, 0.0);
  s.motion.kind = ToolMotionSpec::Kind::Waypoints;
  const Quat turn(Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.1).normalized()));
  s.motion.waypoints = {{0.0, x0, Quat(R0)}, {0.02, x0 + R0 * Vec3(0.004, 0.001, 0.002), Quat(R0) * turn}};
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(2e-6).ok());
  Trace out;
  const ParticleState& p = w.particles();
  for (int k = 0; k < 3000; ++k) {
    REQUIRE(w.step(1).ok());
    out.f.push_back(R0.transpose() * Vec3(p.fx[0], p.fy[0], p.fz[0]));
    out.t.push_back(R0.transpose() * Vec3(p.tx[0], p.ty[0], p.tz[0]));
    const ToolWrench tw = toolWrench(w, *t);
    out.tf.push_back(R0.transpose() * tw.world.force);
    out.tt.push_back(R0.transpose() * tw.world.torque);
  }
  return out;
}

}  // namespace

TEST_CASE("the whole scene rotated and translated gives the same forces, rotated",
          "[tool][force][frames]") {
  const Trace a = edgeImpact(Mat3::Identity(), Vec3::Zero());
  const Mat3 R0 = Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Trace b = edgeImpact(R0, Vec3(0.3, -1.2, 0.7));
  double fmax = 0, tmax = 0, ef = 0, et = 0, etf = 0, ett = 0;
  for (std::size_t k = 0; k < a.f.size(); ++k) {
    fmax = std::max(fmax, a.f[k].norm());
    tmax = std::max(tmax, a.tt[k].norm());
    ef = std::max(ef, (a.f[k] - b.f[k]).norm());
    et = std::max(et, (a.t[k] - b.t[k]).norm());
    etf = std::max(etf, (a.tf[k] - b.tf[k]).norm());
    ett = std::max(ett, (a.tt[k] - b.tt[k]).norm());
  }
  INFO("max |F| " << fmax << ", errors " << ef << " " << et << " " << etf << " " << ett);
  REQUIRE(fmax > 0.05);  // the particle did hit the edge
  CHECK(ef < 1e-7 * fmax);
  CHECK(etf < 1e-7 * fmax);
  CHECK(et < 1e-7 * fmax * kR);
  CHECK(ett < 1e-7 * tmax);
}

namespace {

// Particles thrown at a zero-thickness sheet at z = 0 from both sides at `speed`; returns
// how many end on the wrong side, and the deepest overlap seen (in radii).
std::pair<int, double> throwAtSheet(double speedFactor, bool fine, int n) {
  auto m = scenes::toolModel(true, true, false);
  World w(m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const double r = 4e-4;
  std::vector<double> side;
  for (int k = 0; k < n; ++k) {
    const double s = k % 2 ? 1.0 : -1.0;
    w.addParticle(Vec3(0.004 * (k % 8) - 0.014, 0.004 * (k / 8) - 0.014, s * (r + 2e-5)), r, 0);
    side.push_back(s);
  }
  ToolSpec spec = scenes::toolSpecFrom(fine ? scenes::planeMesh(-0.02, 0.02, -0.02, 0.02, 10, 10)
                                          : scenes::planeMesh(-0.02, 0.02, -0.02, 0.02, 1, 1));
  Result<ToolId> t = addTool(w, spec);
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(1e-6).ok());
  REQUIRE(w.step(1).ok());  // culls, and measures the particles
  const double safe = toolSafeSpeed(w, *t);
  REQUIRE(safe > 0.0);
  {
    ParticleState& p = w.editParticles();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double s = side[p.id[k]];
      Vec3 v(0.5 * u(rng), 0.5 * u(rng), -s);
      v *= speedFactor * safe / v.norm();
      p.vx[k] = v.x(), p.vy[k] = v.y(), p.vz[k] = v.z();
      p.wx[k] = 100 * u(rng), p.wy[k] = 100 * u(rng);
    }
  }
  double deepest = 0.0;
  for (int k = 0; k < 400; ++k) {
    REQUIRE(w.step(1).ok());
    for (const ToolContactInfo& c : toolContacts(w, *t)) deepest = std::max(deepest, c.overlap / r);
  }
  int wrong = 0;
  const ParticleState& p = w.particles();
  for (std::size_t k = 0; k < p.size(); ++k) wrong += p.z[k] * side[p.id[k]] < 0.0;
  return {wrong, deepest};
}

}  // namespace

TEST_CASE("thin shells: thrown at the warned-safe speed, particles never end on the wrong side",
          "[tool][shell]") {
  for (bool fine : {false, true}) {
    const auto [wrong, deepest] = throwAtSheet(1.0, fine, 64);
    INFO((fine ? "200 triangles" : "2 triangles") << ": deepest overlap " << deepest << " r");
    CHECK(wrong == 0);
    CHECK(deepest > 0.4);  // they came close to the mid-plane
  }
}

TEST_CASE("side memory: pushed past the mid-plane, a particle is pushed back to its side",
          "[tool][shell]") {
  // 2.8 times the safe speed: the overlap passes one radius, so the centre crosses the sheet
  const auto [wrong, deepest] = throwAtSheet(2.8, true, 32);
  INFO("deepest overlap " << deepest << " r");
  CHECK(deepest > 1.05);
  CHECK(wrong == 0);
}

TEST_CASE("a sphere wholly inside a closed tool is pushed out", "[tool][solid]") {
  auto m = scenes::toolModel(false, false, false);
  World w(m);
  w.addParticle(Vec3(0.0, 0.0, 0.016), kR, 0);  // 4 mm below the top of a 20 mm cube
  ToolSpec s =
      scenes::toolSpecFrom(scenes::boxMesh(Vec3(-0.01, -0.01, 0.0), Vec3(0.01, 0.01, 0.02)));
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(2e-6).ok());
  REQUIRE(w.step(1).ok());
  REQUIRE(toolContacts(w, *t).size() == 1);
  CHECK(toolContacts(w, *t)[0].normal.z() == Approx(1.0));
  REQUIRE(w.step(3000).ok());
  CHECK(w.particles().z[0] > 0.02 + kR);  // out through the top, the nearest face
  CHECK(w.particles().vz[0] > 0.0);
}

TEST_CASE("motion: the paper's ramp, waypoint strokes on SO(3), host targets",
          "[tool][motion]") {
  SECTION("ramp") {
    ToolMotionSpec mo;
    mo.kind = ToolMotionSpec::Kind::Ramp;
    mo.velocity = Vec3(0.1, 0, 0);
    mo.accelTime = 0.1;
    ToolPose start;
    CHECK(evaluateMotion(mo, start, 0.05).position.x() == Approx(0.5 * 1.0 * 0.05 * 0.05));
    CHECK(evaluateMotion(mo, start, 0.05).velocity.x() == Approx(0.05));
    CHECK(evaluateMotion(mo, start, 0.1).position.x() == Approx(0.005));  // X = 5 mm at t_a
    CHECK(evaluateMotion(mo, start, 0.3).position.x() == Approx(0.025));
    CHECK(evaluateMotion(mo, start, -1.0).position.x() == 0.0);
  }
  SECTION("waypoints: velocities are the derivatives of the path") {
    ToolMotionSpec mo;
    mo.kind = ToolMotionSpec::Kind::Waypoints;
    const Quat q1(Eigen::AngleAxisd(1.2, Vec3(1, 2, 3).normalized()));
    mo.waypoints = {{0.0, Vec3(0, 0, 0), Quat::Identity()}, {0.5, Vec3(0.1, 0, -0.05), q1},
                    {1.0, Vec3(0.2, 0.1, 0), Quat::Identity()}};
    ToolPose start;
    const double h = 1e-6;
    for (double t : {0.1, 0.3, 0.7}) {
      const ToolPose a = evaluateMotion(mo, start, t), b = evaluateMotion(mo, start, t + h);
      CHECK((b.position - a.position - h * a.velocity).norm() < 1e-12);
      const Eigen::AngleAxisd d(b.orientation * a.orientation.conjugate());
      CHECK((d.axis() * d.angle() / h - a.angularVelocity).norm() < 1e-5);
    }
    CHECK(evaluateMotion(mo, start, 0.5).orientation.angularDistance(q1) < 1e-12);
    CHECK(evaluateMotion(mo, start, 2.0).position.x() == Approx(0.2));
  }
  SECTION("host target: reached exactly after k steps; the mean over the call") {
    auto m = scenes::toolModel(true, true, true);
    World w(m);
    w.addParticle(Vec3(0.0, 0.0, restHeight(kR)), kR, 0);
    ToolSpec s = scenes::toolSpecFrom(flatPlate());
    s.motion.kind = ToolMotionSpec::Kind::Host;
    Result<ToolId> t = addTool(w, s);
    REQUIRE(t.ok());
    REQUIRE(w.setTimeStep(2e-6).ok());
    const Vec3 target(1e-5, 2e-5, 0.0);
    const Quat qt(Eigen::AngleAxisd(1e-3, Vec3::UnitZ()));
    ToolWrench mean;
    REQUIRE(stepToolTo(w, *t, target, qt, 50, &mean).ok());
    CHECK((toolPose(w, *t).position - target).norm() == 0.0);
    CHECK(toolPose(w, *t).orientation.angularDistance(qt) < 1e-15);
    CHECK(mean.world.force.z() == Approx(-scenes::glassSphereMass(kR) * 9.81).epsilon(1e-3));
    // host twist: constant velocity from the pose set
    ToolPose p = toolPose(w, *t);
    p.velocity = Vec3(0.01, 0, 0);
    REQUIRE(setToolPose(w, *t, p).ok());
    REQUIRE(w.step(10).ok());
    CHECK(toolPose(w, *t).position.x() == Approx(target.x() + 10 * 2e-6 * 0.01));
  }
}

TEST_CASE("a tool too fast for the step is warned about, with a safe step", "[tool][motion]") {
  auto m = scenes::toolModel(false, false, false);
  World w(m);
  w.addParticle(Vec3(0, 0, 0.05), 4e-4, 0);
  ToolSpec s = scenes::toolSpecFrom(flatPlate());
  s.motion.kind = ToolMotionSpec::Kind::Ramp;
  s.motion.velocity = Vec3(0, 0, 100.0);  // 100 m/s: 0.25 radii per 1 us step
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  REQUIRE(w.setTimeStep(1e-6).ok());
  REQUIRE(w.step(3).ok());
  const auto warn = toolWarnings(w, *t);
  REQUIRE(warn.size() == 1);
  CHECK(warn[0].find("dt <=") != std::string::npos);
}

namespace {

// A few hundred particles poured on a moving blade-like sheet and a solid plate.
std::vector<unsigned char> smallScene(int threads, int steps, const std::string& ckpt = {},
                                      bool resume = false) {
  omp_set_num_threads(threads);
  auto m = scenes::toolModel(true, true, true);
  auto build = [&](World& w) {
    REQUIRE(addTool(w, scenes::rampingSheet()).ok());
    ToolSpec b = scenes::toolSpecFrom(
        scenes::boxMesh(Vec3(-0.005, -0.005, 0.004), Vec3(0.005, 0.005, 0.008)));
    b.name = "block";
    REQUIRE(addTool(w, b).ok());
  };
  if (resume) {
    Result<World> w = World::loadCheckpoint(m, ckpt, build);
    REQUIRE(w.ok());
    REQUIRE(w->step(steps).ok());
    return test::bytesById(w->particles());
  }
  World w(m);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 300; ++k)
    w.addParticle(Vec3(0.012 * u(rng), 0.012 * u(rng), 0.01 + 0.004 * (k / 50) + 0.001 * u(rng)),
                  7e-4 + 1e-4 * u(rng), 0, Vec3(0, 0, -0.3));
  build(w);
  REQUIRE(w.setTimeStep(2e-6).ok());
  REQUIRE(w.step(steps).ok());
  if (!ckpt.empty()) {
    REQUIRE(w.saveCheckpoint(ckpt).ok());
    REQUIRE(w.step(steps).ok());
  }
  return test::bytesById(w.particles());
}

}  // namespace

TEST_CASE("tools are thread-count independent and continue bit-identically from a checkpoint",
          "[tool][determinism]") {
  const int threads = omp_get_max_threads();
  const auto one = smallScene(1, 1500);
  const auto two = smallScene(2, 1500);
  CHECK(one == two);
  const std::string ck = test::scratchDir("ckpt") + "/tools.ckpt";
  const auto straight = smallScene(2, 800, ck);
  const auto resumed = smallScene(2, 800, ck, true);
  CHECK(straight == resumed);
  omp_set_num_threads(threads);
}
