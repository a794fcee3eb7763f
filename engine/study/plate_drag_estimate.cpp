// The cost of a plate-drag scene before it runs (the --estimate option): particles, steps,
// memory, and the projected wall time at the speed this machine measures on a short
// calibration run of the scene's own contact model.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "dem/world.hpp"
#include "run/scene_runner.hpp"
#include "study/plate_drag.hpp"

namespace dem {

namespace {

// Particle-steps per second of the scene's contact law (materials, effects, time step) on a
// block as large as the scene (4,000 to 108,000 particles) of its sizes on a face-centred
// cubic lattice whose nearest neighbours are one largest diameter apart (twelve neighbours each, as many as in a dense
// random packing, and nothing overlapping), every particle moving at the drag speed in a
// random direction: they collide, form and break contacts and move the lists to rebuilds, as
// the flowing part of a dragged bed does. It does not see the tool, the walls or gravity.
// (Earlier blocks: a simple cubic lattice one median diameter apart overlapped the larger
// pairs by several percent of d, burst apart and rebuilt its lists every step; a simple cubic
// lattice one largest diameter apart had half the neighbours of a bed and measured up to
// ten times a real drag's speed.)
double calibrate(const Model& scene, double dt, double speed) {
  auto m = std::make_shared<Model>(scene);
  m->tools.clear();
  m->walls.clear();
  m->effects.walls = m->effects.tools = false;
  m->effects.gravity = false;
  m->output = OutputSpec{};
  World w(m);
  const FallingBedSpec& f = scene.bed.falling;
  const double a = f.sizes.maxDiameter() * std::sqrt(2.0);  // the cubic cell
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  auto add = [&](const Vec3& x) {
    const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();
    w.addParticle(x, 0.5 * f.sizes.sample(rng), f.material, speed * u);
  };
  // as many particles as the scene, up to about 1e5: a bed larger than the caches runs
  // slower per particle than one inside them (the core benchmark: 86 ns per particle-step at
  // 1e4, 123 at 1e5). For the 90,000-particle medium scene on 2 threads a 4,000-particle
  // block measured 2.83e7 particle-steps/s, this one 2.18e7; its drag runs at 1.0e7. The cap
  // keeps the calibration to a few seconds (a 1e6 bed costs another 1.2-1.4x per step).
  const double target = std::clamp(double(scene.bed.falling.count), 4000.0, 108000.0);
  const int n = std::max(10, int(std::lround(std::cbrt(target / 4.0))));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 o(i * a, j * a, k * a);
        add(o);
        add(o + Vec3(0.5 * a, 0.5 * a, 0.0));
        add(o + Vec3(0.5 * a, 0.0, 0.5 * a));
        add(o + Vec3(0.0, 0.5 * a, 0.5 * a));
      }
  if (!w.setTimeStep(dt)) return 0.0;
  w.step(20);  // warm up: lists, first rebuilds
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = 300;
  for (int k = 0; k < steps; ++k) w.step(1);  // one call per step, as the drag does
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s > 0.0 ? double(w.particleCount()) * steps / s : 0.0;
}

}  // namespace

Result<PlateDragEstimate> estimatePlateDrag(const PlateDragConfig& cfg, int threads) {
  if (threads > 0) omp_set_num_threads(threads);
  auto c = estimateCost(*cfg.model);
  if (!c) return c.error();
  PlateDragEstimate e;
  const PlateDragSpec& d = cfg.drag;
  e.particles = c->particles;
  e.dt = c->dt;
  e.prepareSteps = c->prepareStepsMax;
  // A bed read from a file: its particles, and so the step, are unknown until the file is
  // read (estimateCost leaves them 0), and there is no size distribution to calibrate on.
  if (cfg.model->bed.source != BedSpec::Source::Falling || !(c->dt > 0.0)) {
    e.available = false;
    e.unavailableWhy = "the bed is read from a file, so its particles and time step are known "
                       "only once the file is read";
    return e;
  }
  const double rampDist = 0.5 * d.speed * d.rampTime;
  const double dragTime = d.relaxTime + d.rampTime + std::max(0.0, d.distance - rampDist) / d.speed;
  e.dragSteps = std::llround(dragTime / c->dt);
  const double runs = std::max<std::size_t>(1, cfg.sweep.size());
  e.particleSteps = double(e.particles) * double(e.prepareSteps + e.dragSteps) * runs;
  e.memoryBytes = c->memoryBytes;
  e.measuredParticleStepsPerSecond = calibrate(*cfg.model, c->dt, cfg.drag.speed);
  e.projectedSeconds = e.measuredParticleStepsPerSecond > 0.0
                           ? e.particleSteps / e.measuredParticleStepsPerSecond
                           : 0.0;
  return e;
}

}  // namespace dem
