// Running the points of an accuracy study (dem/studies/accuracy_study.hpp): each point's scene and
// folder, its rough cost, and one plate drag per point with its estimate in point.json.
#include "dem/studies/accuracy_study.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "dem/run.hpp"
#include "study/accuracy_settings.hpp"

namespace dem {

namespace fs = std::filesystem;

Result<PlateDragConfig> pointConfig(const AccuracyStudy& study, const AccuracyPoint& p) {
  PlateDragConfig c = study.base;
  auto m = std::make_shared<Model>(*study.base.scene.model);
  c.scene.bed.falling.seed = p.seed;
  if (Status s = applySettings(*m, c.scene.bed.falling, p.s, settingsOf(study.base.scene)); !s)
    return s.error();
  c.scene.model = m;
  c.sweep.clear();
  return c;
}

std::string pointDir(const AccuracyStudy& study, const AccuracyPoint& p) {
  return (fs::path(study.outDir) / p.name).string();
}

const AccuracyPoint& referencePoint(const AccuracyStudy& study) { return study.points.front(); }

double pointCost(const AccuracyStudy& study, const AccuracyPoint& p) {
  auto c = pointConfig(study, p);
  if (!c) return 0.0;
  auto e = estimateCost(c->scene);
  if (!e) return 0.0;
  const PlateDragSpec& d = c->drag;
  const double dragTime = d.relaxTime + d.rampTime +
                          std::max(0.0, d.distance - 0.5 * d.speed * d.rampTime) / d.speed;
  return double(e->particles) * (dragTime / e->dt + (p.reuseBed ? 0.0 : double(e->prepareStepsMax)));
}

Result<PlateDragResult> runAccuracyPoint(const AccuracyStudy& study, const AccuracyPoint& p,
                                         int threads, bool quiet) {
  auto cfg = pointConfig(study, p);
  if (!cfg) return cfg.error();
  const std::string dir = pointDir(study, p);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create the folder (" + ec.message() + ")"};
  PlateDragOptions opt;
  opt.outDir = dir;
  opt.threads = threads;
  opt.quiet = quiet;
  if (p.reuseBed) {
    opt.bedDir = (fs::path(pointDir(study, referencePoint(study))) / "bed").string();
    if (!fs::exists(fs::path(opt.bedDir) / "bed.json"))
      return Error{p.name + ": drags through the reference run's bed, which is not prepared yet (" +
                   opt.bedDir + "); run " + referencePoint(study).name + " first"};
  }
  const std::string pointJson = (fs::path(dir) / "point.json").string();
  if (!fs::exists(fs::path(dir) / "summary.json") || !fs::exists(pointJson)) {
    // the estimate, as dem_plate_drag prints it, before the point runs
    auto est = estimatePlateDrag(*cfg, threads);
    if (!est) return est.error();
    const double steps = double(est->dragSteps) + (p.reuseBed ? 0.0 : double(est->prepareSteps));
    const double projected = est->measuredParticleStepsPerSecond > 0.0
                                 ? double(est->particles) * steps / est->measuredParticleStepsPerSecond
                                 : 0.0;
    io::JsonWriter j;
    j.string("point", p.name);
    j.string("setting", p.setting);
    j.string("value", p.value);
    j.integer("seed", int64_t(p.seed));
    j.boolean("bed_reused", p.reuseBed);
    j.string("bed_folder", opt.bedDir);
    j.number("dt_fraction", p.s.dtFraction);
    j.number("kn_N_per_m", p.s.kn);
    j.number("size_scale", p.s.sizeScale);
    j.number("d50_m", cfg->scene.bed.falling.sizes.median());
    j.number("skin_fraction", p.s.skinFraction);
    j.boolean("rolling", cfg->scene.model->effects.rolling);
    j.boolean("rotation", cfg->scene.model->effects.rotation);
    j.string("pair_results",
             pairResultPrecisionName(cfg->scene.model->precision.resolvedPairResults()));
    j.integer("estimated_particles", est->particles);
    j.number("estimated_dt_s", est->dt);
    j.integer("estimated_prepare_steps", p.reuseBed ? 0 : est->prepareSteps);
    j.integer("estimated_drag_steps", est->dragSteps);
    j.number("estimated_memory_bytes", est->memoryBytes);
    j.number("calibration_particle_steps_per_s", est->measuredParticleStepsPerSecond);
    j.string("calibration_block", kCalibrationBlock);
    j.number("estimated_wall_s", projected);
    if (Status s = io::writeFileAtomic(pointJson, j.text()); !s) return s.error();
    if (!quiet)
      std::fprintf(stderr,
                   "dem: %s: %lld particles, projected %.3g s (a real drag can take up to "
                   "about 1.7 times this)\n",
                   p.name.c_str(), (long long)est->particles, projected);
  }
  return runPlateDrag(*cfg, opt);
}
Result<AccuracySummary> runAccuracyStudy(const AccuracyStudy& study, int threads, bool quiet) {
  for (const AccuracyPoint& p : study.points) {
    auto r = runAccuracyPoint(study, p, threads, quiet);
    if (!r) return r.error();
  }
  return collectAccuracyStudy(study);
}

}  // namespace dem
