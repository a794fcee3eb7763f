#include "dem/bed.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

#include "dem/stop_request.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"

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
  // a particle that finds no room in this many tries ends the insertion with an error (a
  // success uses fewer, so raising it changes no bed that could be made before)
  const int kAttempts = 2000;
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

// Where a preparation is: its phase, when the phase began (world time) and, in the relax
// phase, how the settle phase ended. Saved beside the world's checkpoint.
struct PrepState {
  std::string phase = "settle";
  double phaseStart = 0.0;
  double settleTime = 0.0;
  bool settleQuiet = false;
  int layer = 0;  // the batch being poured (spec.layers > 1)
};

std::string jsonPath(const BedCheckpoints& c) { return c.path + ".json"; }

Status saveState(const World& w, const BedCheckpoints& c, const PrepState& st) {
  if (Status s = w.saveCheckpoint(c.path); !s) return s;
  io::JsonWriter j;
  j.string("bed_fingerprint", c.fingerprint);
  j.string("phase", st.phase);
  j.integer("layer", st.layer);
  j.number("phase_start_s", st.phaseStart);
  j.number("settle_time_s", st.settleTime);
  j.boolean("settle_quiet", st.settleQuiet);
  j.number("time_s", w.time());
  j.integer("step", w.stepCount());
  return io::writeFileAtomic(jsonPath(c), j.text());
}

// The saved preparation at c.path when it belongs to this bed; nothing otherwise (a stale or
// foreign checkpoint is not an error: the preparation starts over and overwrites it).
std::optional<PrepState> readState(const BedCheckpoints& c) {
  std::error_code ec;
  if (!std::filesystem::exists(c.path, ec) || !std::filesystem::exists(jsonPath(c), ec))
    return std::nullopt;
  auto text = io::readFile(jsonPath(c));
  if (!text) return std::nullopt;
  std::string fp, phase, quiet;
  if (!io::jsonValue(*text, "bed_fingerprint", fp) || fp != c.fingerprint) return std::nullopt;
  if (!io::jsonValue(*text, "phase", phase) || (phase != "settle" && phase != "relax"))
    return std::nullopt;
  PrepState st;
  st.phase = phase;
  st.layer = int(io::jsonNumber(*text, "layer"));
  st.phaseStart = io::jsonNumber(*text, "phase_start_s");
  st.settleTime = io::jsonNumber(*text, "settle_time_s");
  st.settleQuiet = io::jsonValue(*text, "settle_quiet", quiet) && quiet == "true";
  return st;
}

// Steps until the kinetic energy per particle is below the threshold (after at least
// minTime), or tMax, counted from the phase's start (st.phaseStart, which a resumed phase
// keeps). Returns the simulated time spent in the phase and whether the threshold was
// reached; with checkpoints, saves every `interval` and ends with `stopped` when c->stop says
// so after a save.
struct PhaseEnd {
  double time = 0.0;
  bool quiet = false;
  bool stopped = false;
};
Result<PhaseEnd> runUntilQuiet(World& w, PrepState& st, int layers, double minTime, double tMax,
                               double threshold, double interval, const BedProgress& progress,
                               const BedCheckpoints* c) {
  const double t0 = st.phaseStart;
  // "layer k/L" while a layered pour is in its batches, else the phase
  const std::string label =
      st.phase == "settle" && layers > 1
          ? "layer " + std::to_string(st.layer + 1) + "/" + std::to_string(layers)
          : st.phase;
  const int64_t chunk = std::max<int64_t>(1, int64_t(std::ceil(2e-3 / w.dt())));  // ~2 ms
  double lastSave = w.time();
  double ke = kineticPerParticle(w);
  for (;;) {
    const double t = w.time() - t0;
    if (t >= minTime && ke < threshold) return PhaseEnd{t, true, false};
    if (t >= tMax) return PhaseEnd{t, false, false};
    Status s = w.step(chunk);
    if (!s) return s.error();
    ke = kineticPerParticle(w);
    if (progress) progress(label.c_str(), w.time() - t0, tMax, ke);
    // a stop request (stop_request.hpp) saves now; otherwise every interval
    const bool stopNow = c && stopRequested();
    if (c && ((interval > 0.0 && w.time() - lastSave >= interval) || stopNow)) {
      if (Status sv = saveState(w, *c, st); !sv) return sv.error();
      lastSave = w.time();
      if (stopNow || (c->stop && c->stop())) return PhaseEnd{w.time() - t0, false, true};
    }
  }
}

// Batch `k` of a layered pour: its share of the count, inserted in a slab 1/layers of the
// region's height (plus one largest diameter, the margin insertion keeps from its faces, so
// that a thin slab is filled no denser than the whole region would be) whose floor is half a
// largest diameter above the highest particle there (the first at the region's floor), with a
// seed of its own.
double layerSlabHeight(const FallingBedSpec& spec) {
  return spec.region.size().z() / double(spec.layers) + spec.sizes.maxDiameter();
}

