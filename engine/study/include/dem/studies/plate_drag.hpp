#pragma once
// The plate-drag experiment of Kobayakawa et al. (2018), end to end: a bed prepared by the
// falling method (once per packing, saved and reused), a tool (the plate) inserted with its
// lower tip at a depth below the measured free surface, the paper's ramp to constant speed,
// the drag force averaged at 200 Hz, and the paper's measures (§4): <F_D>, sigma_F, F_max over
// the initial-yield window and F_D at its end, phi_0, Z, phi_f from the trough. A sweep runs a
// list of packings and fits phi_c (Figs. 3, 5, 6).
//
// Output folder of one run:
//   bed/            the prepared bed (bed.ckpt, bed.json), see dem/run.hpp
//   drag.csv        t_s, X_m, Fx_N, Fy_N, Fz_N at the averaging rate
//   surface_before.csv, surface_after.csv   free surface along x in the plate's band (h_m)
//                   and over the container's width, and the particle volume per x bin
//   drag.ckpt       periodic checkpoint of the drag (resume)
//   summary.json    written last: its presence marks a finished run (keys: see docs)
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/fields.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"

namespace dem {

struct PlateDragSpec {
  std::string tool;             // name of the tool in the scene's tools: list
  double depth = 0.0;           // m, lower tip below the measured free surface
  double speed = 0.0;           // m/s, final drag speed V (+x)
  double rampTime = 0.0;        // s, uniform acceleration from rest to V
  double distance = 0.0;        // m, total plate displacement
  double relaxTime = 0.0;       // s, rest after inserting the plate, before the drag
  double steadyFrom = 0.0, steadyTo = 0.0;  // m of X: the steady window
  double yieldDistance = 0.0;   // m: F_max over X in [0, this], and F_D at this X
  double averageRate = 200.0;   // Hz
  std::vector<std::array<double, 2>> phiRanges;  // m, x ranges behind the start, for phi_f
  double profileBin = 0.0;      // m, x bin of the surface profile (0: two mean diameters)
  double checkpointInterval = 0.0;  // s of drag between checkpoints (0: none)
  // Continuum fields during the drag (analysis/fields_probe.hpp); absent: no probe, no cost.
  std::optional<FieldSpec> fields;
};

struct Packing {
  double muS0 = 0.0, muR0 = 0.0;
  uint64_t seed = 1;
  int layers = 0;  // 0: the scene's bed.falling.layers
  // the insertion region, when this packing has its own (a denser cloud packs looser)
  std::optional<Aabb> region;
};

// Where a plate_drag key was written, for the checks' messages (study/plate_drag_checks.hpp):
// "file:line: plate_drag.depth_mm", and whether its lengths were written in mm.
struct PlateDragKeyOrigin {
  std::string where;
  bool mm = false;
};
// By the key's name without _mm: "depth", "steady_window", "phi_f_ranges[1]",
// "fields.window", and "tool.position" for the dragged tool's position in tools:. A key not
// here (a config made in code) is named "file: plate_drag.key".
using PlateDragKeys = std::map<std::string, PlateDragKeyOrigin>;

struct PlateDragConfig {
  std::string file;
  Scene scene;                  // the scene file's model, bed, run and outputs
  PlateDragSpec drag;
  std::vector<Packing> sweep;   // empty: the model's own packing only
  PlateDragKeys keys;
  // what checkPlateDragConfig warned of at loading (a fast drag, a window in the ramp), each a
  // whole message; printed by the program, refused with PlateDragOptions::warningsAreErrors
  std::vector<std::string> warnings;
};

// Reads a scene YAML with its plate_drag: (and optional sweep:) section, and refuses one
// whose drag cannot give its measures (checkPlateDragConfig's errors, every one in the message,
// one per line).
Result<PlateDragConfig> loadPlateDragConfig(const std::string& path);

struct PlateDragOptions {
  std::string outDir;
  bool resume = true;      // reuse the bed, continue from drag.ckpt, keep a finished summary
  bool overwrite = false;  // redo a finished run
  int threads = 0;
  bool quiet = false;
  // A folder holding a prepared bed (bed.ckpt and bed.json, as ensureBed writes them) to drag
  // through instead of preparing or reusing <outDir>/bed. The bed is used as it is, even when
  // it was prepared with another time step or contact stiffness (the accuracy study drags
  // through one bed at several settings): the drag's own time step is applied after loading,
  // and the insertion relax (relaxTime) lets the overlaps adjust to the drag's k_n. The
  // effects must match the bed's (the checkpoint refuses others); the Verlet skin stays the
  // bed's. Empty: the run's own bed.
  std::string bedDir;
  // With bedDir: the bed must be the one this scene would prepare itself (bed.json's
  // bed_fingerprint against bedFingerprint: the bed spec, materials and pairs, walls, gravity,
  // effects, time step and neighbour settings), so that only the tools and the drag differ.
  // A tool-shape study drags each of its tool variants through one saved bed this way
  // (dem_plate_drag --bed). Off for the accuracy study, whose time-step and k_n points drag
  // through the reference bed at other settings on purpose.
  bool bedDirSameScene = false;
  // Sweep only: the packings (indices into cfg.sweep) to run, in this order; empty runs them
  // all. A partial sweep writes no fit: split a sweep across processes or machines with it,
  // then run the full sweep, which reads the finished packings back and fits them.
  std::vector<int> packings;
  // Wall-clock seconds this call may spend dragging (< 0: no limit). Past it the run writes
  // its checkpoint and returns with `interrupted` set; the same call again resumes it (a
  // batch queue's time limit, or a test of the resume). A stop request (SIGINT or SIGTERM in
  // the tools: dem/stop_request.hpp) does the same at the next step.
  double wallLimit = -1.0;
  // Sweep only: run nothing; fit the packings that have finished (summary.json) and list the
  // others as missing in sweep_fit.json (a sweep still running elsewhere, or cut short).
  bool collectOnly = false;
  // Refuse a run the checks only warn of (study/plate_drag_checks.hpp: a drag faster than
  // quasi-static, a steady window inside the ramp): dem_plate_drag --warnings-as-errors.
  bool warningsAreErrors = false;
};

struct PlateDragResult {
  std::string outDir;
  bool alreadyFinished = false;
  bool interrupted = false;  // stopped at opt.wallLimit or on request with a checkpoint; no summary
  int64_t particles = 0;
  double dt = 0.0;
  int64_t steps = 0;        // drag steps (insertion relax included)
  double phi0 = 0.0, Z = 0.0;
  std::string bedEngineVersion;  // the build that prepared the bed (RunReport), "" if unrecorded
  double meanDrag = 0.0, sigmaDrag = 0.0, sigmaOverMean = 0.0;
  double fmax = 0.0, f10 = 0.0, fmaxOverF10 = 0.0;
  std::vector<double> phiF;  // one per x range
  // phi_f by the same balance with the particle volume each section gained or lost counted
  // (volumeFractionAfterDragCounted); empty for a run resumed from files without the count
  std::vector<double> phiFCounted;
  double wallTime = 0.0, particleStepsPerSecond = 0.0;
  // This call's drag particle-steps per second of the process's CPU time (all its threads).
  // Time the process was stopped or waiting for a core does not count, as it does in the
  // wall-clock rate above, so on a shared machine this is the one to compare. With `threads`
  // threads that keep their cores busy (OpenMP's threads spin at its barriers) the drag's
  // rate on cores of its own is about threads x this. 0 where not measured.
  double particleStepsPerCpuSecond = 0.0;
  int threads = 0;
  // This call's drag steps, and those of them that the step before began (World::step: its
  // half-kick and drift in the step before's pair forces' region); the rest are the steps
  // where something looked at the particles (the overlap samples, the field probe's samples,
  // checkpoints)
  int64_t stepsThisCall = 0, stepsBegunAhead = 0;
  int64_t removedForInsertion = 0;
  double dragWallTime = 0.0;       // s, the drag loop alone (wallTime includes the bed)
  double bedWallTime = 0.0;        // s, preparing the bed in this call (0: reused)
  // Largest overlap seen during the drag (particle pairs, walls and the plate; sampled every
  // kOverlapEvery steps) over the mean particle diameter.
  double maxOverlapOverD = 0.0;
  double peakMemoryBytes = 0.0;    // peak resident memory of the process (VmHWM) at the end
  // The measures that could not be computed (NaN above, null in summary.json), by their
  // summary.json key ("mean_drag_N", "phi_f_2"), each with why: summary.json writes it as
  // <key>_invalid_reason and the program prints "n/a (reason)". Never a 0 for a missing value.
  std::map<std::string, std::string> invalid;
};

// One drag of one packing (the model's, or `packing` when given): the sequence of the phases
// in study/plate_drag_phases.hpp.
Result<PlateDragResult> runPlateDrag(const PlateDragConfig& cfg, const PlateDragOptions& opt,
                                     const Packing* packing = nullptr);

struct SweepResult {
  std::vector<PlateDragResult> runs;
  bool interrupted = false;  // the last run stopped (wall limit, stop request); no fit
  std::vector<int> missing;  // collectOnly: packings without a finished run
  double phiC = 0.0, phiCErr = 0.0;  // NaN where n/a: phiCInvalid says why
  std::string phiCInvalid;  // why phi_c (or, with two packings, its error) is n/a; "" when both are numbers
};

// Every packing of cfg.sweep (or opt.packings), each in <outDir>/packing_<k>, then sweep.csv and
// sweep_fit.json when all of them ran.
Result<SweepResult> runPlateDragSweep(const PlateDragConfig& cfg, const PlateDragOptions& opt);

// The dragged tool's cost, measured on the scene's own mesh (plate_drag_tool_cost.cpp): a
// lattice block of the bed's median particles around the tool's submerged part, timed with
// and without the tool moving at the drag speed (its contact pass, its culls and the
// neighbour rebuilds its motion forces); and the mesh's fineness against the particles.
struct ToolCostEstimate {
  std::string name;
  std::size_t triangles = 0;
  double meanEdge = 0.0;            // m
  double perFootprint = 0.0;        // triangles per pi r^2 of the median particle
  double curvatureRadius = 0.0;     // m, median over the smoothly curved edges; inf: flat
  // the triangle edge whose facets sag 1e-3 d from the curved surface, m (inf: flat, any
  // size), and about how many triangles of it the surface takes (0: flat)
  double sameForcesEdge = 0.0, sameForcesTriangles = 0.0;
  bool tooFine = false;             // > 4 triangles per footprint and edges < half of that
  bool calibrated = false;          // the block ran
  int64_t blockParticles = 0;
  double widthScale = 1.0;          // a wide tool's block is a slice of it, scaled up by this
  double secondsPerStep = 0.0;      // the tool's cost per drag step
};
ToolCostEstimate estimateToolCost(const Model& scene, const PlateDragSpec& drag,
                                  const BedSizes& bed, double dt);

// Cost of the scene before running: particles, steps, memory, projected wall time at the
// measured speed of this machine (a short calibration run of the scene's own contact model,
// and one of its tool).
// A bed file is read for it (errors name the file and line, before anything runs).
struct PlateDragEstimate {
  int64_t particles = 0;
  double dt = 0.0;
  int64_t prepareSteps = 0, dragSteps = 0;
  double particleSteps = 0.0;
  double memoryBytes = 0.0;
  double measuredParticleStepsPerSecond = 0.0;
  double projectedSeconds = 0.0;   // with the tool's share (toolSeconds)
  ToolCostEstimate tool;
  double toolSeconds = 0.0;        // the tool's share of the projection
  // the calibration block (a bed at rest; plate_drag_estimate.cpp): its particles and its
  // touching pairs after the warm-up and after the timed steps (they should not change)
  int64_t calibrationParticles = 0;
  std::size_t calibrationContactsBefore = 0, calibrationContactsAfter = 0;
  // the bed's particles (a falling bed's size distribution, or its file's): where the scene
  // sits on the accuracy study (placeOnAccuracyStudy)
  BedSizes bed;
};
// The name of the calibration block in point.json and study.csv: "rest_layers" (a bed at
// rest; "moving_fcc", the block before it, in studies estimated earlier)
inline constexpr const char* kCalibrationBlock = "rest_layers";
// With `bedDir` (PlateDragOptions::bedDir), the drag of one run through the bed prepared
// there: its particles (bed.json), no preparation.
Result<PlateDragEstimate> estimatePlateDrag(const PlateDragConfig& cfg, int threads,
                                            const std::string& bedDir = "");

}  // namespace dem
