#include "dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <omp.h>

#include "core/bytes.hpp"
#include "dem/stop_request.hpp"
#include "dem/bed.hpp"
#include "dem/packing.hpp"
#include "dem/particle_file.hpp"
#include "dem/version.hpp"
#include "integrate/time_step.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "output/output_effect.hpp"
#include "run/bed_sizes.hpp"
#include "run/progress.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ bed identity

// A fingerprint of everything that shapes the prepared bed: bed spec, materials and pairs,
// walls, gravity, effects, time step and neighbour settings. A bed.ckpt is reused only for
// the same fingerprint.
std::string bedFingerprint(const Scene& sc) {
  const Model& m = *sc.model;
  ByteWriter w;
  auto vec = [&](const Vec3& v) { w.put(v.x()); w.put(v.y()); w.put(v.z()); };
  const BedSpec& b = sc.bed;
  w.put<int32_t>(int32_t(b.source));
  const FallingBedSpec& f = b.falling;
  w.put(f.count);
  vec(f.region.lo);
  vec(f.region.hi);
  w.put<int32_t>(int32_t(f.sizes.kind));
  w.put(f.sizes.dMin);
  w.put(f.sizes.dMax);
  w.putVector(f.sizes.tableD);
  w.putVector(f.sizes.tableF);
  w.put(f.material);
  w.put(f.seed);
  w.put(f.initialSpeed);
  w.put(f.muS0);
  w.put(f.muR0);
  w.put(f.settleTime);
  w.put(f.relaxKinetic);
  w.put(f.maxRelaxTime);
  if (f.layers != 1) w.put<int32_t>(f.layers);  // only then, so one-cloud beds keep theirs
  w.putString(b.file.path);
  w.put(b.file.material);
  w.put(b.file.density);
  const int nm = int(m.materials.size());
  for (int a = 0; a < nm; ++a) {
    w.putString(m.materials.material(a).name);
    w.put(m.materials.material(a).density);
    for (int c = 0; c < nm; ++c) {
      const PairParams& p = m.materials.pair(a, c);
      w.put(p.kn); w.put(p.kt); w.put(p.e); w.put(p.muS); w.put(p.muR);
      w.put<uint8_t>(p.defined);
    }
  }
  for (const Wall& wl : m.walls) {
    vec(wl.point);
    vec(wl.normal);
    w.put(wl.material);
  }
  vec(m.gravity);
  const EffectSet& e = m.effects;
  for (bool on : {e.gravity, e.rotation, e.friction, e.rolling, e.walls, e.tools})
    w.put<uint8_t>(on);
  w.put(m.timeStep.dt);
  w.put(m.timeStep.fractionOfContactTime);
  w.put(m.neighbor.skin);
  w.put(m.neighbor.skinFraction);
  w.put(m.neighbor.sortEvery);
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(io::fnv1a64(w.bytes.data(), w.bytes.size())));
  return hex;
}

