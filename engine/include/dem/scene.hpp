#pragma once
// A scene description: a scene file's whole content. The physics is the compiled Model
// (dem/model.hpp), shared by every World made from it; beside it, how the scene is run: the
// bed to prepare, how long to run after it, and the files to write. Worlds never see these
// (a host that prepares its own bed and steps its own way needs only the Model).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/size_distribution.hpp"

namespace dem {

// The falling method (paper §3): random non-overlapping positions, random velocities, fall
// and settle under gravity with packing friction, then switch to the run friction and relax.
struct FallingBedSpec {
  int64_t count = 0;
  Aabb region;                    // where particles are inserted
  SizeDistribution sizes;
  int material = -1;
  uint64_t seed = 1;
  double initialSpeed = 0.0;      // m/s, random direction, uniform magnitude in [0, this]
  double muS0 = 0.0, muR0 = 0.0;  // friction during packing (sets phi_0)
  double settleTime = 0.0;        // s of falling with packing friction before the switch
  double relaxKinetic = 0.0;      // J per particle: relaxation ends below this
  double maxRelaxTime = 0.0;      // s, relaxation gives up (and says so) after this
  // The count is poured in this many equal batches, each inserted in a slab 1/layers of the
  // region's height just above the particles already there, once the batch before it has
  // had time to land. Each slab is filled as densely as the whole region would be, so layers
  // let a region too low to hold the count in one cloud pour it as dense clouds; with high
  // packing friction a denser cloud packs looser (docs/results_notes.md). 1 is the classic
  // falling method (one cloud filling the region).
  int layers = 1;
  // s simulated between checkpoints of the preparation (0: none); an interrupted preparation
  // resumes from the last one. Does not shape the bed (not in its fingerprint).
  double checkpointInterval = 0.0;
};

// A bed read from a plain particle file: columns x y z radius [vx vy vz] [material].
struct FileBedSpec {
  std::string path;
  int material = -1;  // used when the file has no material column
  double density = 0.0;
};

struct BedSpec {
  enum class Source { None, Falling, File };
  Source source = Source::None;
  FallingBedSpec falling;
  FileBedSpec file;
};

struct OutputSpec {
  std::string directory;         // empty: no files
  double vtuInterval = 0.0;      // s between .vtu snapshots; 0: none
  double seriesInterval = 0.0;   // s between rows of series.csv; 0: none
  double checkpointInterval = 0.0;  // s between checkpoints; 0: only at the end
  double progressInterval = 2.0;    // wall-clock s between progress lines; 0: silent
};

struct RunSpec {
  double duration = 0.0;  // s of simulated time after bed preparation
};

struct Scene {
  std::shared_ptr<const Model> model;
  BedSpec bed;
  RunSpec run;
  OutputSpec output;
};

// Reads a scene file: the model (as loadModel) and its bed:, run: and output: sections.
// Errors name the file, line, key and what was expected.
Result<Scene> loadScene(const std::string& path);
Result<Scene> loadSceneFromString(const std::string& yaml, const std::string& name = "<string>");

// The particles of a scene's bed, known before the scene runs: from the falling bed's size
// distribution, or from its bed file, read and checked whole as the run will read it. The
// cost estimate, the time step and where a scene sits on the accuracy study need them before
// the first step, and a bed file with an error stops the program before any of it runs.
struct BedSizes {
  int64_t count = 0;
  double dMin = 0.0, dMedian = 0.0, dMax = 0.0;  // diameters, m; the median by number
  int material = -1;  // the material most of its particles have (the lowest index on a tie)
  // per material index: the smallest radius of the bed's particles of that material (0: none).
  // A material's density is fixed, so that particle is its lightest, which sets the shortest
  // contact of its pairs (integrate/time_step.hpp).
  std::vector<double> rMinOf;
};

// The falling bed's, from its size distribution: no file is read.
BedSizes fallingBedSizes(const Model& m, const FallingBedSpec& f);

// The scene's bed: the falling bed's, or its bed file's (read; errors name the file and the
// line, as the run's would). An error when the scene gives no bed.
Result<BedSizes> bedSizes(const Scene& scene);

}  // namespace dem
