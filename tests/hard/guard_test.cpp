// Runtime guards: the Watchdog trips on non-finite state, on energy growth and on speed, with a
// message naming the step, the particle or contact and the likely cause, writes a loadable
// checkpoint and leaves earlier files untouched; it stays quiet on healthy runs. The domain
// guard removes and counts a particle that leaves the box, warns, and changes nothing else.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "analysis/domain_guard.hpp"
#include "analysis/watchdog.hpp"
#include "dem/tool.hpp"
#include "hard/hard_runs.hpp"
#include "io/binary_io.hpp"
#include "scenes/bead_box.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"

using namespace dem;
using namespace dem::hard;

namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Watchdog* addWatchdog(World& w, const WatchdogOptions& o) {
  auto d = std::make_unique<Watchdog>(o);
  Watchdog* p = d.get();
  w.addEffect(std::move(d));
  return p;
}

// two beads of radius 0.5 mm touching with a 2% overlap, no gravity, no walls
std::shared_ptr<Model> pairModel() {
  auto m = scenes::beadModel(1e5, 0.9, Aabb{});
  m->effects.gravity = false;
  m->gravity = Vec3::Zero();
  return m;
}

}  // namespace

TEST_CASE("a step three times the stability limit trips the energy watchdog, naming the step, "
          "the contact and the cause, with a loadable checkpoint, and earlier files are untouched",
          "[hard][watchdog]") {
  const std::string dir = scratch("watchdog_energy");
  const std::string earlier = dir + "/run.ckpt", trip = dir + "/trip.ckpt";
  std::filesystem::remove(trip);
  // a small bed in a box: contacts keep forming, so an unstable step keeps pumping energy in
  const Aabb box{Vec3::Zero(), Vec3(4.2e-3, 4.2e-3, 10e-3)};
  auto m = scenes::beadModel(1e5, 0.9, box);
  World w(m);
  scenes::latticeBed(w, 4, 4, 2, 0.49e-3, 1.05e-3, Vec3::Zero(), 0.01e-3, 0.1, 17);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.saveCheckpoint(earlier).ok());
  const auto before = io::readFile(earlier);
  REQUIRE(before.ok());
  WatchdogOptions o;
  o.energyEvery = 5;
  o.checkpointPath = trip;
  Watchdog* dog = addWatchdog(w, o);
  // setTimeStep refuses it, so the test forces it past the check
  CHECK_FALSE(w.setTimeStep(3.0 * w.stableStepLimit()).ok());
  REQUIRE(w.setTimeStepUnchecked(3.0 * w.stableStepLimit()).ok());
  const Status s = stepWatched(w, 100000, *dog);
  REQUIRE_FALSE(s.ok());
  const std::string& msg = s.error().message;
  INFO(msg);
  std::printf("energy trip after %lld steps: %s\n", (long long)w.stepCount(), msg.c_str());
  CHECK(dog->tripped());
  CHECK(w.stepCount() < 200);  // geometric growth: caught within a few checks
  CHECK(w.stepCount() % 5 == 0);  // stopped on the check step that saw it
  CHECK(has(msg, "watchdog: step " + std::to_string(w.stepCount())));
  CHECK(has(msg, "the total energy rose"));
  CHECK(has(msg, "fastest particle"));
  CHECK(has(msg, "likely cause: step too large for the stiffness"));
  CHECK(has(msg, "checkpoint written to " + trip));
  // the earlier checkpoint is byte for byte what it was; the trip checkpoint loads
  CHECK(io::readFile(earlier).value() == before.value());
  Result<World> back = World::loadCheckpoint(m, trip, [&](World& x) { addWatchdog(x, o); });
  INFO((back ? std::string() : back.error().message));
  REQUIRE(back.ok());
  CHECK(back->stepCount() == w.stepCount());
  CHECK(test::bytesById(back->particles()) == test::bytesById(w.particles()));
}

TEST_CASE("a non-finite spin trips the finite-state watchdog at once, naming the particle",
          "[hard][watchdog]") {
  auto m = pairModel();
  World w(m);
  w.addParticle(Vec3(0, 0, 0), 0.5e-3, 0);
  w.addParticle(Vec3(5e-3, 0, 0), 0.5e-3, 0);
  REQUIRE(w.resolveTimeStep().ok());
  Watchdog* dog = addWatchdog(w, {});
  REQUIRE(stepWatched(w, 10, *dog).ok());
  w.editParticles().wy[test::slotOf(w.particles(), 1)] = std::numeric_limits<double>::infinity();
  const Status s = stepWatched(w, 10, *dog);
  REQUIRE_FALSE(s.ok());
  INFO(s.error().message);
  CHECK(w.stepCount() == 11);
  CHECK(has(s.error().message, "step 11"));
  CHECK(has(s.error().message, "particle 1 has a non-finite spin"));
}