namespace {

constexpr const char* kBedJson = "bed.json";
constexpr const char* kSummary = "summary.json";
constexpr const char* kFinalCheckpoint = "final.ckpt";

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using io::JsonWriter;
using io::jsonNumber;
using io::jsonValue;

// The footprint phi_0 is measured over: the container's, or (when the scene gives none) the
// particles' bounding box with the floor at the lowest particle bottom.
Aabb packingFootprint(const Model& m, const ParticleState& p) {
  if (m.container.size().x() > 0.0 && m.container.size().y() > 0.0) return m.container;
  Aabb a;
  a.lo = Vec3::Constant(1e300);
  a.hi = Vec3::Constant(-1e300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    a.lo = a.lo.cwiseMin(Vec3(p.x[i] - p.radius[i], p.y[i] - p.radius[i], p.z[i] - p.radius[i]));
    a.hi = a.hi.cwiseMax(Vec3(p.x[i] + p.radius[i], p.y[i] + p.radius[i], p.z[i] + p.radius[i]));
  }
  return a;
}

// ------------------------------------------------------------------ the runner's steps

struct Notes {
  bool quiet;
  void operator()(const std::string& s) const {
    if (!quiet) std::fprintf(stderr, "dem: %s\n", s.c_str());
  }
};

// Prepares the bed in a fresh world (falling method or particle file), measures its packing,
// and saves bed.ckpt and bed.json. A falling bed with bed.falling.checkpoint_interval saves
// its progress to bed.partial.ckpt and continues from there in the next call; at
// opt.bedWallLimit it stops at such a checkpoint (rep.bedInterrupted, no bed.ckpt yet).
Status prepareBed(const Scene& sc, const std::string& bedPath,
                  const std::string& bedJson, const RunOptions& opt, Progress& progress,
                  RunReport& rep) {
  const std::shared_ptr<const Model>& model = sc.model;
  const Model& m = *model;
  World w(model);
  BedReport bed;
  // a long preparation checkpoints itself beside the bed (bed.partial.ckpt) and resumes
  BedCheckpoints ck;
  ck.path = fs::path(bedPath).replace_extension(".partial.ckpt").string();
  ck.fingerprint = bedFingerprint(sc);
  ck.model = model;
  const Clock::time_point t0 = Clock::now();
  if (opt.bedWallLimit >= 0.0)
    ck.stop = [&] { return secondsSince(t0) >= opt.bedWallLimit; };
  if (sc.bed.source == BedSpec::Source::Falling) {
    std::string phase;
    auto onProgress = [&](const char* ph, double t, double tMax, double ke) {
      if (phase != ph) {
        phase = ph;
        progress.startPhase(ph, tMax);
      }
      progress.update(w.stepCount(), t, ke, "KE/particle J");
    };
    auto r = prepareFallingBed(w, sc.bed.falling, onProgress, &ck);
    progress.finishPhase();
    if (!r) return r.error();
    bed = *r;
    rep.bedResumed = bed.resumed;
    if (bed.interrupted) {
      if (!opt.quiet)
        std::fprintf(stderr, "dem: the bed preparation stopped at t = %.6g s (step %lld) with a "
                             "checkpoint (%s); run again to resume\n", w.time(),
                     (long long)w.stepCount(), ck.path.c_str());
      rep.bedInterrupted = true;
      return {};
    }
  } else if (sc.bed.source == BedSpec::Source::File) {
    auto added = io::addParticlesFromFile(w, sc.bed.file);
    if (!added) return added.error();
    Status ts = w.resolveTimeStep();
    if (!ts) return ts;
    // the neighbour list, which no step has built yet: Z below counts its touching pairs
    // (without it a file bed reported Z = 0)
    coreOf(w).rebuild();
    bed.particles = int64_t(w.particleCount());
    bed.settled = true;
  } else {
    return Error{m.sourceFile + ": bed: the scene gives no bed (method 'falling' or a file)"};
  }
  // phi_0 and Z over the footprint, columns about two mean diameters wide
  const ParticleState& p = w.particles();
  const double dMean = p.meanDiameter();
  const PackingStats pk = measurePacking(w, packingFootprint(m, p), 2.0 * dMean);
  rep.phi0 = pk.phi;
  rep.coordination = pk.coordination;
  rep.surface = pk.surface;
  rep.settleTime = bed.settleTime;
  rep.relaxTime = bed.relaxTime;
  rep.bedSettled = bed.settled;
  rep.prepareSteps = w.stepCount();
  Status s = w.saveCheckpoint(bedPath);
  if (!s) return s;
  JsonWriter j;
  j.string("bed_fingerprint", bedFingerprint(sc));
  j.string("engine_version", sourceVersion());
  rep.bedEngineVersion = sourceVersion();
  j.string("source", sc.bed.source == BedSpec::Source::Falling ? "falling" : "file");
  j.integer("particles", int64_t(w.particleCount()));
  j.number("settle_time_s", bed.settleTime);
  j.number("relax_time_s", bed.relaxTime);
  j.boolean("settled", bed.settled);
  j.number("kinetic_per_particle_J", bed.kineticPerParticle);
  j.number("phi0", pk.phi);
  j.number("phi0_under_surface", pk.phiUnderSurface);
  j.number("Z", pk.coordination);
  j.integer("contacts", int64_t(pk.contacts));
  j.number("surface_m", pk.surface);
  j.number("time_s", w.time());
  j.integer("step", w.stepCount());
  j.boolean("resumed", bed.resumed);
  Status js = io::writeFileAtomic(bedJson, j.text());
  if (js) removeBedCheckpoint(ck);  // the bed is kept: its partial checkpoint is done with
  return js;
}

// Reads bed.json into the report; false when it is missing or belongs to another bed.
bool readBedJson(const std::string& path, const Scene& sc, RunReport& rep) {
  auto text = io::readFile(path);
  if (!text) return false;
  std::string fp, settled;
  if (!jsonValue(*text, "bed_fingerprint", fp) || fp != bedFingerprint(sc)) return false;
  rep.phi0 = jsonNumber(*text, "phi0");
  rep.coordination = jsonNumber(*text, "Z");
  rep.surface = jsonNumber(*text, "surface_m");
  rep.settleTime = jsonNumber(*text, "settle_time_s");
  rep.relaxTime = jsonNumber(*text, "relax_time_s");
  rep.bedSettled = jsonValue(*text, "settled", settled) && settled == "true";
  if (!jsonValue(*text, "engine_version", rep.bedEngineVersion)) rep.bedEngineVersion.clear();
  return true;
}

Status writeSummary(const std::string& path, const Scene& sc, const RunReport& r, int threads) {
  const Model& m = *sc.model;
  JsonWriter j;
  j.string("scene", m.name);
  j.string("source_file", m.sourceFile);
  j.string("engine_version", sourceVersion());
  j.string("bed_engine_version", r.bedEngineVersion.empty() ? "not recorded" : r.bedEngineVersion);
  j.integer("particles", r.particles);
  j.number("dt_s", r.dt);
  j.integer("steps", r.steps);
  j.number("duration_s", sc.run.duration);
  j.number("end_time_s", r.endTime);
  j.number("phi0", r.phi0);
  j.number("Z", r.coordination);
  j.number("surface_m", r.surface);
  j.number("contact_time_s", r.contactTime);
  j.number("stable_step_limit_s", r.stableStepLimit);
  j.number("dt_over_contact_time", r.contactTime > 0.0 ? r.dt / r.contactTime : 0.0);
  j.number("wall_time_s", r.wallTime);
  j.integer("prepare_steps", r.prepareSteps);
  j.number("prepare_wall_time_s", r.prepareWallTime);
  j.number("particle_steps_per_s", r.particleStepsPerSecond);
  j.number("settle_time_s", r.settleTime);
  j.number("relax_time_s", r.relaxTime);
  j.boolean("bed_settled", r.bedSettled);
  j.boolean("bed_reused", r.bedReused);
  j.integer("resumed_from_step", r.resumedFromStep);
  j.integer("threads", threads);
  return io::writeFileAtomic(path, j.text());
}

}  // namespace

