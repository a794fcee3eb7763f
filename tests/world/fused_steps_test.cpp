// World::step(n) begins each step of a call but its last inside the step before
// (world/step_pipeline.cpp): the next step's half-kick and drift in the forces' region, and
// where the list, plan and kernel allow it that step's pair forces too, in the same region
// (chained). It may do so only where no effect between the two steps looks at the particles
// (Effect::touchesParticlesAt). These tests run a scene with every kind of effect that runs
// between steps (a moving tool, the watchdog, the domain guard, the output files, effects of
// their own that read the particles now and then or never) in calls of many steps, and
// against it the same scene one step a call, which never fuses. Everything each effect saw,
// and every particle byte, must be the same: an effect that looked at the particles at a step
// it did not declare would see them half a step ahead.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <omp.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "analysis/domain_guard.hpp"
#include "analysis/watchdog.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "output/output_effect.hpp"
#include "scenes/falling_column.hpp"
#include "scenes/tool_meshes.hpp"
#include "tool/tool_effect.hpp"
#include "world/state_bytes.hpp"
#include "world/world_core.hpp"

using namespace dem;
namespace fs = std::filesystem;

namespace {

// Reads the particles at every `every`-th step's end, and says so.
class EveryNth : public Effect {
 public:
  explicit EveryNth(int64_t every) : every_(every) {}
  std::string name() const override { return "every_nth"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  bool touchesParticlesAt(const StepContext&, const StepEnd& end) const override {
    return end.step % every_ == 0;
  }
  void endOfStep(StepContext& ctx) override {
    WorldCore& w = coreOf(ctx);
    if (w.step % every_ != 0) return;
    double s = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
      s += w.particles.x[i] + w.particles.vz[i] + w.particles.wy[i] + w.particles.fz[i];
    seen.push_back(s);
  }
  std::vector<double> seen;

 private:
  int64_t every_;
};

// Reads only the tool's wrench and the watchdog's last energy, at every step's end.
class ToolLog : public Effect {
 public:
  ToolLog(const ToolEffect& tool, const Watchdog& dog) : tool_(tool), dog_(dog) {}
  std::string name() const override { return "tool_log"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  bool touchesParticlesAt(const StepContext&, const StepEnd&) const override { return false; }
  void endOfStep(StepContext&) override {
    const ToolWrench f = tool_.wrench();
    seen.push_back(f.world.force.z());
    seen.push_back(f.world.torque.x());
    seen.push_back(dog_.energy().total);
  }
  std::vector<double> seen;

 private:
  const ToolEffect& tool_;
  const Watchdog& dog_;
};

struct RecordedRun {
  std::unique_ptr<World> world;
  EveryNth* nth = nullptr;
  ToolLog* log = nullptr;
  Watchdog* dog = nullptr;
  DomainGuard* guard = nullptr;
  output::OutputEffect* out = nullptr;
};

constexpr int64_t kSteps = 1200;

// 2000 spheres falling in a 13 x 13 mm box onto each other, a plate pressing down on the
// column's top, and every effect between steps.
RecordedRun makeRecordedRun(const fs::path& dir) {
  auto base = scenes::fallingColumnModel();
  base->effects.tools = true;
  std::shared_ptr<const Model> m = base;
  RecordedRun s;
  s.world = std::make_unique<World>(m);
  World& w = *s.world;
  scenes::fillFallingColumn(w, 7, false);
  REQUIRE(w.resolveTimeStep().ok());
  // the plate: 1 mm thick, just above the column, moving down faster than the column falls
  ToolSpec plate;
  plate.name = "plate";
  plate.meshData = scenes::boxMesh(Vec3(1e-3, 1e-3, 0), Vec3(12e-3, 12e-3, 1e-3));
  plate.position = Vec3(0, 0, 23.3e-3);
  plate.material = 1;
  plate.motion.kind = ToolMotionSpec::Kind::Ramp;
  plate.motion.velocity = Vec3(0, 0, -3.0);
  plate.motion.accelTime = 0.2e-3;
  REQUIRE(addTool(w, plate).ok());
  const ToolEffect* tool = w.findEffect<ToolEffect>();
  REQUIRE(tool);
  auto nth = std::make_unique<EveryNth>(7);
  s.nth = nth.get();
  w.addEffect(std::move(nth));
  // the guard removes the column's top layer, above its box
  Aabb keep;
  keep.lo = Vec3(-1, -1, -1);
  keep.hi = Vec3(1, 1, 21e-3);
  auto guard = std::make_unique<DomainGuard>(keep, 103, 0);
  s.guard = guard.get();
  w.addEffect(std::move(guard));
  WatchdogOptions o;
  o.finiteEvery = 5;
  o.energyEvery = 60;
  o.energyTolerance = 10.0;  // (the plate feeds energy in; this test compares, never trips)
  auto dog = std::make_unique<Watchdog>(o);
  s.dog = dog.get();
  w.addEffect(std::move(dog));
  auto log = std::make_unique<ToolLog>(*tool, *s.dog);
  s.log = log.get();
  w.addEffect(std::move(log));
  fs::remove_all(dir);
  fs::create_directories(dir);
  OutputSpec os;
  os.directory = dir.string();
  os.seriesInterval = 37 * w.dt();
  os.vtuInterval = 400 * w.dt();
  auto out = std::make_unique<output::OutputEffect>(dir.string(), os);
  s.out = out.get();
  w.addEffect(std::move(out));
  REQUIRE(s.out->begin(w, w.stepCount() + kSteps).ok());
  return s;
}

std::string slurp(const fs::path& p) {
  auto t = io::readFile(p.string());
  REQUIRE(t.ok());
  return *t;
}

}  // namespace

TEST_CASE("a call's fused steps show every effect between steps the particles in step",
          "[world][determinism]") {
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  // (this process's own: other builds' tests run beside it)
  const std::string name =
      "dem_fused_steps_" + std::to_string(::getpid()) + "_" + std::to_string(threads);
  const fs::path root = fs::temp_directory_path() / name;
  RecordedRun fused = makeRecordedRun(root / "fused"), single = makeRecordedRun(root / "single");
  for (int64_t done = 0; done < kSteps; done += 300) REQUIRE(fused.world->step(300).ok());
  for (int64_t k = 0; k < kSteps; ++k) REQUIRE(single.world->step(1).ok());
  REQUIRE(fused.out->finish().ok());
  REQUIRE(single.out->finish().ok());
  omp_set_num_threads(saved);

  // the scene did what it is here for: the plate pressed, the guard removed, the dog checked
  const WorldCore& f = coreOf(*fused.world);
  CHECK(fused.guard->removed() > 0);
  CHECK(fused.dog->energy().checks >= kSteps / 60 - 2);  // (the removal restarts its reference)
  CHECK_FALSE(fused.dog->tripped());
  bool pressed = false;
  for (std::size_t k = 0; k < fused.log->seen.size(); k += 3)
    pressed = pressed || fused.log->seen[k] > 0.0;
  CHECK(pressed);
  // fused where no effect looked: a step fuses unless it is a call's last or its end is one
  // that an effect reads (every 7th, 5th, 37th, 60th, 103rd, 400th step here, and the first,
  // where the watchdog takes its energy reference)
  int64_t expected = 0;
  for (int64_t step = 1; step <= kSteps; ++step) {
    const bool last = step % 300 == 0;
    const bool looked = step == 1 || step % 7 == 0 || step % 5 == 0 || step % 37 == 0 || step % 60 == 0 ||
                        step % 103 == 0 || step % 400 == 0;
    if (!last && !looked) ++expected;
  }
  CHECK(f.pipeline().stepsBegunAhead == expected);
  CHECK(expected > kSteps / 2);
  CHECK(coreOf(*single.world).pipeline().stepsBegunAhead == 0);
  // and chained: a step chains when it and the step before both fuse, unless a rebuild, a
  // new plan or the other kernel variant comes between them (435 of 792 here)
  const int64_t chained = f.pipeline().stepsChained;
  INFO("chained " << chained << " of " << expected << " fused");
  CHECK(chained > expected / 4);
  CHECK(chained < expected);
  CHECK(coreOf(*single.world).pipeline().stepsChained == 0);

  // the same bytes, history, records and files
  const auto a = test::bytesBySlot(fused.world->particles()),
             b = test::bytesBySlot(single.world->particles());
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size()) == 0);
  CHECK(f.historyByIds() == coreOf(*single.world).historyByIds());
  CHECK(fused.log->seen == single.log->seen);
  CHECK(fused.nth->seen == single.nth->seen);
  CHECK(fused.nth->seen.size() == std::size_t(kSteps / 7));
  CHECK(fused.dog->energy().total == single.dog->energy().total);
  CHECK(fused.dog->energy().toolWork == single.dog->energy().toolWork);
  REQUIRE(fused.guard->records().size() == single.guard->records().size());
  for (std::size_t k = 0; k < fused.guard->records().size(); ++k) {
    CHECK(fused.guard->records()[k].id == single.guard->records()[k].id);
    CHECK(fused.guard->records()[k].position == single.guard->records()[k].position);
  }
  CHECK(slurp(root / "fused" / output::kSeriesFile) == slurp(root / "single" / output::kSeriesFile));
  CHECK(slurp(root / "fused" / output::snapshotName(2)) == slurp(root / "single" / output::snapshotName(2)));
  fs::remove_all(root);
}

