#include "contact/pair_plan.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

// The chunks for `threads` threads, and which particles can be summed right after which
// chunk (see the header). Each thread gets a contiguous run of particles balanced by work
// and by the threads' measured paces (updateThreadPaces),
// cut into equal chunks of at most kPairChunk. The work of particle i is counted as 1 +
// 3 x its row's pairs + 8 x its row's contacts, the contacts those of the last evaluation
// when posOf has them (byContacts). A pair costs its distance test and, in its partner's
// sum, the read of its result (out of contact, the zero result); a contact adds the law and
// the owner's sum. (Weighing pairs 1 left the main thread of a 2-thread plate drag 14-30%
// more sum samples than the other, whose half of the box had fewer pairs per contact; 3
// ran 1.03x and 1.07x faster in two sets of interleaved 2-thread drags, docs/performance.md.)
// Right after a rebuild the carried history's pairs are the last evaluation's contacts; a
// kernel without history knows only the pairs then, and its plan is made again after the
// first evaluation.
// (Fixed 1024-particle chunks split 15,000 particles 7 : 8 chunks, and a split by pairs
// alone left one thread of a plate drag 30% more contacts than the other.) Where the cut
// falls changes where results are stored and when they are summed, never the sums.
// Particle i needs the chunks of all its pairs (its own row is in its own chunk, each
// in-pair in its owner's); once the last of them is computed, by the thread that owns it,
// and if the first belongs to that thread too, i is summed then, while its pairs' results
// are still in cache; otherwise after the barrier.
void buildPairPlan(const NeighborList& nl, const std::vector<int32_t>& posOf, PairPlan& plan,
                   int threads, bool byContacts) {
  const int64_t n = int64_t(nl.rowStart.size()) - 1;
  const int32_t* rowStart = nl.rowStart.data();
  const int32_t* pos = posOf.data();
  std::vector<int64_t> workBefore(std::size_t(n) + 1, 0);
  for (int64_t i = 0; i < n; ++i) {
    int64_t w = 1 + 3 * (rowStart[i + 1] - rowStart[i]);
    if (byContacts)
      for (int32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) w += 8 * (pos[k] != 0);
    workBefore[i + 1] = workBefore[i] + w;
  }
  const int64_t work = workBefore[n];
  plan.chunkStart.clear();
  plan.threadChunk.assign(std::size_t(threads) + 1, 0);
  if (plan.threadPace.size() != std::size_t(threads))
    plan.threadPace.assign(std::size_t(threads), 1.0);
  plan.threadWork.assign(std::size_t(threads), 0.0);
  plan.threadSeconds.assign(std::size_t(threads), 0.0);
  double paceSum = 0.0, paceBefore = 0.0;
  for (double v : plan.threadPace) paceSum += v;
  int64_t i0 = 0;
  for (int t = 0; t < threads; ++t) {
    // the first particle of thread t + 1: the work before it reaches the paces' share of
    // threads 0 .. t (t + 1 equal shares while the paces are equal)
    paceBefore += plan.threadPace[std::size_t(t)];
    const int64_t share = int64_t(double(work) * std::min(1.0, paceBefore / paceSum));
    const int64_t i1 =
        t + 1 < threads
            ? std::max<int64_t>(i0, std::lower_bound(workBefore.begin(), workBefore.end(), share) -
                                        workBefore.begin())
            : n;
    const int64_t len = std::min(i1, n) - i0, m = (len + kPairChunk - 1) / kPairChunk;
    for (int64_t q = 0; q < m; ++q) plan.chunkStart.push_back(int32_t(i0 + len * q / m));
    plan.threadChunk[std::size_t(t) + 1] = int32_t(plan.chunkStart.size());
    plan.threadWork[std::size_t(t)] = double(workBefore[i0 + len] - workBefore[i0]);
    i0 += len;
  }
  plan.chunkStart.push_back(int32_t(n));
  const int64_t nc = int64_t(plan.chunkStart.size()) - 1;
  plan.split.start.resize(std::size_t(threads) + 1);
  for (int t = 0; t <= threads; ++t)
    plan.split.start[std::size_t(t)] = plan.chunkStart[plan.threadChunk[t]];
  std::vector<int32_t> threadOf(std::max<int64_t>(nc, 1)), chunkOf(n);
  for (int t = 0; t < threads; ++t)
    for (int32_t c = plan.threadChunk[t]; c < plan.threadChunk[t + 1]; ++c) threadOf[c] = t;
  for (int64_t c = 0; c < nc; ++c)
    for (int32_t i = plan.chunkStart[c]; i < plan.chunkStart[c + 1]; ++i) chunkOf[i] = int32_t(c);
  // the first and last chunk of each particle's pairs: its own, and its in-pairs' owners';
  // and the chunks with a partner in another thread's run, whose state the other core wrote
  // last (on a bed below kPrefetchMinParticles; above it every chunk prefetches). One pass
  // over the list, chunk by chunk: a chunk's pairs are one run of it.
  const bool marks = threads > 1 && n < kPrefetchMinParticles;
  plan.chunkCrosses.assign(marks ? std::size_t(nc) : 0, 0);
  std::vector<int32_t> lo(chunkOf), hi(chunkOf);
  const int32_t* partner = nl.partner.data();
  for (int32_t c = 0; c < int32_t(nc); ++c) {
    const int32_t k0 = rowStart[plan.chunkStart[c]], k1 = rowStart[plan.chunkStart[c + 1]];
    for (int32_t k = k0; k < k1; ++k) {
      const int32_t j = partner[k];
      lo[j] = std::min(lo[j], c);
      hi[j] = std::max(hi[j], c);
    }
    if (marks) {
      bool crosses = false;
      for (int32_t k = k0; k < k1; ++k) crosses |= threadOf[chunkOf[partner[k]]] != threadOf[c];
      plan.chunkCrosses[std::size_t(c)] = uint8_t(crosses);
    }
  }
  std::vector<int32_t> last(n);
  plan.planStart.assign(nc + 1, 0);
  plan.planDeferred.clear();
  for (int64_t i = 0; i < n; ++i) {
    if (threadOf[lo[i]] == threadOf[hi[i]]) {
      last[i] = hi[i];
      ++plan.planStart[hi[i] + 1];
    } else {
      last[i] = -1;
      plan.planDeferred.push_back(int32_t(i));
    }
  }
  for (int64_t c = 0; c < nc; ++c) plan.planStart[c + 1] += plan.planStart[c];
  plan.planOrder.resize(std::size_t(plan.planStart[nc]));
  std::vector<int32_t> fill(plan.planStart.begin(), plan.planStart.end() - 1);
  for (int64_t i = 0; i < n; ++i)
    if (last[i] >= 0) plan.planOrder[fill[last[i]]++] = int32_t(i);
  // the owned part of each chunk, in the loop after the chunk that completes the last of its
  // particles (the chunk's own or a later one), or after the barrier (-1) if one of its
  // particles is summed there
  std::vector<int32_t> ready(std::max<int64_t>(nc, 1));
  plan.ownedStart.assign(std::size_t(nc) + 1, 0);
  for (int64_t c = 0; c < nc; ++c) {
    int32_t r = int32_t(c);
    for (int32_t i = plan.chunkStart[c]; i < plan.chunkStart[c + 1] && r >= 0; ++i)
      r = last[i] < 0 ? -1 : std::max(r, last[i]);
    ready[c] = r;
    if (r >= 0) ++plan.ownedStart[std::size_t(r) + 1];
  }
  for (int64_t c = 0; c < nc; ++c) plan.ownedStart[c + 1] += plan.ownedStart[c];
  plan.ownedChunk.resize(std::size_t(plan.ownedStart[nc]));
  plan.ownedLate.clear();
  std::copy(plan.ownedStart.begin(), plan.ownedStart.end() - 1, fill.begin());
  for (int64_t c = 0; c < nc; ++c) {
    if (ready[c] >= 0)
      plan.ownedChunk[std::size_t(fill[ready[c]]++)] = int32_t(c);
    else
      plan.ownedLate.push_back(int32_t(c));
  }
  // the far pairs of each chunk's planned sums, by the chunk that reads them
  plan.farStart.clear();
  plan.farPair.clear();
  if (n >= kPrefetchMinParticles) {
    plan.farStart.assign(std::size_t(nc) + 1, 0);
    const auto isFar = [&](int32_t i, int32_t j) {
      return last[j] >= 0 && int64_t(last[j]) - chunkOf[i] > kFarChunks;
    };
    nl.forEachPair([&](std::size_t, int32_t i, int32_t j) {
      if (isFar(i, j)) ++plan.farStart[std::size_t(last[j]) + 1];
    });
    for (int64_t c = 0; c < nc; ++c) plan.farStart[c + 1] += plan.farStart[c];
    plan.farPair.resize(std::size_t(plan.farStart[nc]));
    std::copy(plan.farStart.begin(), plan.farStart.end() - 1, fill.begin());
    nl.forEachPair([&](std::size_t k, int32_t i, int32_t j) {
      if (isFar(i, j)) plan.farPair[std::size_t(fill[last[j]]++)] = int32_t(k);
    });
  }
  plan.planThreads = threads;
  plan.planByContacts = byContacts;
  plan.evaluationsSincePlan = 0;
  plan.paceReplan = false;
}

