#pragma once
// The scene runner behind the command-line program: prepare the bed (or reuse a prepared
// one), measure its packing, run the scene's duration with its outputs, and leave a final
// checkpoint, snapshot and summary.json in the output folder. Interrupted runs resume from
// their last checkpoint and end bit-identical to a run that never stopped.
//
// Files in the output folder:
//   bed.ckpt        the prepared bed (reused by later runs of the same bed, e.g. in a sweep)
//   bed.json        its preparation (settle/relax times) and packing (phi_0, Z), with a
//                   fingerprint of everything that shaped the bed
//   run.ckpt        the latest periodic checkpoint of the run (output.checkpoint_interval)
//   series.csv, particles.pvd, particles_NNNNNN.vtu   see output/output_effect.hpp
//   final.ckpt      the state at the end of the run
//   summary.json    written last; its presence marks a finished run
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"

namespace dem {

struct RunOptions {
  std::string outDir;      // output folder; empty: the scene's output.directory
  bool resume = false;     // continue from run.ckpt when the folder has one
  bool overwrite = false;  // replace a finished run (summary.json)
  int threads = 0;         // OpenMP threads (sets the process-wide count); 0: the default
  bool quiet = false;      // no progress lines or notes on stderr
  bool reuseBed = true;    // load bedCheckpoint instead of preparing when it fits the scene
  std::string bedCheckpoint;  // empty: <outDir>/bed.ckpt
  // Stops the run after this many simulated seconds of the run phase, as an interruption
  // would (no final checkpoint or summary); < 0: run the full duration. For tests and for
  // jobs with a wall-clock limit that resume later.
  double stopAfter = -1.0;
  // Stops a bed preparation at its first checkpoint (bed.falling.checkpoint_interval) after
  // this many wall-clock seconds, to be resumed by the next call; < 0: no limit.
  double bedWallLimit = -1.0;
};

struct RunReport {
  std::string outDir;
  bool finished = false;         // the full duration ran and summary.json was written
  bool alreadyFinished = false;  // summary.json existed (resume without overwrite): nothing ran
  bool bedReused = false;        // bed.ckpt was loaded instead of prepared
  bool resumed = false;          // continued from run.ckpt
  bool stoppedOnRequest = false; // a stop request (dem/stop_request.hpp) ended it at run.ckpt
  int64_t resumedFromStep = -1;
  int64_t particles = 0;
  double dt = 0.0;               // s
  double contactTime = 0.0;      // s, shortest binary contact
  double stableStepLimit = 0.0;  // s
  int64_t runStartStep = 0;      // the world's step counter when the run phase began
  int64_t steps = 0;             // steps of the run phase (its full duration)
  int64_t stepsThisProcess = 0;  // run-phase steps this call took
  double endTime = 0.0;          // s, the world's clock at the end
  double phi0 = 0.0, coordination = 0.0, surface = 0.0;  // packing of the bed (surface in m)
  double settleTime = 0.0, relaxTime = 0.0;              // s, bed preparation
  bool bedSettled = false;
  // the build that prepared the bed (dem::sourceVersion(), bed.json "engine_version"); empty
  // for a bed written before builds were recorded
  std::string bedEngineVersion;
  bool bedInterrupted = false;    // the preparation stopped at a checkpoint (bedWallLimit)
  bool bedResumed = false;        // the preparation continued from a checkpoint
  int64_t prepareSteps = 0;       // steps of bed preparation this call took (0: reused)
  double prepareWallTime = 0.0;   // s
  double wallTime = 0.0;          // s, this call
  // particles x steps / wall s of this call's run phase (of the preparation when the run
  // phase took no steps)
  double particleStepsPerSecond = 0.0;
};

// Runs the scene in opt.outDir (created if missing). Errors name the file and what went
// wrong; an Error never leaves a summary.json behind.
Result<RunReport> runScene(const Scene& scene, const RunOptions& opt);

// Prepares the scene's bed into <opt.outDir>/bed.ckpt (and bed.json with phi_0, Z and the
// free surface), or reuses the one there when it fits the scene. The report's packing fields
// (phi0, coordination, surface) and bed times are filled; nothing runs past the bed.
Result<RunReport> ensureBed(const Scene& scene, const RunOptions& opt);

// Loads a checkpoint the runner wrote during or at the end of a run (run.ckpt, final.ckpt):
// they carry the output effect's state, so it is added, inert, before loading.
Result<World> loadRunCheckpoint(const Scene& scene, const std::string& path);

// A fingerprint of everything that shapes a prepared bed (bed.json "bed_fingerprint"): the
// bed spec, materials and pairs, walls, gravity, effects, time step and neighbour settings;
// not the tools, the run or the outputs. A bed.ckpt is reused only for the same fingerprint.
std::string bedFingerprint(const Scene& scene);

// What a run will cost, before it starts.
struct CostEstimate {
  BedSizes sizes;            // the bed's particles: its size distribution's, or its file's
  int64_t particles = 0;     // sizes.count
  double contactTime = 0.0;  // s, the bed's lightest particles
  double stableStepLimit = 0.0;
  double dt = 0.0;           // s
  int64_t runSteps = 0;      // run.duration / dt
  int64_t prepareStepsMax = 0;  // the falling bed's settle + relax limits / dt (a file's: 0)
  double memoryBytes = 0.0;  // particles and a typical neighbour list, rough
};
Result<CostEstimate> estimateCost(const Scene& scene);

// The scene's settings that differ from the defaults, one "key = value" line each
// (materials and pair rows always), for the run log.
std::vector<std::string> nonDefaultSettings(const Scene& scene);

}  // namespace dem
