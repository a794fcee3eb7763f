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
#include <type_traits>
#include <vector>

#include "contact/pair_history.hpp"
#include "core/thread_split.hpp"
#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

// Particles per chunk at most: a chunk's particles, pairs, history and results fit in a
// core's L2. Each thread holds scratch for one chunk (its pair lists and, with rolling, its
// owners' torques): at 1024 that was 28 B per particle of a 10,000-particle bed at 2 threads,
// at 512 it is half, for the same speed within the noise (docs/performance.md#memory-cuts).
inline constexpr int64_t kPairChunk = 512;

// Beds of at least this many particles take the large-bed path of the pair forces: the
// partners' state and the far in-pair results are prefetched (pair_forces.cpp). On a bed
// that fits in the caches a prefetch only costs instructions on 1 thread; the threshold
// lies between the 15,000 (no gain measured) and the 1e5 (0.65x the pair forces' time)
// (docs/performance.md#prefetch). On a smaller bed split between threads, the chunks with a
// partner in another thread's run prefetch it (docs/performance.md#prefetch-at-cut).
inline constexpr int64_t kPrefetchMinParticles = 32768;

// A contact's results travel from the law to the sums in the scene's PairResultPrecision
// (dem/model.hpp): each kernel is compiled for float and for double results. The law, the
// history and every sum stay double; with float only the value carried from the law to the
// sums is rounded, to 6e-8 of a contact force, and both sides of a contact read the same
// rounded value, so momentum stays exactly conserved. A float result is half the bytes of a
// double: the arenas are the largest per-particle cost after the state, and on a bed larger
// than the caches their traffic is the step's (docs/performance.md#single-precision; what
// each precision costs and moves: docs/precision.md). The owner's torque direction with
// rolling, which lives only in a chunk's scratch, is carried the same way.
//
// Storage for results of either precision: a kernel uses one of the two vectors.
struct PairResultVector {
  std::vector<float> single;
  std::vector<double> dbl;
  template <class R>
  std::vector<R>& get() {
    if constexpr (std::is_same_v<R, float>)
      return single;
    else
      return dbl;
  }
  std::size_t bytes() const {
    return single.capacity() * sizeof(float) + dbl.capacity() * sizeof(double);
  }
};

// Per-contact results of one thread, sized by its contacts (not its list pairs): component
// q of slot s is data[q * cap + s]. Components: the force on the owner f (3), then, with
// rotation, the partner's torque direction per unit lever arm (contact_law.hpp) tp = ut - ur
// (3; without rolling tp = to = ut). The owner's to = ut + ur is summed with its own row
// before the next chunk, so with rolling it lives only in the chunk's scratch. T = r to,
// T = r tp, Eq. (6).
constexpr int resultComponents(bool rotation, bool rolling) {
  return 3 + (rotation || rolling ? 3 : 0);
}
// One cache line each (alignas): a thread writes its own arena's count every chunk, and two
// arenas in one line would send that line between the cores at each write.
struct alignas(64) PairResultArena {
  PairResultVector data;
  int64_t cap = 0;   // slots per component
  int64_t used = 0;  // slots filled this step
  int comps = 0;     // components per slot (3 or 6: the kernel's)
  int width = 0;     // bytes per component value (4 or 8: the kernel's)
};

// A result's address in posOf: 1 + the arena's thread in the high bits, the slot in the low
// ones (kArenaShift, kSlotMask: pair_history.hpp); 0 is the zero result. The contact's
// history is at the same address in the thread's history block. At most kMaxPairThreads
// threads evaluate pairs, each up to 2^26 - 1 contacts per step.
inline constexpr int kMaxPairThreads = 31;

