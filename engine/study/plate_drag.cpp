// The plate drag of one packing (dem/studies/plate_drag.hpp), as the sequence of its phases
// (study/plate_drag_phases.hpp).
#include "dem/studies/plate_drag.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "study/plate_drag_checks.hpp"
#include "study/plate_drag_phases.hpp"
#include "study/process_usage.hpp"

namespace dem {

namespace fs = std::filesystem;

Result<PlateDragResult> runPlateDrag(const PlateDragConfig& cfg, const PlateDragOptions& opt,
                                     const Packing* packing) {
  const auto t0 = PlateDragRun::Clock::now();
  const Scene scene = plateDragScene(cfg.scene, packing);
  PlateDragResult res;
  res.outDir = opt.outDir.empty() ? scene.output.directory : opt.outDir;
  if (res.outDir.empty()) return Error{cfg.file + ": output.directory: no output folder (give one or --out)"};
  std::error_code ec;
  fs::create_directories(res.outDir, ec);
  if (ec) return Error{res.outDir + ": cannot create the output folder (" + ec.message() + ")"};
  // a finished run is kept, and read back
  const std::string summaryPath = (fs::path(res.outDir) / "summary.json").string();
  if (fs::exists(summaryPath) && !opt.overwrite) {
    if (!opt.resume)
      return Error{summaryPath + ": the folder holds a finished run; pass --overwrite to replace it"};
    PlateDragResult done = readFinishedPlateDrag(summaryPath, cfg.drag);
    done.outDir = res.outDir;
    done.alreadyFinished = true;
    return done;
  }
  // the drag must be able to give its measures (a caller may have changed cfg.drag since it
  // was loaded: the accuracy study's drag); nothing runs otherwise
  const PlateDragFindings found = checkPlateDragConfig(cfg);
  if (found.refuses(opt.warningsAreErrors)) return Error{found.message(opt.warningsAreErrors)};
  if (opt.threads > 0) omp_set_num_threads(opt.threads);

  // 1. the bed, prepared once without the plate and reused
  auto bed = preparePlateDragBed(scene, opt, res.outDir);
  if (!bed) return bed.error();
  if (bed->bedInterrupted) {  // stopped at the wall limit with a checkpoint: run again
    res.interrupted = true;
    return res;
  }
  res.bedWallTime = bed->prepareWallTime;
  res.phi0 = bed->phi0;
  res.Z = bed->coordination;
  res.bedEngineVersion = bed->bedEngineVersion;
  if (!(res.phi0 >= kMinPacking && res.phi0 <= kMaxPacking)) {
    char why[200];
    std::snprintf(why, sizeof why, "the bed's packing measure gives %.4g, not a packing fraction "
                  "a bed can have (%.4g to %.4g): the bed is too thin or too sparse to measure",
                  res.phi0, kMinPacking, kMaxPacking);
    res.invalid["phi0"] = why;
    res.phi0 = std::nan("");
  }

  // 2. the plate inserted into the bed, or the stopped drag taken up
  PlateDragRun run(cfg.file, scene, cfg.drag, opt, res.outDir, t0);
  run.keys = cfg.keys;
  const Status ready = hasStoppedDrag(run) ? resumePlateDrag(run, *bed)
                                           : insertPlate(run, *bed, !opt.bedDir.empty());
  if (!ready) return ready.error();
  res.removedForInsertion = run.state.removed;
  res.particles = int64_t(run.world->particleCount());
  res.dt = run.stepping.dt;

  // 3. the plate rests, 4. then ramps and drags; either may stop with a checkpoint
  auto relaxed = relaxPlate(run);
  if (!relaxed) return relaxed.error();
  if (*relaxed == PhaseEnd::Stopped) {
    res.interrupted = true;
    return res;
  }
  auto dragged = dragPlate(run);
  if (!dragged) return dragged.error();
  if (dragged->end == PhaseEnd::Stopped) {
    res.interrupted = true;
    return res;
  }
  res.stepsThisCall = dragged->stepsThisCall;
  res.stepsBegunAhead = dragged->stepsBegunAhead;
  res.steps = dragged->steps;
  res.dragWallTime = dragged->dragWallTime;
  res.maxOverlapOverD = dragged->maxOverlapOverD;

  // 5. the measures
  const PlateDragMeasures measures = measurePlateDrag(run, res.phi0);
  takeMeasures(measures, res);
  // and the cost of this call
  res.wallTime = std::chrono::duration<double>(PlateDragRun::Clock::now() - t0).count() +
                 std::max(0.0, run.stepping.wallBefore);
  const double particleSteps = double(res.particles) * double(res.stepsThisCall);
  const double nan = std::nan("");
  res.particleStepsPerSecond =
      dragged->seconds > 0.0 && particleSteps > 0.0 ? particleSteps / dragged->seconds : nan;
  res.threads = omp_get_max_threads();
  res.particleStepsPerCpuSecond =
      dragged->cpuSeconds > 0.0 && particleSteps > 0.0 ? particleSteps / dragged->cpuSeconds : nan;
  const std::string noRate = particleSteps > 0.0
                                 ? "the clock measured no time for this call's drag steps"
                                 : "no drag step ran in this call";
  if (!std::isfinite(res.particleStepsPerSecond)) res.invalid["particle_steps_per_s"] = noRate;
  if (!std::isfinite(res.particleStepsPerCpuSecond))
    res.invalid["particle_steps_per_cpu_s"] =
        particleSteps > 0.0 ? "the process's CPU time was not measurable" : noRate;
  res.peakMemoryBytes = peakMemoryBytes();
  if (!(res.peakMemoryBytes > 0.0)) {
    res.peakMemoryBytes = nan;
    res.invalid["peak_memory_bytes"] = "the process's peak memory (VmHWM, /proc/self/status) was not readable";
  }

  // 6. the outputs; summary.json last
  if (Status s = writePlateDragOutputs(run, res, measures, bed->outDir); !s) return s.error();
  return res;
}

}  // namespace dem
