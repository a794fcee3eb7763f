#pragma once
// The plate drag (dem/studies/plate_drag.hpp) phase by phase, each a function a test can call on
// its own. runPlateDrag calls them in this order:
//   1. the bed          preparePlateDragBed: prepared once without the plate, or reused
//   2. the insertion    insertPlate: the plate at its depth, the particles in its way removed;
//                       or resumePlateDrag: a stopped drag read back from its folder
//   3. the relax        relaxPlate: the plate at rest for relaxTime
//   4. the drag         dragPlate: the ramp to V and the drag over the distance
//   5. the measures     measurePlateDrag: the paper's §4 measures and phi_f
//   6. the outputs      writePlateDragOutputs: drag.csv, surface_after.csv, summary.json last
// A PlateDragRun carries one run from the insertion to the outputs.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/drag_series.hpp"
#include "analysis/fields_probe.hpp"
#include "dem/error.hpp"
#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "run/progress.hpp"
#include "dem/run.hpp"
#include "dem/studies/plate_drag.hpp"
#include "study/plate_drag_files.hpp"
#include "study/plate_drag_profile.hpp"

namespace dem {

// ---------------------------------------------------------------- the scenes

// The scene of one packing: the scene's bed with the packing's friction, seed, layers and
// region (the scene itself when `packing` is null).
Scene plateDragScene(const Scene& scene, const Packing* packing);

// The bed's scene: the same model without its tools (the bed is prepared without the plate
// and saved once, so every tool variant is dragged through the same packing), and no
// snapshots or series during preparation.
Scene plateDragBedScene(const Scene& scene);

// ---------------------------------------------------------------- 1. the bed

// The bed of a run in `outDir`: prepared without the plate into <outDir>/bed (or resumed
// there, or reused when it fits: ensureBed), or, with opt.bedDir, the bed prepared in that
// folder, checked against this scene's own with opt.bedDirSameScene. The report's packing
// (phi0, coordination, surface) is the bed's; bedInterrupted: the preparation stopped at
// opt.wallLimit with its checkpoint, and nothing else may run.
Result<RunReport> preparePlateDragBed(const Scene& scene, const PlateDragOptions& opt,
                                      const std::string& outDir);

// ---------------------------------------------------------------- the run

// One plate drag from the insertion to the outputs. Built by runPlateDrag (or a test) after
// the bed; insertPlate or resumePlateDrag fills the world and the state; relaxPlate and
// dragPlate step it. It stays where it was made: the drag recorder inside `world` holds
// references to `state` and `series`.
struct PlateDragRun {
  using Clock = std::chrono::steady_clock;

  // `started`: when this call began, for the wall time a checkpoint records
  PlateDragRun(std::string sceneFileName, Scene packingScene,
               PlateDragSpec dragSpec, PlateDragOptions runOptions, std::string folder,
               Clock::time_point started = Clock::now());
  PlateDragRun(const PlateDragRun&) = delete;
  PlateDragRun& operator=(const PlateDragRun&) = delete;

  // a file in the run's folder
  std::string file(const char* name) const;

  // what the run is
  std::string sceneFile;                // the scene YAML, for errors
  Scene scene;                          // the packing's scene (plateDragScene), with the plate
  PlateDragSpec drag;
  PlateDragOptions options;             // quiet and wallLimit are read while stepping
  std::string outDir;
  Clock::time_point callStart;
  Progress progress;
  PlateDragKeys keys;                   // where the scene's keys were written (the checks')

  // what the insertion (or the resume) sets up
  ToolSpec plate;        // the plate as added: its position at the insertion, its rest and ramp
  Aabb plateLocalBounds; // the plate mesh's bounds in its own frame
  std::shared_ptr<const ToolMesh> plateMesh;  // the plate's mesh, built once (the model's)
  std::unique_ptr<World> world;
  ToolId plateId;
  DragState state;
  DragAverager series;   // the drag force at drag.averageRate, recorded by the world's effect
  SurfaceProfile before; // the surface before the drag, and the particle volume after the insertion
  FieldProbe* probe = nullptr;  // owned by `world`; null when drag.fields is not given