TEST_CASE("non-finite positions stop the run with the particle named and no checkpoint written",
          "[hard][watchdog]") {
  const std::string dir = scratch("watchdog_nan");
  const std::string trip = dir + "/trip.ckpt";
  std::filesystem::remove(trip);
  auto m = pairModel();
  World w(m);
  w.addParticle(Vec3(0, 0, 0), 0.5e-3, 0);
  w.addParticle(Vec3(5e-3, 0, 0), 0.5e-3, 0);
  REQUIRE(w.resolveTimeStep().ok());
  WatchdogOptions o;
  o.finiteEvery = 50;  // so World::step sees it first
  o.checkpointPath = trip;
  Watchdog* dog = addWatchdog(w, o);
  REQUIRE(stepWatched(w, 10, *dog).ok());
  w.editParticles().vx[test::slotOf(w.particles(), 1)] = std::nan("");
  const Status s = stepWatched(w, 100, *dog);
  REQUIRE_FALSE(s.ok());
  INFO(s.error().message);
  CHECK(has(s.error().message, "no longer finite"));
  CHECK(has(s.error().message, "first non-finite particle: id 1"));
  CHECK(has(s.error().message, "no checkpoint written"));
  CHECK_FALSE(std::filesystem::exists(trip));
}

TEST_CASE("overlapping insertion trips the speed watchdog with 'overlap on insertion'",
          "[hard][watchdog]") {
  auto m = pairModel();
  World w(m);
  w.addParticle(Vec3(0, 0, 0), 0.5e-3, 0);
  w.addParticle(Vec3(0.6e-3, 0, 0), 0.5e-3, 0);  // overlap 0.4 d
  REQUIRE(w.resolveTimeStep().ok());
  WatchdogOptions o;
  o.maxSpeed = 1.0;
  Watchdog* dog = addWatchdog(w, o);
  const Status s = stepWatched(w, 10000, *dog);
  REQUIRE_FALSE(s.ok());
  INFO(s.error().message);
  CHECK(has(s.error().message, "above the limit 1 m/s"));
  CHECK(has(s.error().message, "likely cause: overlap on insertion"));
  CHECK(has(s.error().message, "overlaps up to 39.5"));
  CHECK(w.stepCount() < 100);
}

TEST_CASE("a tool far above its safe speed trips the speed watchdog with 'a tool too fast'",
          "[hard][watchdog][tool]") {
  auto m = pairModel();
  m->effects.tools = true;
  World w(m);
  w.addParticle(Vec3(0, 0, 0), 0.5e-3, 0);
  REQUIRE(w.resolveTimeStep().ok());
  ToolSpec s =
      scenes::toolSpecFrom(scenes::boxMesh(Vec3(-1e-3, -2e-3, -2e-3), Vec3(0, 2e-3, 2e-3)));
  s.name = "bucket";
  s.position = Vec3(-0.6e-3, 0, 0);
  s.motion.kind = ToolMotionSpec::Kind::Ramp;
  s.motion.velocity = Vec3(400.0, 0, 0);
  REQUIRE(addTool(w, s).ok());
  WatchdogOptions o;
  o.maxSpeed = 50.0;
  Watchdog* dog = addWatchdog(w, o);
  const Status st = stepWatched(w, 1000, *dog);
  REQUIRE_FALSE(st.ok());
  INFO(st.error().message);
  CHECK(has(st.error().message, "particle 0 moves at"));
  CHECK(has(st.error().message, "likely cause: a tool too fast: tool 'bucket' moves 400 m/s"));
}

