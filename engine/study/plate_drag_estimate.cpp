// The cost of a plate-drag scene before it runs (the --estimate option): particles, steps,
// memory, and the projected wall time at the speed this machine measures on a short
// calibration run of the scene's own contact model, plus its tool's (plate_drag_tool_cost.cpp).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "dem/run.hpp"
#include "dem/studies/plate_drag.hpp"

namespace dem {

namespace {

// Particle-steps per second of the scene's contact law (materials, effects, time step) on a
// block of about the scene's particle count (4,000 to 108,000) that is a bed at rest, as most
// of a dragged bed is at any time: particles of the scene's median size in square layers,
// each touching its four in-layer neighbours with an overlap of 1e-3 d (so Z = 4, as in a
// settled bed: the core benchmark's tile has 3.9-4.3) and the layers d/100 apart, so that
// the list also holds the pairs across them (3 list pairs and 2 contacts per particle, a
// settled bed 3.8 and 1.9-2.2). Four walls of the bed's own material press the outer
// particles with the same overlap, so every particle's forces cancel and the contacts last.
// No gravity (it would drag the layers along the walls), no tool. Its contacts neither open
// nor form, so it times the same problem in every run (tests/study/plate_drag_estimate_test).
// It is still lighter than a drag: no plate, no rebuilds, and a lattice's regular neighbours.
// Side by side in one sitting, real drags ran at 0.70-0.74 of its speed on the
// small scene (1.45e7 block, 1.06e7 drag on 1 thread; 2.6-2.8e7 and 1.9e7 on 2) and at 0.59
// on the medium scene (2.4e7, 1.4e7 on 2 threads); in a slower sitting the small scene's
// drag ran at 1.00 of it on 1 thread and 0.70 on 2 (bench/estimate_check.sh measures it).
// The block before it, a face-centred cubic lattice one largest diameter apart with every
// particle moving at the drag speed, collided, formed and broke contacts, so what it timed
// changed from run to run; a simple cubic lattice one median diameter apart overlapped the
// larger pairs by several percent of d and burst apart.
void calibrate(const Model& scene, const BedSizes& bed, double dt, PlateDragEstimate& e) {
  auto m = std::make_shared<Model>(scene);
  m->tools.clear();
  m->toolMeshes.clear();
  m->effects.tools = false;
  m->effects.gravity = false;
  const double d = bed.dMedian;
  const double pitch = d * (1.0 - 1e-3);  // in-layer spacing: overlap 1e-3 d
  const double layerGap = d * 1.01;       // across layers: in the list, not touching
  const int64_t target = std::clamp<int64_t>(bed.count, 4000, 108000);
  const int nxy = std::max(10, int(std::lround(std::cbrt(double(target)))));
  const int nz = std::max(2, int(std::lround(double(target) / (double(nxy) * nxy))));
  // walls through the outer particles' centres, moved out by r - 1e-3 d
  const double off = 0.5 * d - 1e-3 * d;
  const double hi = (nxy - 1) * pitch;
  m->walls.clear();
  auto wall = [&](const char* name, Vec3 point, Vec3 normal) {
    m->walls.push_back(Wall{name, point, normal, bed.material});
  };
  wall("x-", Vec3(-off, 0, 0), Vec3::UnitX());
  wall("x+", Vec3(hi + off, 0, 0), -Vec3::UnitX());
  wall("y-", Vec3(0, -off, 0), Vec3::UnitY());
  wall("y+", Vec3(0, hi + off, 0), -Vec3::UnitY());
  m->effects.walls = true;
  World w(m);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nxy; ++j)
      for (int i = 0; i < nxy; ++i)
        w.addParticle(Vec3(i * pitch, j * pitch, k * layerGap), 0.5 * d, bed.material,
                      Vec3::Zero());
  if (!w.setTimeStep(dt)) return;
  w.step(20);  // warm up: the list, the thread split
  e.calibrationParticles = int64_t(w.particleCount());
  e.calibrationContactsBefore = w.stats().contacts;
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = 300;
  for (int k = 0; k < steps; ++k) w.step(1);  // one call per step, as the drag does
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  e.calibrationContactsAfter = w.stats().contacts;
  e.measuredParticleStepsPerSecond = s > 0.0 ? double(w.particleCount()) * steps / s : 0.0;
}

}  // namespace

Result<PlateDragEstimate> estimatePlateDrag(const PlateDragConfig& cfg, int threads,
                                            const std::string& bedDir) {
  if (threads > 0) omp_set_num_threads(threads);
  auto c = estimateCost(cfg.scene);
  if (!c) return c.error();
  PlateDragEstimate e;
  const PlateDragSpec& d = cfg.drag;
  e.particles = c->particles;
  e.dt = c->dt;
  e.prepareSteps = c->prepareStepsMax;
  e.bed = c->sizes;
  double runs = double(std::max<std::size_t>(1, cfg.sweep.size()));
  if (!bedDir.empty()) {  // a prepared bed: its particles, nothing to prepare, one drag
    const std::string json = (std::filesystem::path(bedDir) / "bed.json").string();
    auto t = io::readFile(json);
    if (!t) return t.error();
    const double n = io::jsonNumber(*t, "particles");
    if (!(n > 0.0)) return Error{json + ": particles: expected the prepared bed's particle count"};
    c->memoryBytes *= n / double(std::max<int64_t>(1, e.particles));
    e.particles = int64_t(n);
    e.prepareSteps = 0;
    runs = 1.0;
  }
  const double rampDist = 0.5 * d.speed * d.rampTime;
  const double dragTime = d.relaxTime + d.rampTime + std::max(0.0, d.distance - rampDist) / d.speed;
  e.dragSteps = std::llround(dragTime / c->dt);
  e.particleSteps = double(e.particles) * double(e.prepareSteps + e.dragSteps) * runs;
  e.memoryBytes = c->memoryBytes;
  calibrate(*cfg.scene.model, c->sizes, c->dt, e);
  e.projectedSeconds = e.measuredParticleStepsPerSecond > 0.0
                           ? e.particleSteps / e.measuredParticleStepsPerSecond
                           : 0.0;
  // the tool, on its own mesh: every drag step pays it
  e.tool = estimateToolCost(*cfg.scene.model, d, c->sizes, c->dt);
  e.toolSeconds = e.tool.secondsPerStep * double(e.dragSteps) * runs;
  e.projectedSeconds += e.toolSeconds;
  return e;
}

}  // namespace dem
