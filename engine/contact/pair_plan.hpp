#pragma once
// The plan of the pair forces: how the particles are cut into chunks and the chunks between
// threads, and which particles are summed after which chunk (pair_forces.hpp says what a
// chunk's evaluation does). Made when the list is rebuilt or the team changes, and again when
// the threads' measured paces say its split lags. The plan decides where results are stored
// and when they are summed, never what is summed or in which order, so no result depends on it.
#include <cstdint>
#include <vector>

#include "core/thread_split.hpp"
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

// A result the sums read more than kFarChunks chunks after the chunk that wrote it has left
// the core's L2 (a chunk's particles, pairs, history and results are about 0.3 MB): its
// posOf entry and result lines are prefetched before the reading chunk's law (farPair).
inline constexpr int64_t kFarChunks = 2;

// At most this many threads evaluate pairs (a result's address holds 1 + its thread in 5
// bits: pair_history.hpp).
inline constexpr int kMaxPairThreads = 31;

struct PairPlan {
  // the plan for planThreads threads (0: none yet), rebuilt with the list: chunk c is
  // particles [chunkStart[c], chunkStart[c + 1]); thread t takes chunks [threadChunk[t],
  // threadChunk[t + 1]); particles summed after chunk c are planOrder[planStart[c] ..
  // planStart[c + 1]), planDeferred after the barrier
  int planThreads = 0;
  bool planByContacts = false;  // the plan weighed the last evaluation's contacts
  std::vector<int32_t> chunkStart, threadChunk;
  std::vector<int32_t> planStart, planOrder, planDeferred;
  // The owned part of the step (walls, tools, the closing half-kick and the next drift:
  // world/step_pipeline.cpp) of chunk ownedChunk[q] runs in the chunk loop after chunk c,
  // ownedStart[c] <= q < ownedStart[c + 1]: after the chunk that completes the last of its
  // particles, so that it finds them in cache (on a bed larger than the caches a sweep of its
  // own after the loop read them back from memory). Chunks with a particle summed after the
  // barrier, ownedLate (ascending), run it there.
  std::vector<int32_t> ownedStart, ownedChunk, ownedLate;
  // the plan's cut of the particles between its threads (chunkStart at threadChunk), which
  // the integration, the walls and the tools follow (core/thread_split.hpp)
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
  // Per thread of the plan: its work in the plan's units, its seconds in the pair forces'
  // region at the last evaluation (the step pipeline times them), and its pace (work per
  // second, relative to the team's mean, smoothed over evaluations), which weighs the split
  // of the next plan. The two cores of a shared machine can run the same loads up to 1.5x
  // apart, and which one is slow changes from run to run
  // (docs/performance.md#pace-balancing). The split never changes a result: sums run in id
  // order whichever thread does them.
  std::vector<double> threadWork, threadSeconds, threadPace;
  // The plan is made again before the next evaluation when the paces say its split lags:
  // the slowest thread's share of work over its pace exceeds the mean by kReplanLag, at
  // least kReplanEvery evaluations after the plan (pair_plan.cpp). A bed at rest rebuilds
  // its list rarely, and without this the split made at its first evaluation stays.
  int64_t evaluationsSincePlan = 0;
  bool paceReplan = false;

  // the chunks of thread t, as this plan cuts them for a team of planThreads; a team of
  // another size splits the chunks evenly
  std::pair<int64_t, int64_t> chunksOf(int t, int nt) const {
    const int64_t nc = int64_t(chunkStart.size()) - 1;
    if (nt == planThreads) return {threadChunk[std::size_t(t)], threadChunk[std::size_t(t) + 1]};
    return {nc * t / nt, nc * (t + 1) / nt};
  }
  std::size_t bytes() const;
};

// The plan for `threads` threads over list `nl`, the particles' work weighed by their pairs
// and, with byContacts, by the contacts of the last evaluation (posOf != 0).
void buildPairPlan(const NeighborList& nl, const std::vector<int32_t>& posOf, PairPlan& plan,
                   int threads, bool byContacts);

// Folds the last evaluation's pace of each thread (threadWork over threadSeconds) into
// threadPace, and sets paceReplan when the split lags.
void updateThreadPaces(PairPlan& plan);

}  // namespace dem
