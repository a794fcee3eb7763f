// Hard cases with tools, each with its pass criterion in the test name:
//  - a plate at 1 m/s through a bed;
//  - a zero-thickness shell (one open sheet) dragged through a bed: nobody crosses it;
//  - particles pinched between the plate and the container's end wall (gap 0.8 d);
//  - a floor mesh made of slivers and near-duplicate vertices (every quad its own island,
//    corners 1e-12 m apart): beads resting on its cracks and corners carry exactly their weight.
// "Energy never rising without external work": the Watchdog's total (kinetic + gravitational +
// elastic, minus the work the tool did on the particles), sampled every 100 steps, never
// rises above its lowest earlier value by more than 2% of its energy scale.
#include <catch2/catch.hpp>

#include <cstdio>

#include "analysis/watchdog.hpp"
#include "dem/tool.hpp"
#include "hard/hard_runs.hpp"
#include "scenes/bead_box.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"

using namespace dem;
using namespace dem::hard;

namespace {

struct ToolRun {
  bool finite = true;
  double maxSpeed = 0.0, largestRise = 0.0, scale = 0.0, toolWork = 0.0, maxOverlap = 0.0;
  std::vector<unsigned char> bytes;
};

// Steps in chunks of 100 with a Watchdog (energy every 100 steps, finite every step); `check`
// runs after each chunk.
ToolRun runWithWatchdog(World& w, int64_t steps, const std::function<void(World&)>& check = {}) {
  WatchdogOptions o;
  o.energyEvery = 100;
  o.energyTolerance = 0.5;  // the test's own, stricter, criterion is below
  auto dog = std::make_unique<Watchdog>(o);
  Watchdog* wd = dog.get();
  w.addEffect(std::move(dog));
  ToolRun r;
  double lowest = 0.0;
  bool first = true;
  for (int64_t done = 0; done < steps; done += 100) {
    const Status s = stepWatched(w, 100, *wd);
    INFO((s ? std::string() : s.error().message));
    REQUIRE(s.ok());
    if (!allFinite(w.particles())) {
      r.finite = false;
      return r;
    }
    const WatchdogEnergy& e = wd->energy();
    if (!first) r.largestRise = std::max(r.largestRise, e.total - lowest);
    lowest = first ? e.total : std::min(lowest, e.total);
    first = false;
    r.scale = e.scale;
    r.toolWork = e.toolWork;
    const WorldStats st = w.stats();
    r.maxSpeed = std::max(r.maxSpeed, st.maxSpeed);
    r.maxOverlap = std::max(r.maxOverlap, st.maxOverlapRelative);
    if (check) check(w);
  }
  return r;
}

std::shared_ptr<Model> toolBedModel(const Aabb& box, double kn = 1e5) {
  auto m = scenes::beadModel(kn, 0.5, box);
  m->effects.tools = true;
  return m;
}

Quat yRot90() { return Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY())); }

}  // namespace

TEST_CASE("a plate at 1 m/s through a bed: finite, speed <= 3 x 1 m/s, energy minus tool work "
          "never rises, 1 and 2 threads identical",
          "[hard][tool]") {
  // the bed fills 21 of the 30 mm, so the plate's 5.5 mm of travel never jams it
  const Aabb box{Vec3::Zero(), Vec3(30e-3, 8.4e-3, 20e-3)};
  auto m = toolBedModel(box);
  auto run = [&](int threads) {
    return atThreads(threads, [&] {
      World w(m);
      scenes::latticeBed(w, 20, 8, 7, 0.49e-3, 1.05e-3, Vec3(1.3e-3, 0, 0), 0.01e-3, 0.0, 5);
      REQUIRE(w.resolveTimeStep().ok());
      ToolSpec s = scenes::toolSpecFrom(
          scenes::boxMesh(Vec3(0, 0.1e-3, 2e-3), Vec3(1e-3, 8.3e-3, 14e-3)));
      s.name = "plate";
      s.position = Vec3(0.1e-3, 0, 0);
      s.motion.kind = ToolMotionSpec::Kind::Ramp;
      s.motion.velocity = Vec3(1.0, 0, 0);
      s.motion.accelTime = 0.5e-3;
      Result<ToolId> t = addTool(w, s);
      REQUIRE(t.ok());
      ToolRun r = runWithWatchdog(w, 14000);
      std::printf("tool 1 m/s: plate at x = %.2f mm, %zu tool contacts, max speed %.3f m/s, "
                  "tool work %.3g J, rise %.3g of %.3g J, max overlap %.3f d\n",
                  1e3 * toolPose(w, *t).position.x(), toolContacts(w, *t).size(), r.maxSpeed,
                  r.toolWork, r.largestRise, r.scale, r.maxOverlap);
      r.bytes = test::bytesById(w.particles());
      return r;
    });
  };
  const ToolRun one = run(1), two = run(2);
  REQUIRE(one.finite);
  CHECK(one.maxSpeed <= 3.0 * 1.0);
  CHECK(one.toolWork > 0.0);
  CHECK(one.largestRise <= 0.02 * one.scale);
  CHECK(one.bytes == two.bytes);
}