  // the stepping of this call, from the insertion (or the resume) through the drag
  struct Stepping {
    Clock::time_point start;                   // wall clock when the world was ready
    double cpuStart = 0.0;                     // s, processCpuSeconds at `start`
    double dt = 0.0;                           // s, the drag's time step (fixed during it)
    int64_t firstStep = 0, begunAheadAtStart = 0;
    double nextCheckpoint = 1e300;             // s of world time; 1e300: none
    double maxOverlap = 0.0;                   // m, sampled every kOverlapEvery steps
    // the state's wall times when this call began (< 0: unknown, see DragState)
    double wallBefore = 0.0, dragWallBefore = 0.0;
  } stepping;
};

// The plate's axis-aligned bounds in the world at its starting position (DragState x0, y0, z0).
Aabb plateStartBounds(const PlateDragRun& run);

// ---------------------------------------------------------------- 2. the insertion

// The drag's world from the bed: the bed's checkpoint loaded (at the drag's own time step when
// `atOtherSettings`: a bed prepared elsewhere, PlateDragOptions::bedDir); the plate placed with
// its lowest point drag.depth below the bed's measured free surface; the surface before the
// drag measured in the plate's band; the particles the plate's box would cut removed (the
// paper's plate stood in the container while the bed was made; this leaves the same packing
// around it, minus the particles in its volume) and the particle volume counted; the plate
// added, at rest for drag.relaxTime and then ramping to drag.speed; the field probe and the
// drag recorder attached; surface_before.csv written. Any earlier drag.ckpt is removed.
// Before any of it changes the bed, the plate is checked against the bed's measured surface
// (checkPlateOnBed, study/plate_drag_checks.hpp): an error, naming the key, when the tip
// would be at or below the floor, and with run.options.warningsAreErrors on a warning.
Status insertPlate(PlateDragRun& run, const RunReport& bed, bool atOtherSettings);

// Whether the run's folder holds a stopped drag to take up (drag.ckpt and drag_state.json).
bool hasStoppedDrag(const PlateDragRun& run);

// The world of a stopped drag: its checkpoint with the plate, the probe and the recorder as
// they were, and its state, series and surface before read back from the folder.
Status resumePlateDrag(PlateDragRun& run, const RunReport& bed);

// ---------------------------------------------------------------- 3. the relax, 4. the drag

// steps between samples of the largest overlap during the relax and the drag
inline constexpr int64_t kOverlapEvery = 50;

enum class PhaseEnd {
  Finished,
  Stopped,  // at options.wallLimit or on a stop request, with the drag's checkpoint written
};

// The world's time at which the drag reaches drag.distance: the ramp covers V t_a / 2, the
// rest is at V.
double dragEndTime(const PlateDragRun& run);

// Steps the world through the plate's rest, to the first of the drag's regular stops at or
// after the drag's start (an overlap sample every kOverlapEvery steps, a checkpoint): so the
// relax and the drag step in the same calls as one loop would (World::step fuses the steps of
// one call), and the series records from state.tStart on, whichever phase steps. A resumed
// drag past its rest takes no step.
Result<PhaseEnd> relaxPlate(PlateDragRun& run);

// What the drag's stepping did.
struct DragTotals {
  PhaseEnd end = PhaseEnd::Finished;  // Stopped: nothing below is set
  int64_t steps = 0;             // steps of the whole drag, the rest included, resumed or not
  int64_t stepsThisCall = 0, stepsBegunAhead = 0;  // PlateDragResult's
  double seconds = 0.0, cpuSeconds = 0.0;  // this call's stepping (wall, process CPU)
  double dragWallTime = 0.0;     // s, the stepping of every call (this one's where unknown)
  double maxOverlapOverD = 0.0;  // the largest sampled overlap over the mean diameter
};

// Steps the world to dragEndTime, checkpointing every drag.checkpointInterval; then finishes
// the field probe.
Result<DragTotals> dragPlate(PlateDragRun& run);

// ---------------------------------------------------------------- 5. the measures

// The plate's swept section, where phi_f is measured (paper §4).
struct SweptSection {
  double x0 = 0.0;              // m, the plate's start: drag.phiRanges are behind it
  double width = 0.0;           // m, the plate's extent across the drag (y)
  double containerWidth = 0.0;  // m, the width W the full-width surface is averaged over
};

struct PlateDragMeasures {
  DragSummary drag;           // <F_D>, sigma_F, F_max, F_D at the yield distance
  SurfaceProfile after;       // the surface after the drag, with its particle volume
  std::vector<double> phiF;   // one per drag.phiRanges
  // the same balance with the particle volume each section gained or lost counted; empty
  // when `before` has no volume (a run resumed from files written without it)
  std::vector<double> phiFCounted;
  // The measures above that could not be computed, NaN there, by their summary.json key
  // ("mean_drag_N", "fmax_over_f10", "phi_f_1", "phi_f_counted_0"), each with why: a window
  // without samples, a range without bins, a ratio over 0, a phi_f outside the packing
  // fractions a bed can have (kMinPacking-kMaxPacking, study/plate_drag_checks.hpp).
  std::map<std::string, std::string> invalid;
};

// The measures of a drag series and its surface change. The force measures are
// summarizeDrag's over drag.steadyFrom-steadyTo and drag.yieldDistance. phi_f, per x range:
// the cross-section the plate swept, width x depth, keeps its particles, and its bulk volume
// changes by W dh_W per unit length, where dh_W is the mean change of the full-width surface
// (the trough and the berms beside it), so phi_f (w d + W dh_W) = phi_0 w d; counted, the
// particle area change dv / (n bin) is added on the right (volumeFractionAfterDragCounted).
// `before` and `after` are profiles on the same x bins of width `bin`.
PlateDragMeasures measurePlateDrag(const PlateDragSpec& drag, double phi0,
                                   const std::vector<DragSample>& series,
                                   const SurfaceProfile& before, SurfaceProfile after, double bin,
                                   const SweptSection& section);

// The measures of a run after its drag: the surface after, measured from its world on the
// bins of the surface before, then the measures above.
PlateDragMeasures measurePlateDrag(const PlateDragRun& run, double phi0);

// The measures into the result that summary.json reports: the force measures, phi_f (both
// ways) and why any of them could not be computed.
void takeMeasures(const PlateDragMeasures& measures, PlateDragResult& result);

// ---------------------------------------------------------------- 6. the outputs

// Writes drag.csv and surface_after.csv, then summary.json (its presence marks a finished
// run: written last), and removes the drag's checkpoint and state. `result` holds what the
// summary reports; `bedFolder` is where the bed is.
Status writePlateDragOutputs(const PlateDragRun& run, const PlateDragResult& result,
                             const PlateDragMeasures& measures, const std::string& bedFolder);

// The text of summary.json (docs/config.md, "Outputs of one drag"). A measure that is NaN in
// `result` is null, with <key>_invalid_reason beside it from result.invalid.
std::string plateDragSummaryJson(const PlateDragRun& run, const PlateDragResult& result,
                                 const PlateDragMeasures& measures, const std::string& bedFolder);

// The result of a finished run, read back from its summary.json (what the sweep and the
// accuracy study read of it); `drag` says how many phi_f ranges there are.
PlateDragResult readFinishedPlateDrag(const std::string& summaryPath, const PlateDragSpec& drag);

}  // namespace dem