Result<World> loadRunCheckpoint(const Scene& sc, const std::string& path) {
  const OutputSpec spec = sc.output;
  return World::loadCheckpoint(sc.model, path, [&](World& w) {
    w.addEffect(std::make_unique<output::OutputEffect>(std::string(), spec));
  });
}

namespace {

// The prepared bed at bedPath: reused when bed.json says it fits the scene, else prepared.
Status prepareOrReuseBed(const Scene& sc, const std::string& bedPath,
                         const std::string& bedJson, const RunOptions& opt, Progress& progress,
                         RunReport& rep) {
  const Notes note{opt.quiet};
  const bool reuse = opt.reuseBed && fs::exists(bedPath) && readBedJson(bedJson, sc, rep);
  rep.bedReused = reuse;
  if (reuse) {
    note("reusing the bed " + bedPath);
    return {};
  }
  if (fs::exists(bedPath)) note(bedPath + " is for another bed; preparing a new one");
  const Clock::time_point p0 = Clock::now();
  Status s = prepareBed(sc, bedPath, bedJson, opt, progress, rep);
  rep.prepareWallTime = secondsSince(p0);
  return s;
}

}  // namespace

Result<RunReport> ensureBed(const Scene& sc, const RunOptions& opt) {
  if (!sc.model) return Error{"run: no model"};
  RunReport rep;
  rep.outDir = !opt.outDir.empty() ? opt.outDir : sc.output.directory;
  if (rep.outDir.empty())
    return Error{sc.model->sourceFile + ": output.directory: no folder for the bed"};
  std::error_code ec;
  fs::create_directories(rep.outDir, ec);
  if (ec) return Error{rep.outDir + ": cannot create the folder (" + ec.message() + ")"};
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const std::string bedPath = !opt.bedCheckpoint.empty()
                                  ? opt.bedCheckpoint
                                  : (fs::path(rep.outDir) / "bed.ckpt").string();
  const std::string bedJson = fs::path(bedPath).replace_extension(".json").string();
  Progress progress(sc.output.progressInterval, opt.quiet);
  if (Status s = prepareOrReuseBed(sc, bedPath, bedJson, opt, progress, rep); !s)
    return s.error();
  return rep;
}