namespace {

// Makes one particle's force NaN in the evaluation at the end of step `at` (its owned part,
// inside the pair forces' region), as a blow-up would.
class PoisonAt : public Effect {
 public:
  explicit PoisonAt(int64_t at) : at_(at) {}
  std::string name() const override { return "poison"; }
  uint32_t phases() const override { return kPhaseOwnedForces; }
  void addOwnedForces(StepContext& ctx, const OwnedParticles& own) override {
    WorldCore& w = coreOf(ctx);
    if (w.step + 1 == at_ && own.begin <= 0 && 0 < own.end)
      w.particles.fz[0] = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  int64_t at_;
};

}  // namespace

TEST_CASE("a state that stops being finite inside chained steps stops the call where one "
          "step a call stops", "[world][determinism]") {
  const int saved = omp_get_max_threads();
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  const auto model = scenes::fallingColumnModel();
  World chained(model), single(model);
  for (World* w : {&chained, &single}) {
    scenes::fillFallingColumn(*w, 7, false);
    REQUIRE(w->resolveTimeStep().ok());
    w->addEffect(std::make_unique<PoisonAt>(150));
  }
  const Status a = chained.step(300);
  Status b;
  for (int k = 0; k < 300 && b.ok(); ++k) b = single.step(1);
  omp_set_num_threads(saved);
  // the call ran in chains up to the poisoned step: 149 of its steps on this scene, less one
  // for each new plan the threads' paces may have asked for
  CHECK(coreOf(chained).pipeline().stepsChained >= 140);
  REQUIRE_FALSE(a.ok());
  REQUIRE_FALSE(b.ok());
  CHECK(a.error().message == b.error().message);
  CHECK(a.error().message.find("no longer finite at step 150") != std::string::npos);
  CHECK(chained.stepCount() == single.stepCount());
  CHECK(chained.stepCount() == 150);
}
