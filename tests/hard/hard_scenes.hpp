#pragma once
// Helpers for the hard-case tests: code-built boxes of glass beads, lattice beds, the
// pass criteria (finite state, maximum speed, energy never rising), runs at 1 and 2 OpenMP
// threads, and a scratch folder.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/world.hpp"
#include "world/physics_scenes.hpp"

namespace dem::hard {

constexpr double kRho = 2610.0;  // glass, kg/m^3

// Materials 0 glass (particles), 1 steel (walls and tools); every effect on except tools,
// which the tool tests switch on. A box of six walls when `box` is non-empty.
inline std::shared_ptr<Model> beadModel(double kn, double e, const Aabb& box, double muS = 0.3,
                                        double muR = 0.03, bool openTop = false) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", kRho});
  const int s = m->materials.add({"steel", 0.0});
  m->materials.setPair(g, g, test::pairParams(kn, 0.25 * kn, e, muS, muR));
  m->materials.setPair(g, s, test::pairParams(kn, 0.25 * kn, e, muS, muR));
  EffectSet& fx = m->effects;
  fx.gravity = fx.rotation = fx.friction = fx.rolling = true;
  m->gravity = Vec3(0, 0, -9.81);
  if (box.size().norm() > 0.0) {
    fx.walls = true;
    test::addBoxWalls(*m, box, s);
    if (openTop) m->walls.pop_back();  // no z+ wall
  }
  m->timeStep.fractionOfContactTime = 0.05;
  m->sourceFile = "<hard test>";
  return m;
}

// nx * ny * nz beads of radius r (times 1 +- sizeJitter) on a cubic lattice of `spacing`
// starting at lo + spacing/2, each displaced by up to `jitter` and given a random velocity
// of up to v0 per component. Returns the number added.
inline int latticeBed(World& w, int nx, int ny, int nz, double r, double spacing, const Vec3& lo,
                      double jitter, double v0, uint64_t seed, double sizeJitter = 0.05) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x = lo + (Vec3(i, j, k) + Vec3::Constant(0.5)) * spacing +
                       jitter * Vec3(u(rng), u(rng), u(rng));
        w.addParticle(x, r * (1.0 + sizeJitter * u(rng)), 0, v0 * Vec3(u(rng), u(rng), u(rng)));
        ++n;
      }
  return n;
}

inline bool allFinite(const ParticleState& p) {
  for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx,
                        &p.fy, &p.fz})
    for (double v : *a)
      if (!std::isfinite(v)) return false;
  return true;
}

inline double maxSpeed(const ParticleState& p) {
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return std::sqrt(v2);
}

// kinetic (translation and spin) + gravitational + elastic, J
inline double totalEnergy(const World& w) {
  const WorldStats s = w.stats();
  return s.kineticTranslational + s.kineticRotational + s.potentialGravity + s.elasticContact;
}

// What one run of a hard case measured, sampled every `every` steps.
struct Trace {
  bool finite = true;
  double maxSpeed = 0.0;      // m/s, over the samples
  double largestRise = 0.0;   // J: the largest E - min(E before), over the samples
  double energyScale = 0.0;   // J: the largest kinetic + elastic energy seen
  double firstEnergy = 0.0, lastEnergy = 0.0;
  std::vector<unsigned char> bytes;  // particle arrays by id at the end
};

// Steps `steps` in chunks of `every`, measuring after each chunk; `beforeChunk` may drive a
// tool. Stops early on an error (finite = false then).
inline Trace runTraced(World& w, int64_t steps, int64_t every,
                       const std::function<void(World&)>& beforeChunk = {}) {
  Trace t;
  double lowest = totalEnergy(w);
  t.firstEnergy = lowest;
  for (int64_t done = 0; done < steps; done += every) {
    if (beforeChunk) beforeChunk(w);
    if (!w.step(std::min(every, steps - done)).ok() || !allFinite(w.particles())) {
      t.finite = false;
      return t;
    }
    const WorldStats s = w.stats();
    const double e = s.kineticTranslational + s.kineticRotational + s.potentialGravity + s.elasticContact;
    t.energyScale = std::max(t.energyScale, s.kineticTranslational + s.kineticRotational + s.elasticContact);
    t.largestRise = std::max(t.largestRise, e - lowest);
    lowest = std::min(lowest, e);
    t.maxSpeed = std::max(t.maxSpeed, s.maxSpeed);
    t.lastEnergy = e;
  }
  t.bytes = test::bytesById(w.particles());
  return t;
}

// Runs `body` with 1 and then 2 OpenMP threads, restoring the thread count after.
template <class F>
auto atThreads(int threads, F&& body) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto r = body();
  omp_set_num_threads(saved);
  return r;
}

inline std::string scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(DEM_BINARY_DIR) / "hard_test_files" / name;
  std::filesystem::create_directories(p);
  return p.string();
}

inline double beadMass(double r) { return 4.0 / 3.0 * M_PI * r * r * r * kRho; }

}  // namespace dem::hard