Status insertLayer(World& w, const FallingBedSpec& spec, int k) {
  FallingBedSpec batch = spec;
  const int64_t L = spec.layers;
  batch.count = spec.count * (k + 1) / L - spec.count * k / L;
  batch.seed = spec.seed + uint64_t(k) * 0x9E3779B97F4A7C15ull;
  const double slab = layerSlabHeight(spec);
  double floor = spec.region.lo.z();
  const ParticleState& p = w.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    floor = std::max(floor, p.z[i] + p.radius[i] + 0.5 * spec.sizes.maxDiameter());
  batch.region.lo.z() = floor;
  batch.region.hi.z() = floor + slab;
  if (batch.region.hi.z() > spec.region.hi.z() + 1e-9 * spec.region.size().z())
    return Error{"bed: layer " + std::to_string(k + 1) + " of " + std::to_string(L) +
                 " does not fit in the insertion region: the bed below it reaches " +
                 std::to_string(floor) + " m, and its slab of " + std::to_string(slab) +
                 " m would end above the region's top " + std::to_string(spec.region.hi.z()) +
                 " m; make the region taller or use fewer layers"};
  return insertRandomParticles(w, batch);
}

}  // namespace

double layerHoldTime(const FallingBedSpec& spec, double g) {
  if (spec.layers <= 1 || !(g > 0.0)) return 0.0;
  return 2.0 * std::sqrt(2.0 * layerSlabHeight(spec) / g);
}

void removeBedCheckpoint(const BedCheckpoints& c) {
  std::error_code ec;
  std::filesystem::remove(c.path, ec);
  std::filesystem::remove(jsonPath(c), ec);
}

Result<BedReport> prepareFallingBed(World& w, const FallingBedSpec& spec,
                                    const BedProgress& progress, const BedCheckpoints* c) {
  BedReport rep;
  PrepState st;
  std::optional<PrepState> saved = c ? readState(*c) : std::nullopt;
  if (saved) {
    auto loaded = World::loadCheckpoint(c->model, c->path);
    if (!loaded) return loaded.error();
    w = std::move(*loaded);
    st = *saved;
    rep.resumed = true;
  } else {
    Status ins = spec.layers > 1 ? insertLayer(w, spec, 0) : insertRandomParticles(w, spec);
    if (!ins) return ins.error();
    Status ts = w.resolveTimeStep();
    if (!ts) return ts.error();
    st.phaseStart = w.time();
  }
  const double interval = spec.checkpointInterval;
  if (st.phase == "settle") {
    // fall and settle with the packing friction
    w.setFriction(spec.muS0, spec.muR0);
    // a layered pour: each batch but the last falls for the hold time, then the next batch is
    // poured on top
    const double hold =
        layerHoldTime(spec, w.model().effects.gravity ? w.model().gravity.norm() : 0.0);
    while (st.layer + 1 < spec.layers) {
      auto l = runUntilQuiet(w, st, spec.layers, hold, hold, spec.relaxKinetic, interval,
                             progress, c);
      if (!l) return l.error();
      if (l->stopped) {
        rep.interrupted = true;
        rep.particles = int64_t(w.particleCount());
        return rep;
      }
      ++st.layer;
      if (Status ins = insertLayer(w, spec, st.layer); !ins) return ins.error();
      // the batch may hold a lighter grain than those before it
      if (Status ts = w.resolveTimeStep(); !ts) return ts.error();
      st.phaseStart = w.time();
    }
    auto a = runUntilQuiet(w, st, spec.layers, spec.settleTime,
                           std::max(spec.settleTime, spec.maxRelaxTime), spec.relaxKinetic,
                           interval, progress, c);
    if (!a) return a.error();
    if (a->stopped) {
      rep.interrupted = true;
      rep.particles = int64_t(w.particleCount());
      return rep;
    }
    // switch to the run friction and relax
    st = PrepState{"relax", w.time(), a->time, a->quiet, st.layer};
  }
  rep.settleTime = st.settleTime;
  // the run friction. The bed is quiet at the switch, so relaxation lasts at least the time a
  // grain that loses support needs to fall one largest diameter, sqrt(2 d / g); otherwise the
  // first check would end it before any contact could slip.
  w.restoreFriction();
  const double g = w.model().effects.gravity ? w.model().gravity.norm() : 0.0;
  const double minRelax =
      std::min(spec.maxRelaxTime, g > 0.0 ? std::sqrt(2.0 * spec.sizes.maxDiameter() / g) : 0.0);
  auto b = runUntilQuiet(w, st, spec.layers, minRelax, spec.maxRelaxTime, spec.relaxKinetic,
                         interval, progress, c);
  if (!b) return b.error();
  if (b->stopped) {
    rep.interrupted = true;
    rep.particles = int64_t(w.particleCount());
    return rep;
  }
  rep.particles = int64_t(w.particleCount());
  rep.relaxTime = b->time;
  rep.settled = st.settleQuiet && b->quiet;
  rep.kineticPerParticle = kineticPerParticle(w);
  return rep;
}

}  // namespace dem
