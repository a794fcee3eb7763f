// The cost of a plate-drag scene before it runs (the --estimate option): particles, steps,
// memory, and the projected wall time at the speed this machine measures on a short
// calibration run of the scene's own contact model.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <random>

#include "dem/world.hpp"
#include "run/scene_runner.hpp"
#include "study/plate_drag.hpp"

namespace dem {

namespace {

// Particle-steps per second of the scene's contact law (materials, effects, time step) on a
// block of about 4000 particles of the scene's sizes, on a cubic lattice one mean diameter
// apart (about as many neighbours and contacts per particle as a bed at rest).
double calibrate(const Model& scene, double dt) {
  auto m = std::make_shared<Model>(scene);
  m->tools.clear();
  m->walls.clear();
  m->effects.walls = m->effects.tools = false;
  m->effects.gravity = false;
  m->output = OutputSpec{};
  World w(m);
  const FallingBedSpec& f = scene.bed.falling;
  const double d = f.sizes.median();
  std::mt19937_64 rng(7);
  const int n = 16;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        w.addParticle(Vec3(i * d, j * d, k * d), 0.5 * f.sizes.sample(rng), f.material);
  if (!w.setTimeStep(dt)) return 0.0;
  w.step(20);  // warm up: lists, first rebuilds
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = 300;
  w.step(steps);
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
  const double rampDist = 0.5 * d.speed * d.rampTime;
  const double dragTime = d.relaxTime + d.rampTime + std::max(0.0, d.distance - rampDist) / d.speed;
  e.dragSteps = std::llround(dragTime / c->dt);
  const double runs = std::max<std::size_t>(1, cfg.sweep.size());
  e.particleSteps = double(e.particles) * double(e.prepareSteps + e.dragSteps) * runs;
  e.memoryBytes = c->memoryBytes;
  e.measuredParticleStepsPerSecond = calibrate(*cfg.model, c->dt);
  e.projectedSeconds = e.measuredParticleStepsPerSecond > 0.0
                           ? e.particleSteps / e.measuredParticleStepsPerSecond
                           : 0.0;
  return e;
}

}  // namespace dem