Result<RunReport> runScene(const Scene& sc, const RunOptions& opt) {
  const Clock::time_point t0 = Clock::now();
  const std::shared_ptr<const Model>& model = sc.model;
  if (!model) return Error{"run: no model"};
  const Model& m = *model;
  if (Status v = m.validate(); !v) return v.error();
  const Notes note{opt.quiet};
  RunReport rep;
  rep.outDir = !opt.outDir.empty() ? opt.outDir : sc.output.directory;
  if (rep.outDir.empty())
    return Error{m.sourceFile + ": output.directory: no output folder (give one in the scene "
                                "or with --out)"};
  if (!(sc.run.duration >= 0.0))
    return Error{m.sourceFile + ": run.duration: must be >= 0 s (0: prepare the bed only)"};
  std::error_code ec;
  fs::create_directories(rep.outDir, ec);
  if (ec) return Error{rep.outDir + ": cannot create the output folder (" + ec.message() + ")"};
  auto in = [&](const char* f) { return (fs::path(rep.outDir) / f).string(); };
  const std::string summaryPath = in(kSummary), runCkpt = in(output::kRunCheckpoint);
  const std::string bedPath = !opt.bedCheckpoint.empty() ? opt.bedCheckpoint : in("bed.ckpt");
  const std::string bedJson = fs::path(bedPath).replace_extension(".json").string();

  // a finished run is never replaced without --overwrite
  if (fs::exists(summaryPath)) {
    if (!opt.overwrite) {
      if (opt.resume) {
        note(summaryPath + " exists: the run is finished, nothing to do");
        rep.alreadyFinished = rep.finished = true;
        return rep;
      }
      return Error{summaryPath + ": the folder holds a finished run; pass --overwrite to "
                                 "replace it (or --resume to keep it)"};
    }
    fs::remove(summaryPath, ec);
  }
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  Progress progress(sc.output.progressInterval, opt.quiet);

  // the run world: continued from run.ckpt, or started from the (prepared or reused) bed
  std::unique_ptr<World> world;
  output::OutputEffect* out = nullptr;
  const bool resume = opt.resume && !opt.overwrite && fs::exists(runCkpt);
  if (resume) {
    if (!readBedJson(bedJson, sc, rep))
      return Error{bedJson + ": missing or written for another bed; the scene changed since "
                             "the run started (pass --overwrite to start again)"};
    auto loaded = World::loadCheckpoint(model, runCkpt, [&](World& w) {
      auto e = std::make_unique<output::OutputEffect>(rep.outDir, sc.output);
      out = e.get();
      w.addEffect(std::move(e));
    });
    if (!loaded) return loaded.error();
    world = std::make_unique<World>(std::move(*loaded));
    rep.resumed = true;
    rep.resumedFromStep = world->stepCount();
    rep.bedReused = true;
    note("resuming " + runCkpt + " at step " + std::to_string(rep.resumedFromStep));
  } else {
    // a fresh start: no stale run checkpoint may be resumed later
    fs::remove(runCkpt, ec);
    fs::remove(in(kFinalCheckpoint), ec);
    // and no snapshots of an earlier, longer run left beside the new ones
    for (const auto& f : fs::directory_iterator(rep.outDir, ec)) {
      const std::string n = f.path().filename().string();
      if (n.size() == 20 && n.rfind("particles_", 0) == 0 && n.substr(16) == ".vtu")
        fs::remove(f.path(), ec);
    }
    if (Status s = prepareOrReuseBed(sc, bedPath, bedJson, opt, progress, rep); !s)
      return s.error();
    if (rep.bedInterrupted) return rep;  // not finished: the next call resumes the bed
    // both paths start from the saved bed, so a reused bed runs exactly as a fresh one
    auto loaded = World::loadCheckpoint(model, bedPath);
    if (!loaded) return loaded.error();
    world = std::make_unique<World>(std::move(*loaded));
    auto e = std::make_unique<output::OutputEffect>(rep.outDir, sc.output);
    out = e.get();
    world->addEffect(std::move(e));
  }
  World& w = *world;
  if (!(w.dt() > 0.0)) {
    if (Status s = w.resolveTimeStep(); !s) return s.error();
  }
  rep.particles = int64_t(w.particleCount());
  rep.dt = w.dt();
  {
    const TimeStepLimits lim = computeTimeStepLimits(m, m.materials, w.particles());
    rep.contactTime = lim.contactTime;
    rep.stableStepLimit = lim.stableLimit;
  }

  // the run phase: a whole number of steps from the run's first step
  rep.steps = std::llround(sc.run.duration / rep.dt);
  int64_t start = resume ? out->startStep() : w.stepCount();
  const int64_t endStep = start + rep.steps;
  if (resume) {
    if (Status s = out->resume(w, endStep); !s) return s.error();
  } else {
    if (Status s = out->begin(w, endStep); !s) return s.error();
  }
  rep.runStartStep = start;
  const int64_t stopStep =
      opt.stopAfter >= 0.0 ? std::min<int64_t>(endStep, start + std::llround(opt.stopAfter / rep.dt))
                           : endStep;
  const Clock::time_point runStart = Clock::now();
  const int64_t firstStep = w.stepCount();
  progress.startPhase("run", double(rep.steps) * rep.dt);
  constexpr int64_t kChunk = 50;  // steps between checks of errors and the clock
  while (w.stepCount() < stopStep) {
    const int64_t n = std::min(kChunk, stopStep - w.stepCount());
    if (Status s = w.step(n); !s) return s.error();
    if (!out->status()) return out->status().error();
    progress.update(w.stepCount(), double(w.stepCount() - start) * rep.dt);
    if (stopRequested() && w.stepCount() < endStep) {  // dem/stop_request.hpp
      if (Status s = out->checkpointNow(); !s) return s.error();
      rep.stoppedOnRequest = true;
      break;
    }
  }
  progress.finishPhase();
  const double runWall = secondsSince(runStart);
  rep.stepsThisProcess = w.stepCount() - firstStep;
  rep.endTime = w.time();
  if (rep.stepsThisProcess > 0 && runWall > 0.0)
    rep.particleStepsPerSecond = double(rep.particles) * double(rep.stepsThisProcess) / runWall;
  else if (rep.prepareSteps > 0 && rep.prepareWallTime > 0.0)
    rep.particleStepsPerSecond =
        double(rep.particles) * double(rep.prepareSteps) / rep.prepareWallTime;
  if (w.stepCount() < endStep) {  // stopped early on request: leave it resumable
    rep.wallTime = secondsSince(t0);
    note("stopped at step " + std::to_string(w.stepCount()) + " of " + std::to_string(endStep) +
         (rep.stoppedOnRequest ? " on request, with a checkpoint (" + runCkpt + ")" : ""));
    return rep;
  }

  // the end: last snapshot and row, final checkpoint, then the summary that marks it done
  if (Status s = out->finish(); !s) return s.error();
  if (Status s = w.saveCheckpoint(in(kFinalCheckpoint)); !s) return s.error();
  rep.wallTime = secondsSince(t0);
  rep.finished = true;
  if (Status s = writeSummary(summaryPath, sc, rep, threads); !s) return s.error();
  return rep;
}

