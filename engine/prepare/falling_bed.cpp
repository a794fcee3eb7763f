#include "prepare/falling_bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

namespace dem {

Status insertRandomParticles(World& w, const FallingBedSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double dMax = spec.sizes.maxDiameter();
  const Vec3 lo = spec.region.lo, hi = spec.region.hi;
  // a hash grid of placed spheres, cells one largest diameter wide
  const double cell = dMax;
  auto key = [&](int x, int y, int z) {
    return (int64_t(x) * 73856093) ^ (int64_t(y) * 19349663) ^ (int64_t(z) * 83492791);
  };
  std::unordered_map<int64_t, std::vector<int32_t>> bins;
  std::vector<Vec3> placed;
  std::vector<double> radii;
  placed.reserve(spec.count);
  radii.reserve(spec.count);
  const int kAttempts = 200;
  for (int64_t n = 0; n < spec.count; ++n) {
    const double r = 0.5 * spec.sizes.sample(rng);
    bool ok = false;
    Vec3 x;
    for (int a = 0; a < kAttempts && !ok; ++a) {
      for (int c = 0; c < 3; ++c) x[c] = lo[c] + r + u01(rng) * (hi[c] - lo[c] - 2.0 * r);
      const int cx = int(std::floor(x.x() / cell)), cy = int(std::floor(x.y() / cell)),
                cz = int(std::floor(x.z() / cell));
      ok = true;
      for (int dz = -1; dz <= 1 && ok; ++dz)
        for (int dy = -1; dy <= 1 && ok; ++dy)
          for (int dx = -1; dx <= 1 && ok; ++dx) {
            auto it = bins.find(key(cx + dx, cy + dy, cz + dz));
            if (it == bins.end()) continue;
            for (int32_t j : it->second)
              if ((placed[j] - x).squaredNorm() < (r + radii[j]) * (r + radii[j])) {
                ok = false;
                break;
              }
          }
    }
    if (!ok) {
      const double vol = spec.region.size().prod();
      return Error{"bed: could place only " + std::to_string(n) + " of " +
                   std::to_string(spec.count) +
                   " particles without overlap in the insertion region (" +
                   std::to_string(vol * 1e6) +
                   " cm^3); make the region taller or the count smaller (random insertion "
                   "fills at most about 30% of a region's volume)"};
    }
    bins[key(int(std::floor(x.x() / cell)), int(std::floor(x.y() / cell)),
             int(std::floor(x.z() / cell)))]
        .push_back(int32_t(placed.size()));
    placed.push_back(x);
    radii.push_back(r);
  }
  // velocities: random direction, magnitude uniform in [0, initialSpeed]
  std::normal_distribution<double> g01(0.0, 1.0);
  for (std::size_t k = 0; k < placed.size(); ++k) {
    Vec3 dir(g01(rng), g01(rng), g01(rng));
    dir.normalize();
    w.addParticle(placed[k], radii[k], spec.material, dir * (u01(rng) * spec.initialSpeed));
  }
  return {};
}

namespace {

double kineticPerParticle(const World& w) {
  const WorldStats s = w.stats();
  return s.particles ? (s.kineticTranslational + s.kineticRotational) / double(s.particles) : 0.0;
}

// Steps until the kinetic energy per particle is below the threshold (after at least
// minTime), or tMax. Returns the simulated time spent and whether the threshold was reached.
Result<std::pair<double, bool>> runUntilQuiet(World& w, const char* phase, double minTime,
                                              double tMax, double threshold,
                                              const BedProgress& progress) {
  const double t0 = w.time();
  const int64_t chunk = std::max<int64_t>(1, int64_t(std::ceil(2e-3 / w.dt())));  // ~2 ms
  double ke = kineticPerParticle(w);
  for (;;) {
    const double t = w.time() - t0;
    if (t >= minTime && ke < threshold) return std::make_pair(t, true);
    if (t >= tMax) return std::make_pair(t, false);
    Status s = w.step(chunk);
    if (!s) return s.error();
    ke = kineticPerParticle(w);
    if (progress) progress(phase, w.time() - t0, tMax, ke);
  }
}

}  // namespace

Result<BedReport> prepareFallingBed(World& w, const FallingBedSpec& spec,
                                    const BedProgress& progress) {
  Status ins = insertRandomParticles(w, spec);
  if (!ins) return ins.error();
  Status ts = w.resolveTimeStep();
  if (!ts) return ts.error();
  BedReport rep;
  rep.particles = int64_t(w.particleCount());
  // fall and settle with the packing friction
  w.setFriction(spec.muS0, spec.muR0);
  auto a = runUntilQuiet(w, "settle", spec.settleTime, std::max(spec.settleTime, spec.maxRelaxTime),
                         spec.relaxKinetic, progress);
  if (!a) return a.error();
  rep.settleTime = a->first;
  // switch to the run friction and relax. The bed is quiet at the switch, so relaxation
  // lasts at least the time a grain that loses support needs to fall one largest diameter,
  // sqrt(2 d / g); otherwise the first check would end it before any contact could slip.
  w.restoreFriction();
  const double g = w.model().effects.gravity ? w.model().gravity.norm() : 0.0;
  const double minRelax =
      std::min(spec.maxRelaxTime, g > 0.0 ? std::sqrt(2.0 * spec.sizes.maxDiameter() / g) : 0.0);
  auto b = runUntilQuiet(w, "relax", minRelax, spec.maxRelaxTime, spec.relaxKinetic, progress);
  if (!b) return b.error();
  rep.relaxTime = b->first;
  rep.settled = a->second && b->second;
  rep.kineticPerParticle = kineticPerParticle(w);
  return rep;
}

}  // namespace dem
