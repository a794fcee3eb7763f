#pragma once
// The particles of a scene's bed, known before the scene runs: from the falling bed's size
// distribution, or from its bed file, read and checked whole as the run will read it. The
// cost estimate, the time step and where a scene sits on the accuracy study need them before
// the first step, and a bed file with an error stops the program before any of it runs.
#include <cstdint>
#include <vector>

#include "dem/error.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/particle_state.hpp"

namespace dem {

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

// One particle per material of the bed, its lightest: what computeTimeStepLimits needs to
// size the step as the run will (the run takes the lightest particle of each material).
ParticleState lightestParticles(const Model& m, const BedSizes& s);

}  // namespace dem
