#pragma once
// Bed preparation by the falling method (Kobayakawa et al. 2018 §3): particles at random
// non-overlapping positions in a region, random initial velocities, fall and settle under
// gravity with the packing friction (mu_s0, mu_r0, which set phi_0), then the run friction
// (mu_s, mu_r) is switched on and the bed relaxes until its kinetic energy per particle is
// below a threshold.
#include <functional>
#include <memory>
#include <string>

#include "dem/error.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"

namespace dem {

struct BedReport {
  int64_t particles = 0;
  double settleTime = 0.0;   // s simulated with packing friction
  double relaxTime = 0.0;    // s simulated with run friction
  bool settled = false;      // kinetic energy fell below the threshold in both phases
  double kineticPerParticle = 0.0;  // J, at the end
  bool interrupted = false;  // stopped at a checkpoint (BedCheckpoints::stop); not finished
  bool resumed = false;      // continued from a checkpoint of an earlier call
};

// Checkpoints of a long preparation. Every spec.checkpointInterval s of simulated time the
// world goes to `path` and the phase it is in to `path` + ".json" (with `fingerprint`); a
// preparation that finds both, with the same fingerprint, continues from them bit for bit
// (the insertion and the steps before are not repeated). After each save `stop` is asked;
// true ends the preparation there, interrupted. The caller removes the files once the bed
// is kept (removeBedCheckpoint).
struct BedCheckpoints {
  std::string path;
  std::string fingerprint;
  std::shared_ptr<const Model> model;  // the world's, to load a saved one
  std::function<bool()> stop;
};
void removeBedCheckpoint(const BedCheckpoints& c);

// Called every few hundred steps: phase name, simulated time in the phase, its limit, and
// kinetic energy per particle. Used for progress bars.
using BedProgress = std::function<void(const char* phase, double t, double tMax, double ke)>;

// Inserts spec.count particles at random, non-overlapping positions in spec.region (random
// sequential addition; an error says so when the region is too small to hold them).
Status insertRandomParticles(World& w, const FallingBedSpec& spec);

// How long each batch of a layered pour but the last falls before the next is poured: twice
// the time a grain at the top of its slab needs to reach the slab's floor under gravity g
// (0 for one layer or no gravity).
double layerHoldTime(const FallingBedSpec& spec, double g);

// Inserts, settles and relaxes; the world ends at rest with the model's friction. With
// checkpoints, `w` may be replaced by the saved world it resumes from.
Result<BedReport> prepareFallingBed(World& w, const FallingBedSpec& spec,
                                    const BedProgress& progress = {},
                                    const BedCheckpoints* checkpoints = nullptr);

}  // namespace dem