TEST_CASE("a zero-thickness shell dragged through a bed at 0.5 m/s: no bead crosses it, finite, "
          "speed <= 3 x 0.5 m/s, energy minus tool work never rises",
          "[hard][tool][shell]") {
  const Aabb box{Vec3::Zero(), Vec3(24e-3, 6.3e-3, 20e-3)};
  auto m = toolBedModel(box);
  World w(m);
  scenes::latticeBed(w, 14, 6, 6, 0.49e-3, 1.05e-3, Vec3(1.3e-3, 0, 0), 0.01e-3, 0.0, 9);
  REQUIRE(w.resolveTimeStep().ok());
  // the sheet z = 0 of x in [-14, -0.2] mm turned about y by 90 degrees: the plane x = 0 for
  // z in [0.2, 14] mm, across the whole width (no way around it, 0.2 mm under it)
  ToolSpec s = scenes::toolSpecFrom(scenes::planeMesh(-14e-3, -0.2e-3, 0.0, 6.3e-3, 4, 3));
  s.name = "shell";
  s.orientation = yRot90();
  s.position = Vec3(0.6e-3, 0, 0);
  s.motion.kind = ToolMotionSpec::Kind::Ramp;
  s.motion.velocity = Vec3(0.5, 0, 0);
  s.motion.accelTime = 0.2e-3;
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  CHECK_FALSE(findTool(w, "shell").index < 0);
  CHECK(toolMeshReport(w, *t).find("open (two-sided shell)") != std::string::npos);
  std::size_t crossed = 0;
  ToolRun r = runWithWatchdog(w, 16000, [&](World& x) {
    const double sheet = toolPose(x, *t).position.x();
    const ParticleState& p = x.particles();
    for (std::size_t i = 0; i < p.size(); ++i) crossed += p.x[i] < sheet;
  });
  std::printf("shell: sheet at x = %.2f mm, %zu contacts, max speed %.3f m/s, rise %.3g of %.3g J, "
              "max overlap %.3f d, crossings %zu\n",
              1e3 * toolPose(w, *t).position.x(), toolContacts(w, *t).size(), r.maxSpeed,
              r.largestRise, r.scale, r.maxOverlap, crossed);
  REQUIRE(r.finite);
  CHECK(toolPose(w, *t).position.x() > 3.5e-3);
  CHECK(r.toolWork > 0.0);  // it pushed beads
  CHECK(crossed == 0);
  CHECK(r.maxSpeed <= 3.0 * 0.5);
  CHECK(r.largestRise <= 0.02 * r.scale);
}

