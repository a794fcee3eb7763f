#pragma once
// Particle-particle contact history (tangential and rolling springs), stored by contact, not
// by list pair.
//
// Each step the pair kernel writes a touching pair's history to the same (thread, slot) as
// its force result, so a step's history is compact and in list order: contacts only (about
// half the list's pairs at rest), written with contiguous stores. The next step reads it back
// through the pair's posOf entry of the last evaluation (pair_forces.hpp); a pair that did
// not touch then (posOf 0) starts from zero. Two blocks per thread, swapped after each step:
// `last`, read, and `next`, written. One array in list order, read and written with gathers
// and scatters, would touch nearly every line of it twice a step on a bed larger than the
// caches: the pair forces at 1e5 ran 10% faster this way (docs/performance.md#history).
//
// Across a rebuild the history leaves the list keyed by particle ids (CarriedHistory) and
// comes back into the `last` blocks' own memory, in the new list's order, addressed by its
// posOf: the same place the next step reads a history from, so nothing downstream knows a
// rebuild happened.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "neighbor/neighbor_list.hpp"

namespace dem {

// Contact history detached from a list: the pairs that carry any, by ids, grouped by owner
// (one run per owner id, ascending partner ids within it). A rebuild carries history through
// it, and a checkpoint stores it. Transient: only touching pairs, freed after the carry.
struct CarriedHistory {
  std::vector<int64_t> ownerId, partnerId;
  std::vector<double> data;  // width doubles per pair
  bool empty() const { return ownerId.empty(); }
  bool operator==(const CarriedHistory&) const = default;
};

// One thread's history of one step: component q of slot s is data[q * cap + s]. The last slot
// (cap - 1) is never written and stays zero: a contact new at this step reads it.
struct alignas(64) HistoryBlock {  // one cache line each: one per thread (PairResultArena)
  std::vector<double> data;
  int64_t cap = 0;
};

// A posOf entry's parts (pair_forces.hpp): 1 + the thread in the high bits, the slot in the
// low ones; 0 is "not touching at the last evaluation".
inline constexpr int kArenaShift = 26;
inline constexpr int32_t kSlotMask = (int32_t(1) << kArenaShift) - 1;

struct PairHistory {
  int width = 0;  // doubles per contact: 3 tangential + 3 rolling, or fewer
  // per thread of the pair kernel: the last evaluation's history, and the block being
  // written (swapped after each evaluation)
  std::vector<HistoryBlock> last, next;

  // Component q of list pair k's history, posOf being the pairs' last evaluation (0 for a
  // pair that did not touch). set() needs a pair that touched.
  double value(const std::vector<int32_t>& posOf, std::size_t k, int q) const;
  void set(const std::vector<int32_t>& posOf, std::size_t k, int q, double v);
  // Appends the pairs of `list` whose history is not all zero (none when posOf does not
  // belong to `list`). The pairs' ids are those of p's slots, which must be the list's
  // (NeighborList::sameSlots; a re-sort or a removal carries the history out first): else
  // the engine stops, as it would otherwise hand springs to the wrong pairs.
  void detach(const NeighborList& list, const ParticleState& p,
              const std::vector<int32_t>& posOf, CarriedHistory& out) const;
  // History for the pairs of `list`, just built from p: a carried pair's values where the
  // ids match, stored in `last` (as assign does) and addressed by posOf (sized to the list's
  // pairs); posOf 0 for the others. maxId bounds the ids (exclusive).
  void attach(const CarriedHistory& carried, const NeighborList& list, const ParticleState& p,
              std::vector<int32_t>& posOf, int64_t maxId);
  // History for the pairs 0 .. pairs - 1 of a list from a lookup: valueOf(k, h) writes pair
  // k's width doubles to h and returns true, or returns false (no history). Stored in
  // last[0], 1, ... and addressed by posOf, as attach does; the lookup runs twice per pair,
  // from several threads at once (it must only read shared state, and not this history,
  // whose blocks are being written; h is the caller's own).
  template <class ValueOf>
  void assign(std::vector<int32_t>& posOf, std::size_t pairs, ValueOf&& valueOf);
  void clear() { last.clear(), next.clear(); }
  std::size_t bytes() const;

 private:
  // Room in `last` for `matched` contacts, in order: the prefix of the blocks' slot counts
  // (block b's slots are first[b] .. first[b + 1] - 1).
  std::vector<int64_t> slotsFor(int64_t matched);
  // Component q of the history at posOf entry s (s != 0).
  double at(int32_t s, int q) const {
    const HistoryBlock& b = last[std::size_t(s >> kArenaShift) - 1];
    return b.data[std::size_t(q * b.cap + (s & kSlotMask))];
  }
};

// Ranges of a loop over `items` that a rebuild's passes count and then fill in parallel (the
// passes run once per rebuild, so a few hundred items a range is enough): at most
// kCarryRanges, each at least kCarryRangeMin items (one range below that).
inline constexpr int64_t kCarryRanges = 256;
inline constexpr int64_t kCarryRangeMin = 256;
inline int64_t carryRanges(int64_t items) {
  return std::clamp<int64_t>(items / kCarryRangeMin, 1, kCarryRanges);
}

template <class ValueOf>
void PairHistory::assign(std::vector<int32_t>& posOf, std::size_t pairs, ValueOf&& valueOf) {
  posOf.assign(pairs, 0);
  const int w = width;
  if (w == 0) return clear();
  // the pairs with history, in list order, fill slots 0, 1, ... of blocks 0, 1, ...: counted
  // per range of pairs, then filled per range from the range's first slot (the same slots
  // for any thread count)
  const int64_t np = int64_t(pairs), nr = carryRanges(np);
  std::vector<int64_t> before(std::size_t(nr) + 1, 0);
#pragma omp parallel for schedule(static) if (nr > 1)
  for (int64_t r = 0; r < nr; ++r) {
    double h[8];
    int64_t m = 0;
    for (int64_t k = np * r / nr; k < np * (r + 1) / nr; ++k) m += valueOf(std::size_t(k), h) ? 1 : 0;
    before[std::size_t(r) + 1] = m;
  }
  for (int64_t r = 0; r < nr; ++r) before[std::size_t(r) + 1] += before[std::size_t(r)];
  const int64_t matched = before[std::size_t(nr)];
  if (matched == 0) return;  // (posOf 0 everywhere: the blocks stay for the next steps)
  const std::vector<int64_t> first = slotsFor(matched);
#pragma omp parallel for schedule(static) if (nr > 1)
  for (int64_t r = 0; r < nr; ++r) {
    double h[8];
    int64_t m = before[std::size_t(r)];
    // the block holding the m-th slot (empty blocks have first[bi] == first[bi + 1])
    std::size_t bi = std::size_t(std::upper_bound(first.begin(), first.end(), m) - first.begin()) - 1;
    for (int64_t k = np * r / nr; k < np * (r + 1) / nr; ++k) {
      if (!valueOf(std::size_t(k), h)) continue;
      while (m == first[bi + 1]) ++bi;
      const int64_t s = m - first[bi];
      HistoryBlock& b = last[bi];
      for (int q = 0; q < w; ++q) b.data[std::size_t(q * b.cap + s)] = h[q];
      posOf[std::size_t(k)] = int32_t((bi + 1) << kArenaShift) | int32_t(s);
      ++m;
    }
  }
}

}  // namespace dem
