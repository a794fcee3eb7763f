// Phases 3 and 4 of the plate drag (study/plate_drag_phases.hpp): the plate's rest and the
// drag, stepped in calls of many steps between the drag's regular stops (overlap samples,
// checkpoints); either stops at a wall-clock limit or on a stop request with a checkpoint,
// from which the same command resumes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "dem/stop_request.hpp"
#include "io/binary_io.hpp"
#include "study/plate_drag_phases.hpp"
#include "study/process_usage.hpp"

namespace dem {

namespace {

using Clock = PlateDragRun::Clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Steps until the time reaches t: at least 1, and never past it (the step's rounding)
int64_t stepsBefore(const World& w, double t) {
  const double k = std::floor((t - w.time()) / w.dt());
  return k >= 1.0 ? int64_t(std::min(k, 1e15)) : 1;
}

// The drag's checkpoint: the series so far and the state beside drag.ckpt, with the wall time
// of every call up to now where the earlier calls' is known.
Status writeDragCheckpoint(PlateDragRun& run) {
  const PlateDragRun::Stepping& s = run.stepping;
  DragState& st = run.state;
  st.partial = run.series.partial();
  if (s.wallBefore >= 0.0) {
    const Clock::time_point now = Clock::now();
    st.wallBefore = s.wallBefore + std::chrono::duration<double>(now - run.callStart).count();
    st.dragWallBefore = s.dragWallBefore + std::chrono::duration<double>(now - s.start).count();
  }
  if (Status w = io::writeFileAtomic(run.file("drag.csv"), dragCsv(run.series.samples())); !w)
    return w;
  if (Status w = io::writeFileAtomic(run.file("drag_state.json"), dragStateJson(st)); !w) return w;
  return run.world->saveCheckpoint(run.file("drag.ckpt"));
}

// the largest overlap, sampled: particle pairs and walls (World::stats) and the plate
void sampleOverlap(PlateDragRun& run) {
  const World& w = *run.world;
  double& m = run.stepping.maxOverlap;
  m = std::max(m, w.maxOverlap());
  for (const ToolContactInfo& c : toolContacts(w, run.plateId)) m = std::max(m, c.overlap);
}

// Steps while the time is short of `until` (to the nearest step). Each call runs up to the
// next of the drag's own stops (the overlap sample, a checkpoint, the drag's end), whatever
// `until` is: the recorder takes each step's drag, and a call's steps fuse (World::step).
// The progress line counts simulated time from `origin`.
Result<PhaseEnd> stepUntil(PlateDragRun& run, double until, double origin) {
  World& w = *run.world;
  PlateDragRun::Stepping& s = run.stepping;
  const double tEnd = dragEndTime(run), ckEvery = run.drag.checkpointInterval;
  while (w.time() < until - 0.5 * w.dt()) {
    int64_t n = kOverlapEvery - w.stepCount() % kOverlapEvery;
    n = std::min(n, stepsBefore(w, tEnd - 0.5 * w.dt()));
    if (s.nextCheckpoint < 1e300) n = std::min(n, stepsBefore(w, s.nextCheckpoint));
    Status stepped = w.step(n);
    if (!stepped) {
      writeDragCheckpoint(run);
      return stepped.error();
    }
    if (w.stepCount() % kOverlapEvery == 0) sampleOverlap(run);
    if (w.time() >= s.nextCheckpoint) {
      if (Status c = writeDragCheckpoint(run); !c) return c.error();
      s.nextCheckpoint += ckEvery;
    }
    run.progress.update(w.stepCount(), w.time() - origin);
    const bool signalled = stopRequested();  // dem/stop_request.hpp
    const double wallLimit = run.options.wallLimit;
    if (signalled || (wallLimit >= 0.0 && secondsSince(s.start) >= wallLimit)) {
      run.progress.finishPhase();
      if (Status c = writeDragCheckpoint(run); !c) return c.error();
      const std::string ckpt = run.file("drag.ckpt");
      if (!run.options.quiet && signalled)
        std::fprintf(stderr, "dem: stopped on request at step %lld; checkpoint %s written, run "
                     "again to resume\n", (long long)w.stepCount(), ckpt.c_str());
      else if (!run.options.quiet)
        std::fprintf(stderr, "dem: wall-clock limit of %g s reached at step %lld; checkpoint %s "
                     "written, run again to resume\n", wallLimit, (long long)w.stepCount(),
                     ckpt.c_str());
      return PhaseEnd::Stopped;
    }
  }
  run.progress.finishPhase();
  return PhaseEnd::Finished;
}

}  // namespace

double dragEndTime(const PlateDragRun& run) {
  const PlateDragSpec& d = run.drag;
  const double rampDist = 0.5 * d.speed * d.rampTime;
  const double dragTime = d.rampTime + std::max(0.0, d.distance - rampDist) / d.speed;
  return run.state.tStart + dragTime;
}

Result<PhaseEnd> relaxPlate(PlateDragRun& run) {
  const double restStart = run.state.tStart - run.drag.relaxTime;
  run.progress.startPhase("relax", run.drag.relaxTime);
  return stepUntil(run, run.state.tStart, restStart);
}

Result<DragTotals> dragPlate(PlateDragRun& run) {
  World& w = *run.world;
  const PlateDragRun::Stepping& s = run.stepping;
  const double tEnd = dragEndTime(run);
  run.progress.startPhase("drag", tEnd - run.state.tStart);
  auto end = stepUntil(run, tEnd, run.state.tStart);
  if (!end) return end.error();
  DragTotals t;
  t.end = *end;
  if (t.end == PhaseEnd::Stopped) return t;
  if (run.probe)
    if (Status f = run.probe->finish(); !f) return f.error();
  t.seconds = secondsSince(s.start);
  t.cpuSeconds = processCpuSeconds() - s.cpuStart;
  // this call's steps, for this call's rate
  t.stepsThisCall = w.stepCount() - s.firstStep;
  t.stepsBegunAhead = w.stepCounts().fused - s.begunAheadAtStart;
  // the whole drag's steps, resumed or not (dt is fixed during the drag)
  const double restStart = run.state.tStart - run.drag.relaxTime;
  t.steps = s.dt > 0.0 ? int64_t(std::llround((w.time() - restStart) / s.dt)) : t.stepsThisCall;
  t.dragWallTime = t.seconds + std::max(0.0, s.dragWallBefore);
  sampleOverlap(run);
  t.maxOverlapOverD = s.maxOverlap / std::max(1e-300, w.particles().meanDiameter());
  return t;
}

}  // namespace dem