// ------------------------------------------------------------------ before a run

Result<CostEstimate> estimateCost(const Scene& sc) {
  if (!sc.model) return Error{"run: no model"};
  const Model& m = *sc.model;
  CostEstimate c;
  auto sizes = bedSizes(sc);  // a bed file is read here, and its errors stop the run here
  if (!sizes) return sizes.error();
  c.sizes = *sizes;
  c.particles = sizes->count;
  // the lightest particle of each material sets the shortest contact, as in the run
  const ParticleState probe = lightestParticles(m, *sizes);
  const FallingBedSpec& f = sc.bed.falling;
  const TimeStepLimits lim = computeTimeStepLimits(m, m.materials, probe);
  if (!lim.valid) return Error{m.sourceFile + ": time_step: cannot size the step (no pair row?)"};
  c.contactTime = lim.contactTime;
  c.stableStepLimit = lim.stableLimit;
  c.dt = m.timeStep.dt > 0.0 ? m.timeStep.dt : m.timeStep.fractionOfContactTime * lim.contactTime;
  if (!(c.dt > 0.0)) return Error{m.sourceFile + ": time_step: no step"};
  c.runSteps = std::llround(sc.run.duration / c.dt);
  // the layers' holds too (an upper bound: the early batches hold fewer particles); a bed
  // read from a file is used as it is
  const double g = m.effects.gravity ? m.gravity.norm() : 0.0;
  if (sc.bed.source == BedSpec::Source::Falling)
    c.prepareStepsMax =
        std::llround((std::max(f.settleTime, f.maxRelaxTime) + f.maxRelaxTime +
                      double(f.layers - 1) * layerHoldTime(f, g)) / c.dt);
  // particles, plus about 4 list pairs per particle (a half list with a skin: 3.8-3.9 in the
  // benchmark beds) of partner, in-pair and result slots (12 B), and for the half of them
  // that touch a result (6 floats, or doubles: precision.pair_results) and a history (up to
  // 6 doubles, in two blocks: the last step's and this one's), each with 6% slack; per
  // particle, the list's reference positions (3 floats) and row starts, wall candidates, the
  // gather plan and the id map (40 B). dem_bench memory measures the same parts
  // (docs/performance.md: 556 B per particle in all for the 10,000-particle bed, where this
  // says 490).
  const double resultBytes =
      m.precision.resolvedPairResults() == PairResultPrecision::Double ? 8.0 : 4.0;
  const double perPair = 12.0 + 0.5 * 1.06 * (6 * resultBytes + 2 * 6 * 8.0);
  c.memoryBytes = double(c.particles) * (double(probe.bytesPerParticle()) + 4.0 * perPair + 40.0);
  return c;
}