TEST_CASE("beads pinched between the plate and the end wall (gap 0.8 d): finite, all inside the "
          "container and outside the plate, overlap < 0.5 d, speed <= K x plate speed, K the "
          "squeeze's elastic release over the plate speed",
          "[hard][tool][pinch]") {
  const double d = 1e-3, kn = 1e5;
  const Aabb box{Vec3::Zero(), Vec3(12e-3, 4.2e-3, 60e-3)};
  auto m = toolBedModel(box, kn);
  World w(m);
  scenes::latticeBed(w, 9, 4, 4, 0.49e-3, 1.05e-3, Vec3(1.6e-3, 0, 0), 0.01e-3, 0.0, 13);
  REQUIRE(w.resolveTimeStep().ok());
  // plate 1 mm thick, across the channel (0.1 mm from the side walls), 0.1 to 15 mm high;
  // at V = 1 m/s from x = 0.2 mm to a face 0.8 d from the end wall, then held there
  const double V = 1.0;
  ToolSpec s =
      scenes::toolSpecFrom(scenes::boxMesh(Vec3(0, 0.1e-3, 0.1e-3), Vec3(1e-3, 4.1e-3, 15e-3)));
  s.name = "plate";
  s.position = Vec3(0.2e-3, 0, 0);
  const double xEnd = box.hi.x() - 0.8 * d - 1e-3;
  const double travel = xEnd - s.position.x();
  s.motion.kind = ToolMotionSpec::Kind::Waypoints;
  s.motion.waypoints = {{0.0, s.position, Quat::Identity()}, {travel / V, Vec3(xEnd, 0, 0), Quat::Identity()}};
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  const int64_t moveSteps = int64_t(travel / V / w.dt()) + 1;
  std::size_t outside = 0, inPlate = 0;
  auto check = [&](World& x) {
    const double px = toolPose(x, *t).position.x();
    const ParticleState& p = x.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      outside += !box.contains(Vec3(p.x[i], p.y[i], p.z[i]));
      inPlate += p.x[i] > px && p.x[i] < px + 1e-3 && p.z[i] > 0.1e-3 && p.z[i] < 15e-3;
    }
  };
  ToolRun r = runWithWatchdog(w, moveSteps + 6000, check);
  // beads still in the gap at the end, pressed on both sides
  std::size_t pinched = 0;
  const ParticleState& p = w.particles();
  for (std::size_t i = 0; i < p.size(); ++i) pinched += p.x[i] > xEnd + 1e-3 && p.z[i] < 15e-3;
  std::printf("pinch: %lld steps, plate face at %.2f mm (gap %.2f d), %zu beads in the gap, max "
              "speed %.3f m/s, max overlap %.3f d, rise %.3g of %.3g J\n",
              (long long)w.stepCount(), 1e3 * (toolPose(w, *t).position.x() + 1e-3),
              (box.hi.x() - toolPose(w, *t).position.x() - 1e-3) / d, pinched, r.maxSpeed,
              r.maxOverlap, r.largestRise, r.scale);
  REQUIRE(r.finite);
  CHECK(toolPose(w, *t).position.x() == Approx(xEnd).epsilon(1e-9));
  std::printf("pinch: %zu samples outside the container, %zu inside the plate\n", outside, inPlate);
  CHECK(outside == 0);
  CHECK(inPlate == 0);
  // The speed bound, as a multiple K of the boundary speed V like every case here. A bead
  // struck by a moving boundary leaves at up to (1 + e) V: the other cases allow 3 V. A
  // prescribed plate is infinitely strong, though: two beads side by side in the closing gap
  // are squeezed until they escape upward, at the speed their stored overlap releases, set
  // by the contact stiffness and not by V. A bead pressed by two springs at overlap delta
  // leaves at most at delta sqrt(2 k_n / m), so K = delta_max sqrt(2 k_n / m_min) / V, with
  // delta_max the largest overlap seen (under 0.5 d: no bead passes another, the plate or
  // the wall). Here K is about 190; the measured speed is chaotic, 21-53 V across builds.
  // Energy creation is the energy-rise check below.
  CHECK(r.maxOverlap < 0.5);
  double mMin = INFINITY, rMax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mMin = std::min(mMin, 1.0 / p.invMass[i]);
    rMax = std::max(rMax, p.radius[i]);
  }
  // maxOverlap is over the diameter of the pair's smaller bead: at most 2 rMax
  const double K = r.maxOverlap * 2 * rMax * std::sqrt(2.0 * kn / mMin) / V;
  std::printf("pinch: max speed %.3g V, elastic release of the largest overlap K = %.3g V\n",
              r.maxSpeed / V, K);
  CHECK(r.maxSpeed <= K * V);
  CHECK(r.largestRise <= 0.02 * r.scale);
}

