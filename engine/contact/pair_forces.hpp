#pragma once
// Particle-particle contact forces over the Verlet half list. Particles are cut into chunks of
// kPairChunk slots (Morton-sorted, so a chunk is a compact region of space); a chunk's pairs
// are the rows its particles own, a contiguous range of the list. Each thread takes a
// contiguous run of chunks and, chunk by chunk:
//  1. picks the touching pairs (distance test, indices compacted) and evaluates the contact
//     law for those only, in one branch-free loop that vectorises; each contact's result goes
//     to its own buffer slot (no races, no atomics), and pairs out of contact drop their
//     history;
//  2. sums, for every particle whose pairs are now all evaluated, its pairs in an order fixed
//     by ids (see neighbor_list.hpp), reading a pair's slot through posOf; a pair out of
//     contact reads the zero slot 0.
// Summing right after evaluating keeps a chunk's results in cache: on a bed too large for the
// caches, a separate gather pass read them back from memory (the step was bound by memory
// bandwidth). Particles with pairs on two threads' chunks are summed after one barrier.
// Where a result is stored and when it is summed depend on the thread count; what is summed,
// and in which order, does not, so forces are bit-identical for any thread count.
// The sub-models a scene uses pick one compiled kernel from the table in pair_forces.cpp;
// a disabled sub-model costs no branch and no history or buffer memory.
#include <vector>

#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

// Particles per chunk: a chunk's particles, pairs, history and results fit in a core's L2.
inline constexpr int64_t kPairChunk = 1024;

// Per-contact results, slot 0 always zero; a chunk's contacts in the slots that follow
// 1 + the index of its first pair:
// force on the owner f, and the torque directions per unit lever arm (contact_law.hpp) as
// the owner's to = ut + ur and the partner's tp = ut - ur (T = r to, T = r tp, Eq. 6).
// to is allocated only with rotation, tp only with rolling (without rolling tp = to = ut).
struct PairForceBuffer {
  std::vector<double> fx, fy, fz, tox, toy, toz, tpx, tpy, tpz;
  // per list pair: its slot this step (0: not touching). Between steps posOf[k] != 0 also
  // says the pair touched at the last evaluation (it may still carry history).
  std::vector<int32_t> posOf;
  // per thread: the touching pairs of the chunk in hand (a chunk's pairs at most)
  std::vector<std::vector<int32_t>> touching;
  std::size_t contacts = 0;  // touching pairs at the last compute
  // the gather plan for planThreads threads (0: none yet), rebuilt with the list: particles
  // summed after chunk c are planOrder[planStart[c] .. planStart[c + 1]); planDeferred after
  // the barrier
  int planThreads = 0;
  std::vector<int32_t> planStart, planOrder, planDeferred;
  // Bytes held (vector capacities).
  std::size_t bytes() const;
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
  PairKernel forces;  // overwrites particle forces (and torques) with the pair sums
  int historyWidth;   // doubles of history per pair
};

// The kernel for a scene's effects. Rolling requires rotation (Model::validate checks).
PairKernelChoice selectPairKernel(const EffectSet& effects);

// Sizes the buffer for the list (called after each rebuild): every pair is taken to have
// touched at the last evaluation, so that history carried into the new list is dropped the
// first time its pair is found open.
void resizePairBuffer(PairForceBuffer& b, std::size_t pairs);

}  // namespace dem
