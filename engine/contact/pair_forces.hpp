#pragma once
// Particle-particle contact forces over the Verlet half list, in two passes:
//  1. compute: each thread takes a fixed share of the list's pairs, picks the touching ones
//     (distance test, indices compacted) and evaluates the contact law for those only, in one
//     branch-free loop that vectorises; each contact's result goes to its own buffer slot
//     (no races, no atomics), and pairs out of contact drop their history;
//  2. gather: every particle sums its pairs in an order fixed by ids (see neighbor_list.hpp),
//     reading a pair's slot through posOf; a pair out of contact reads the zero slot 0.
// Where a result is stored depends on the thread count; what is summed, and in which order,
// does not, so forces are bit-identical for any thread count.
// The sub-models a scene uses pick one compiled kernel from the table in pair_forces.cpp;
// a disabled sub-model costs no branch and no history or buffer memory.
#include <vector>

#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

// Per-contact results of pass 1, slot 0 always zero, contacts in slots 1..contacts:
// force on the owner f, and the torque directions per unit lever arm (contact_law.hpp) as
// the owner's to = ut + ur and the partner's tp = ut - ur (T = r to, T = r tp, Eq. 6).
// to is allocated only with rotation, tp only with rolling (without rolling tp = to = ut).
struct PairForceBuffer {
  std::vector<double> fx, fy, fz, tox, toy, toz, tpx, tpy, tpz;
  // per list pair: its slot this step (0: not touching). Between steps posOf[k] != 0 also
  // says the pair touched at the last evaluation (it may still carry history).
  std::vector<int32_t> posOf;
  // per list pair: the touching pairs, compacted within each thread's share of the list
  std::vector<int32_t> touching;
  std::size_t contacts = 0;  // touching pairs at the last compute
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

// Sizes the buffer for the list (called after each rebuild): every pair is taken to have
// touched at the last evaluation, so that history carried into the new list is dropped the
// first time its pair is found open.
void resizePairBuffer(PairForceBuffer& b, std::size_t pairs);

}  // namespace dem