struct PairForceBuffer {
  std::vector<PairResultArena> arenas;  // one per thread of the last evaluation
  // per list pair: its result this step ((1 + thread) << kArenaShift | slot; 0: not
  // touching, the zero result). Between steps posOf[k] != 0 says the pair touched at the
  // last evaluation, and where its history is (PairHistory::last); right after a rebuild,
  // where its carried history is.
  std::vector<int32_t> posOf;
  // per thread: the touching pairs of the chunk in hand (a chunk's pairs at most, with their
  // owners and where their last history is; and every pair's owner, from the row starts),
  // their last history copied when it lies in two threads' blocks (the thread split moved;
  // lastHistoryOf in pair_forces.cpp; freed after the step), and with rolling their
  // owners' torque directions (3 per contact), summed before the next chunk
  std::vector<std::vector<int32_t>> touching;
  std::vector<std::vector<double>> historyIn;
  std::vector<PairResultVector> ownTorque;
  std::size_t contacts = 0;  // touching pairs at the last compute
  // When the last evaluation touched fewer than this fraction of the list's pairs (a bed
  // settling or flying), the sums skip the in-pairs out of contact, in a kernel of their
  // own, instead of adding their zero results; the same bits either way (pair_forces.cpp,
  // gatherInPairs). Measured: a settling bed at 4% touching 1.08-1.10x faster
  // (docs/performance.md#sparse-gather). Tests set 0 or 2 to force one kernel.
  double sparseBelow = 0.25;
  int64_t sparseEvaluations = 0;  // evaluations that took the sparse kernel
  // The law reads a block of contacts' last history as a run of slots, with vector loads,
  // where their slots are consecutive (at rest nearly every block), and gathers it otherwise;
  // the same values either way (pair_forces.cpp, contactsOf). Tests switch the runs off.
  bool historyRuns = true;
  int64_t historyRunBlocks = 0, historyGatherBlocks = 0;  // blocks read each way, all steps
  // the plan for planThreads threads (0: none yet), rebuilt with the list: chunk c is
  // particles [chunkStart[c], chunkStart[c + 1]); thread t takes chunks [threadChunk[t],
  // threadChunk[t + 1]); particles summed after chunk c are planOrder[planStart[c] ..
  // planStart[c + 1]), planDeferred after the barrier
  int planThreads = 0;
  bool planByContacts = false;  // the plan weighed the last evaluation's contacts
  bool evaluated = false;       // posOf holds an evaluation of this list
  std::vector<int32_t> chunkStart, threadChunk;
  std::vector<int32_t> planStart, planOrder, planDeferred;
  // The owned part (OwnedHook::fn: walls, tools, the closing half-kick and the next drift)
  // of chunk ownedChunk[q] runs in the chunk loop after chunk c, ownedStart[c] <= q <
  // ownedStart[c + 1]: after the chunk that completes the last of its particles, so that it
  // finds them in cache (on a bed larger than the caches a sweep of its own after the loop
  // read them back from memory). Chunks with a particle summed after the barrier,
  // ownedLate (ascending), run it there.
  std::vector<int32_t> ownedStart, ownedChunk, ownedLate;
  // Tests switch the owned part in the loop off (all of it after the barrier, as before):
  // the same bits either way. The calls of the hook made each way, all steps.
  bool ownedInLoop = true;
  int64_t ownedCallsInLoop = 0, ownedCallsAfter = 0;
  // the plan's cut of the particles between its threads (chunkStart at threadChunk), which
  // the integration and the walls follow (core/thread_split.hpp)
  ThreadSplit split;
  // On a bed larger than the caches: the list pairs whose results the sums planned after
  // chunk c read from a chunk more than kFarChunks before it, farPair[farStart[c] ..
  // farStart[c + 1]) (pairs across a jump of the Morton curve, long out of the caches by
  // then); their results are prefetched before chunk c's law runs. Empty on a small bed.
  std::vector<int32_t> farStart, farPair;
  // Per chunk of a plan for several threads on a bed below kPrefetchMinParticles: 1 if one of
  // its pairs has its partner in another thread's run. Only those chunks prefetch their
  // partners' state there (docs/performance.md#prefetch-at-cut); empty for one thread and on
  // a larger bed, where every chunk prefetches.
  std::vector<uint8_t> chunkCrosses;
  // Per thread of the plan: its work in the plan's units, its chunk loop's seconds at the
  // last evaluation, and its pace (work per second, relative to the team's mean, smoothed
  // over evaluations), which weighs the split of the next plan. The two cores of a shared
  // machine can run the same loads up to 1.5x apart, and which one is slow changes from run
  // to run (docs/performance.md#pace-balancing). The split never changes a result: sums run in
  // id order whichever thread does them.
  std::vector<double> threadWork, threadSeconds, threadPace;
  // The plan is made again before the next evaluation when the paces say its split lags:
  // the slowest thread's share of work over its pace exceeds the mean by kReplanLag, at
  // least kReplanEvery evaluations after the plan (pair_forces.cpp). A bed at rest rebuilds
  // its list rarely, and without this the split made at its first evaluation stays.
  int64_t evaluationsSincePlan = 0;
  bool paceReplan = false;
  // Bytes held (vector capacities).
  std::size_t bytes() const;
};

// Flat, read-only view of the pair table for the kernels.
struct PairTableView {
  const PairParams* rows = nullptr;
  int nMaterials = 0;
};

// Called by each thread of the pair forces' region (WorldCore: the kPhaseOwnedForces effects
// and the closing half-kick): prepare once at the region's start with the thread's particles
// [i0, i1); fn on runs of them, disjoint and together all of them, each once its sums are
// complete (in the chunk loop where the plan allows: PairForceBuffer::ownedChunk). Their
// time counts in the thread's pace, so the plan balances them too.
struct OwnedHook {
  using Fn = void (*)(void* ctx, int t, int nt, int64_t i0, int64_t i1);
  Fn prepare = nullptr;
  Fn fn = nullptr;
  void* ctx = nullptr;
};

// Steps that run one after the other in one pair forces' region (WorldCore::steps). After
// each step's pair forces and owned part, thread 0 calls next while the other threads wait
// at a spinning barrier: it finishes that step (its effects) and may begin the next one; if
// it returns true, that step's pair forces run in the same region, which saves the start and
// the end of another (libgomp makes a system call at each, about 2 us a step together on
// these VMs: docs/performance.md#chained-steps). canChain says whether the kernel's plan and
// variant serve another step as they stand. With next unset, the region runs one step.
struct ChainHook {
  bool (*next)(void* ctx, bool canChain) = nullptr;
  void* ctx = nullptr;
};

struct PairKernelArgs {
  ParticleState* particles;
  const NeighborList* list;
  PairHistory* history;
  PairForceBuffer* buffer;
  PairTableView table;
  double dt;
  OwnedHook owned{};
  ChainHook chain{};
};

using PairKernel = void (*)(PairKernelArgs&);

struct PairKernelChoice {
  PairKernel forces;  // overwrites particle forces (and torques) with the pair sums
  int historyWidth;   // doubles of history per contact
};

// The kernel for a scene's effects and pair-result precision. Rolling requires rotation
// (Model::validate checks).
PairKernelChoice selectPairKernel(const EffectSet& effects, PairResultPrecision precision);

// Sizes the buffer for a new list (called after each rebuild, before PairHistory::attach
// addresses the carried history): no pair has touched yet.
void resizePairBuffer(PairForceBuffer& b, std::size_t pairs);

}  // namespace dem