TEST_CASE("a floor of slivers and near-duplicate vertices welds to one sheet, and beads on its cracks and "
          "corners stay on it, at rest, and carry exactly their weight",
          "[hard][tool][mesh]") {
  // 10 x 10 quads of 1 mm, each with its own four corners moved by up to 1e-12 m (so no two
  // quads share a vertex: every edge is a crack), each split into three triangles around a
  // point 1e-9 m outside its lower edge, plus the sliver between that point and the edge
  ToolMeshData d;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e-12, 1e-12);
  const double h = 1e-3;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      const int32_t b = int32_t(d.vertices.size());
      auto corner = [&](double x, double y) { d.vertices.emplace_back(x + u(rng), y + u(rng), u(rng)); };
      corner(i * h, j * h);              // a
      corner((i + 1) * h, j * h);        // b
      corner((i + 1) * h, (j + 1) * h);  // c
      corner(i * h, (j + 1) * h);        // dd
      d.vertices.emplace_back((i + 0.5) * h, j * h - 1e-9, 0.0);  // e, just below edge ab
      const int32_t a = b, bb = b + 1, c = b + 2, dd = b + 3, e = b + 4;
      d.triangles.push_back({a, e, dd});
      d.triangles.push_back({e, bb, c});
      d.triangles.push_back({e, c, dd});
      d.triangles.push_back({a, bb, e});  // the sliver: 1 mm long, 1e-9 m wide
    }
  const Aabb box{Vec3(-1e-3, -1e-3, -5e-3), Vec3(11e-3, 11e-3, 10e-3)};
  auto m = toolBedModel(Aabb{}, 1e4);
  m->gravity = Vec3(0, 0, -1000.0);  // so the rest overlap m g / k_n is 0.27% of r
  World w(m);
  const double r = 0.4e-3;
  // on inner corners (four islands meet) and on the cracks between two quads, right over a
  // sliver's tip
  for (int j = 1; j < 10; j += 2)
    for (int i = 1; i < 10; i += 2) w.addParticle(Vec3(i * h, j * h, r + 0.02e-3), r, 0);
  for (int j = 2; j < 10; j += 2)
    for (int i = 0; i < 10; i += 2) w.addParticle(Vec3((i + 0.5) * h, j * h, r + 0.02e-3), r, 0);
  ToolSpec s = scenes::toolSpecFrom(d);
  s.name = "slivers";
  Result<ToolId> t = addTool(w, s);
  REQUIRE(t.ok());
  const std::string report = toolMeshReport(w, *t);
  INFO(report);
  CHECK(report.find("read 400 triangles, 500 vertices; welded to 221 vertices") != std::string::npos);
  CHECK(report.find("1 component(s)") != std::string::npos);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(20000).ok());
  const ParticleState& p = w.particles();
  REQUIRE(allFinite(p));
  // the overlap each bead rests at, relative to m g / k_n (one contact carrying its weight)
  double deepest = 0.0, shallowest = 1e300;
  double weight = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double mass = 1.0 / p.invMass[i];
    weight += mass * 1000.0;
    const double rel = (p.radius[i] - p.z[i]) / (mass * 1000.0 / 1e4);
    deepest = std::max(deepest, rel);
    shallowest = std::min(shallowest, rel);
  }
  const ToolWrench f = toolWrench(w, *t);
  std::printf("slivers: %zu contacts for %zu beads, load %.6g N of weight %.6g N, rest overlaps "
              "%.3g to %.3g of m g / k_n, max speed %.3g m/s\n",
              toolContacts(w, *t).size(), p.size(), -f.world.force.z(), weight, shallowest,
              deepest, maxSpeed(p));
  CHECK(-f.world.force.z() == Approx(weight).epsilon(1e-6));
  CHECK(maxSpeed(p) < 1e-6);
  // no crack or sliver lets a bead sink deeper than on a plane
  CHECK(deepest < 1.01);
  // Known limit (mesh_contact.hpp merges contact points within 1e-9 r): facets that are
  // coplanar only to within rounding (here 1e-12 m over 1 mm) each give a face contact to a
  // bead lying within r * (fold angle) of their shared edge, so a bead at rest exactly on an
  // edge or vertex shares its weight among 2 to 5 contacts and rests at 1/2 to 1/5 of the
  // overlap. Harmless for stability (a moving bead crosses that band in a step); this bounds it.
  CHECK(shallowest > 0.15);
}
