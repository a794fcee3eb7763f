#pragma once
// How the hard-case tests run their scenes (scenes/bead_box.hpp) and judge them: the pass
// criteria (finite state, maximum speed, energy never rising), runs at 1 and 2 OpenMP
// threads, and a scratch folder.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "world/state_bytes.hpp"

namespace dem::hard {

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

}  // namespace dem::hard