// Folds the last evaluation's pace of each thread of the plan (its work over its seconds in
// the region, relative to the team's mean) into threadPace. Smoothed over about 1/kPaceGain
// evaluations, so that one step's interruption (an interrupt, a page fault) barely moves
// the next split. The split moves when the plan is made again: after a rebuild, or once the
// smoothed paces say the plan's split lags by more than kReplanLag (the slowest thread's
// work over its pace, against the mean), but not sooner than kReplanEvery evaluations after
// the plan: a plan costs a serial pass over the list, and the step after it copies the
// history it moved between threads (lastHistoryOf). A split re-cut every 32 evaluations
// whether it lagged or not lost its gain to that; this one re-cuts only when the two cores'
// speeds have moved apart (docs/performance.md#pace-balancing).
constexpr double kPaceGain = 0.05;
constexpr double kReplanLag = 0.04;
constexpr int64_t kReplanEvery = 64;
void updateThreadPaces(PairPlan& plan) {
  const std::size_t nt = plan.threadPace.size();
  double pace[kMaxPairThreads], mean = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(plan.threadSeconds[t] > 0.0) || !(plan.threadWork[t] > 0.0))
      return;  // (nothing timed)
    pace[t] = plan.threadWork[t] / plan.threadSeconds[t];
    mean += pace[t] / double(nt);
  }
  for (std::size_t t = 0; t < nt; ++t)
    plan.threadPace[t] +=
        kPaceGain * (std::clamp(pace[t] / mean, 0.25, 4.0) - plan.threadPace[t]);
  double slowest = 0.0, meanTime = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const double time = plan.threadWork[t] / plan.threadPace[t];
    slowest = std::max(slowest, time);
    meanTime += time / double(nt);
  }
  if (++plan.evaluationsSincePlan >= kReplanEvery && slowest > (1.0 + kReplanLag) * meanTime)
    plan.paceReplan = true;
}

std::size_t PairPlan::bytes() const {
  std::size_t s = 0;
  for (const auto* v : {&chunkStart, &threadChunk, &planStart, &planOrder, &planDeferred,
                        &ownedStart, &ownedChunk, &ownedLate, &farStart, &farPair})
    s += v->capacity() * sizeof(int32_t);
  s += split.start.capacity() * sizeof(int64_t) + chunkCrosses.capacity();
  for (const auto* v : {&threadWork, &threadSeconds, &threadPace})
    s += v->capacity() * sizeof(double);
  return s;
}

}  // namespace dem