TEST_CASE("the watchdog stays quiet on a settling bed, and a bad checkpoint path is reported",
          "[hard][watchdog]") {
  const Aabb box{Vec3::Zero(), Vec3(8.4e-3, 8.4e-3, 20e-3)};
  auto m = scenes::beadModel(1e5, 0.5, box);
  World w(m);
  scenes::latticeBed(w, 8, 8, 6, 0.49e-3, 1.05e-3, Vec3::Zero(), 0.01e-3, 0.3, 21);
  REQUIRE(w.resolveTimeStep().ok());
  WatchdogOptions o;
  o.energyEvery = 50;
  o.checkpointPath = "/nonexistent-dir/trip.ckpt";
  Watchdog* dog = addWatchdog(w, o);
  const Status s = stepWatched(w, 5000, *dog);
  INFO((s ? std::string() : s.error().message));
  CHECK(s.ok());
  CHECK(dog->energy().checks == 100);
  CHECK(dog->energy().total < dog->energy().lowest + 1e-3 * dog->energy().scale);
  // the same bed with its step forced far too large: the trip cannot write, and says so
  REQUIRE(w.setTimeStepUnchecked(4.0 * w.stableStepLimit()).ok());
  const Status bad = stepWatched(w, 5000, *dog);
  REQUIRE_FALSE(bad.ok());
  INFO(bad.error().message);
  CHECK(has(bad.error().message, "the checkpoint could not be written"));
}

TEST_CASE("a bead that leaves the domain is removed, counted and reported, and the others go on bit "
          "for bit as if it had never been there",
          "[hard][domain]") {
  const Aabb box{Vec3::Zero(), Vec3(6.3e-3, 6.3e-3, 10e-3)};
  auto m = scenes::beadModel(1e5, 0.5, box, 0.3, 0.03, true);  // open top
  auto build = [&](bool shooter) {
    World w(m);
    scenes::latticeBed(w, 6, 6, 3, 0.49e-3, 1.05e-3, Vec3::Zero(), 0.01e-3, 0.05, 31);
    // the shooter: above the bed, straight up at 3 m/s; it never touches anyone
    if (shooter) w.addParticle(Vec3(3e-3, 3e-3, 8e-3), 0.4e-3, 0, Vec3(0, 0, 3.0));
    REQUIRE(w.resolveTimeStep().ok());
    REQUIRE(w.setTimeStep(2e-7).ok());  // the shooter's smaller mass changes the auto step
    return w;
  };
  World with = build(true), without = build(false);
  Aabb domain = box;
  domain.hi.z() = 12e-3;
  auto guard = std::make_unique<DomainGuard>(domain, 50);
  DomainGuard* g = guard.get();
  with.addEffect(std::move(guard));
  without.addEffect(std::make_unique<DomainGuard>(domain, 50));
  REQUIRE(with.step(10000).ok());
  REQUIRE(without.step(10000).ok());
  REQUIRE(g->removed() == 1);
  REQUIRE(g->records().size() == 1);
  const RemovedParticle& r = g->records()[0];
  CHECK(r.id == 108);
  CHECK(r.position.z() > 12e-3);
  CHECK(r.step % 50 == 0);
  REQUIRE(g->warnings().size() == 1);
  INFO(g->warnings()[0]);
  CHECK(has(g->warnings()[0], "particle 108 left the domain"));
  CHECK(with.particleCount() == 108);
  CHECK(test::bytesById(with.particles()) == test::bytesById(without.particles()));
  // the count survives a checkpoint
  const std::string file = scratch("domain") + "/guard.ckpt";
  REQUIRE(with.saveCheckpoint(file).ok());
  DomainGuard* g2 = nullptr;
  Result<World> back = World::loadCheckpoint(m, file, [&](World& x) {
    auto d = std::make_unique<DomainGuard>(domain, 50);
    g2 = d.get();
    x.addEffect(std::move(d));
  });
  REQUIRE(back.ok());
  CHECK(g2->removed() == 1);
}

TEST_CASE("without a domain guard a far stray particle widens every grid cell (the cost a "
          "guard avoids)",
          "[hard][domain]") {
  auto m = pairModel();
  World w(m);
  scenes::latticeBed(w, 10, 10, 10, 0.49e-3, 1.05e-3, Vec3::Zero(), 0.0, 0.0, 1);
  w.addParticle(Vec3(0, 0, 1000.0), 0.5e-3, 0);
  REQUIRE(w.resolveTimeStep().ok());
  REQUIRE(w.step(1).ok());
  const double wide = w.neighborStats().cell;
  w.addEffect(std::make_unique<DomainGuard>(Aabb{Vec3::Constant(-1), Vec3::Constant(1)}, 1));
  REQUIRE(w.step(2).ok());
  const double normal = w.neighborStats().cell;
  std::printf("domain: grid cell %.3g m with a particle at 1 km, %.3g m after the guard removed it\n",
              wide, normal);
  CHECK(w.particleCount() == 1000);
  CHECK(wide > 100.0 * normal);
  CHECK(normal < 1.5 * (2 * 0.49e-3 + w.neighborStats().skin));
}
