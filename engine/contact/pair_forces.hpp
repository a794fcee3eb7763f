#pragma once
// Particle-particle contact forces over the Verlet half list, in two passes:
//  1. every pair computes its force and torque directions into its own slot (no races, so
//     the loop is a flat parallel loop over plain arrays, free of atomics);
//  2. every particle sums its pairs in ascending partner id (see neighbor_list.hpp).
// The sub-models a scene uses pick one compiled kernel from the table in pair_forces.cpp;
// a disabled sub-model costs no branch and no history memory.
#include <vector>

#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

// Per-pair results of pass 1: force on the owner, and the torque directions per unit lever
// arm ut, ur (contact_law.hpp). ut/ur are only allocated when rotation is on.
struct PairForceBuffer {
  std::vector<double> fx, fy, fz, utx, uty, utz, urx, ury, urz;
};

// Flat, read-only view of the pair table for the kernels.
struct PairTableView {
  const PairParams* rows = nullptr;
  int nMaterials = 0;
};

struct PairKernelArgs {
  ParticleState* particles;
  const NeighborList* list;
  PairHistory* history;
  PairForceBuffer* buffer;
  PairTableView table;
  double dt;
};

using PairKernel = void (*)(PairKernelArgs&);

struct PairKernelChoice {
  PairKernel compute;  // pass 1
  PairKernel gather;   // pass 2: overwrites particle forces (and torques) with pair sums
  int historyWidth;    // doubles of history per pair
};

// The kernel for a scene's effects. Rolling requires rotation (Model::validate checks).
PairKernelChoice selectPairKernel(const EffectSet& effects);

// Sizes the buffer for the list (called after each rebuild).
void resizePairBuffer(PairForceBuffer& b, std::size_t pairs, bool rotation);

}  // namespace dem
