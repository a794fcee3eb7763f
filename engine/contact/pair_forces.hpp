#pragma once
// Particle-particle contact forces over the Verlet half list. Particles are cut into chunks of
// at most kPairChunk slots (Morton-sorted, so a chunk is a compact region of space); a
// chunk's pairs are the rows its particles own, a contiguous range of the list. Each thread
// takes a contiguous run of chunks, balanced by work, and, chunk by chunk:
//  1. picks the touching pairs (distance test, indices compacted, where their last history
//     is beside them) and evaluates the contact law for those only, in one branch-free loop
//     that vectorises; each contact's result goes to the next slot of the thread's own
//     result arena (sized by contacts, not pairs; no races, no atomics), its history to the
//     same slot of the thread's history block (pair_history.hpp); a pair out of contact
//     writes none, so its history is dropped;
//  2. sums each of the chunk's particles' own row (its contacts are consecutive slots) into
//     its force and torque: the first part of its sum, in ascending partner id;
//  3. completes, for every particle whose pairs are now all evaluated, its sum with its
//     in-pairs in ascending owner id (neighbor_list.hpp), read through posOf (a pair out of
//     contact reads the zero result).
// Summing right after evaluating keeps a chunk's results in cache: on a bed too large for the
// caches, a separate gather pass read them back from memory (the step was bound by memory
// bandwidth). Particles with pairs on two threads' chunks are summed after one barrier.
// Where a result is stored and when it is summed depend on the thread count; what is summed,
// and in which order, does not, so forces are bit-identical for any thread count.
// The sub-models a scene uses pick one compiled kernel from the table in pair_forces.cpp;
// a disabled sub-model costs no branch and no history or buffer memory.
#include <cstdint>

#include "contact/contact_law.hpp"
#include "contact/pair_buffer.hpp"
#include "contact/pair_history.hpp"
#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

struct PairVariant;  // one compiled kernel's parts (pair_forces.cpp)

// Where a thread's arena (or history block) is, for the sums (entry t + 1 for thread t;
// entry 0 is the zero result, or the zero history): planned sums read their own thread's
// arena (its entry is refreshed when the arena grows) and the zero result, deferred sums any
// arena after the barrier; the last history is read from any thread's block.
struct BlockView {
  const void* base;
  int64_t cap;
};

// One thread's part of an evaluation, on a cache line of its own (each thread writes its
// counts every chunk): its chunks, whether they are the plan's, what it counted, and its
// seconds in the region (the step pipeline times them; with the plan's team they weigh the
// next plan's split, pair_plan.hpp).
struct alignas(64) PairThreadPass {
  int64_t firstChunk = 0, endChunk = 0;
  int threads = 1;  // the team's size
  bool planned = false;
  int64_t contacts = 0, runBlocks = 0, gatherBlocks = 0;
  double seconds = 0.0;
};

// One evaluation of the pair forces, which the step pipeline (world/step_pipeline.cpp) runs
// in its parallel region, in this order:
//   beginPairForces            one thread, before the region: the plan, the kernel variant,
//                              the team to run with (threads)
//   in the region, each thread t of the team of nt:
//     beginPairThread(t, nt)   its chunks (PairThreadPass) and its arena made ready
//     pairChunk(t, c)          for each of its chunks in order: the touching pairs, the law,
//                              the chunk's own rows summed, and the plan's sums after c
//     (a barrier: every thread's chunks are evaluated)
//     pairDeferredSums(t, nt)  the sums of particles with pairs on two threads' chunks
//   finishPairForces           one thread, after every thread is done: the history swap,
//                              the counts, the paces; after it the forces are the pair sums
// Between finishPairForces and the next evaluation's beginPairThread, pairVariantServesNext
// says whether the next evaluation may skip beginPairForces (the same list, plan and
// variant): then the pipeline runs it in the same region.
struct PairEvaluation {
  ParticleState* particles = nullptr;
  const NeighborList* list = nullptr;
  PairHistory* history = nullptr;
  PairForceBuffer* buffer = nullptr;
  PairTableView table;
  double dt = 0.0;
  // set by beginPairForces
  int threads = 1;  // the team to run it with (1: no parallel region)
  const PairVariant* variant = nullptr;
  bool sparse = false;
  int64_t carried = 0;  // pairs with carried history, before the list's first evaluation
  int team = 1;         // the team that ran it (beginPairThread)
  BlockView results[kMaxPairThreads + 1] = {};
  BlockView lastHistory[kMaxPairThreads + 1] = {};
  PairThreadPass pass[kMaxPairThreads];
};

// The compiled kernel for a scene's sub-models and pair-result precision. Rolling requires
// rotation (Model::validate checks).
struct PairKernelChoice {
  const PairVariant* dense;   // in-pairs out of contact add their zero result
  const PairVariant* sparse;  // ... are skipped (PairForceBuffer::sparseBelow)
  int historyWidth;           // doubles of history per contact
};
PairKernelChoice selectPairKernel(const EffectSet& effects, PairResultPrecision precision);

void beginPairForces(PairEvaluation& e, const PairKernelChoice& kernel);
void beginPairThread(PairEvaluation& e, int t, int nt);
void pairChunk(PairEvaluation& e, int t, int64_t c);
void pairDeferredSums(PairEvaluation& e, int t, int nt);
void finishPairForces(PairEvaluation& e);
bool pairVariantServesNext(const PairEvaluation& e);

}  // namespace dem