std::vector<std::string> nonDefaultSettings(const Scene& sc) {
  const Model& m = *sc.model;
  std::vector<std::string> out;
  const Model d;
  const Scene dScene;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  auto vec = [&](const Vec3& v) { return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")"; };
  auto add = [&](const std::string& k, const std::string& v) { out.push_back(k + " = " + v); };
  if (!m.name.empty()) add("name", m.name);
  std::string eff;
  const EffectSet& e = m.effects;
  for (auto [on, nm] : {std::pair{e.gravity, "gravity"}, {e.rotation, "rotation"},
                        {e.friction, "friction"}, {e.rolling, "rolling"}, {e.walls, "walls"},
                        {e.tools, "tools"}})
    if (on) eff += (eff.empty() ? "" : " ") + std::string(nm);
  if (!eff.empty()) add("effects", eff);
  if (e.gravity && m.gravity != d.gravity) add("gravity", vec(m.gravity) + " m/s^2");
  for (std::size_t a = 0; a < m.materials.size(); ++a)
    add("material " + m.materials.material(int(a)).name,
        "density " + num(m.materials.material(int(a)).density) + " kg/m^3");
  for (std::size_t a = 0; a < m.materials.size(); ++a)
    for (std::size_t b = a; b < m.materials.size(); ++b) {
      const PairParams& p = m.materials.pair(int(a), int(b));
      if (!p.defined) continue;
      add("pair " + m.materials.material(int(a)).name + "-" + m.materials.material(int(b)).name,
          "kn " + num(p.kn) + " N/m, kt " + num(p.kt) + " N/m, e " + num(p.e) + ", mu_s " +
              num(p.muS) + ", mu_r " + num(p.muR));
    }
  if (m.container.size() != d.container.size())
    add("container", vec(m.container.lo) + " - " + vec(m.container.hi) + " m");
  for (const Wall& w : m.walls) add("wall " + w.name, "point " + vec(w.point) + ", normal " + vec(w.normal));
  if (sc.bed.source == BedSpec::Source::Falling) {
    const FallingBedSpec& f = sc.bed.falling;
    add("bed", "falling, " + std::to_string(f.count) + " particles, d " +
                   num(f.sizes.minDiameter()) + "-" + num(f.sizes.maxDiameter()) + " m, seed " +
                   std::to_string(f.seed));
    add("bed.region", vec(f.region.lo) + " - " + vec(f.region.hi) + " m");
    if (f.initialSpeed != 0.0) add("bed.initial_speed", num(f.initialSpeed) + " m/s");
    add("bed.packing_friction", "mu_s0 " + num(f.muS0) + ", mu_r0 " + num(f.muR0));
    add("bed.settle", num(f.settleTime) + " s, relax until " + num(f.relaxKinetic) +
                          " J/particle or " + num(f.maxRelaxTime) + " s");
  } else if (sc.bed.source == BedSpec::Source::File) {
    add("bed", "file " + sc.bed.file.path);
  }
  if (m.timeStep.dt > 0.0) add("time_step.dt", num(m.timeStep.dt) + " s");
  if (m.timeStep.fractionOfContactTime > 0.0)
    add("time_step.fraction_of_contact_time", num(m.timeStep.fractionOfContactTime));
  if (m.neighbor.skin != d.neighbor.skin) add("neighbor.skin", num(m.neighbor.skin) + " m");
  if (m.neighbor.skinFraction != d.neighbor.skinFraction)
    add("neighbor.skin_fraction", num(m.neighbor.skinFraction));
  if (m.neighbor.sortEvery != d.neighbor.sortEvery)
    add("neighbor.sort_every", std::to_string(m.neighbor.sortEvery));
  const OutputSpec& o = sc.output;
  if (!o.directory.empty()) add("output.directory", o.directory);
  if (o.vtuInterval != dScene.output.vtuInterval) add("output.vtu_interval", num(o.vtuInterval) + " s");
  if (o.seriesInterval != dScene.output.seriesInterval)
    add("output.series_interval", num(o.seriesInterval) + " s");
  if (o.checkpointInterval != dScene.output.checkpointInterval)
    add("output.checkpoint_interval", num(o.checkpointInterval) + " s");
  if (o.progressInterval != dScene.output.progressInterval)
    add("output.progress_interval", num(o.progressInterval) + " s");
  add("run.duration", num(sc.run.duration) + " s");
  return out;
}

}  // namespace dem
