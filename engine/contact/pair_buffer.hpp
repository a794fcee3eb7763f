#pragma once
// What the pair forces keep between evaluations (pair_forces.hpp): each thread's arena of
// contact results, every list pair's result address (posOf), each thread's chunk scratch, and
// the plan. Sized by contacts, grown in the thread that fills it.
#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "contact/pair_history.hpp"
#include "contact/pair_plan.hpp"

namespace dem {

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
// threads evaluate pairs (pair_plan.hpp), each up to 2^26 - 1 contacts per step.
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
  bool evaluated = false;  // posOf holds an evaluation of this list
  // the chunks, their threads and the order of the sums (pair_plan.hpp)
  PairPlan plan;
  // Bytes held (vector capacities).
  std::size_t bytes() const;
};

// Sizes the buffer for a new list (called after each rebuild, before PairHistory::attach
// addresses the carried history): no pair has touched yet, and the plan follows the list.
void resizePairBuffer(PairForceBuffer& b, std::size_t pairs);

// Reallocates `data` to `cap` slots of `comps` components (exactly: resize alone would double
// the capacity), keeping the first `used` slots of each component.
template <class T>
void regrow(std::vector<T>& data, int64_t oldCap, int64_t cap, int comps, int64_t used) {
  if (used == 0) std::vector<T>().swap(data);  // nothing to keep: free it first
  std::vector<T> grown;
  grown.reserve(std::size_t(cap * comps));
  grown.resize(std::size_t(cap * comps));
  if (used > 0)
    for (int q = 0; q < comps; ++q)
      std::copy_n(data.begin() + q * oldCap, used, grown.begin() + q * cap);
  data.swap(grown);
}

// Makes room in a thread's arena, and in its history block beside it (hw components, the same
// slots, and a zero one), for `slots` slots of `comps` components, keeping the slots filled
// so far. It sizes for `projected` slots (the step's need extrapolated from the chunks done),
// with slack, so that the first step allocates about once (each growth holds the old and the
// new block at once: the peak memory) and a slowly growing contact count reallocates a few
// times in a run, not every step. Only the arena's own thread calls it. R is the kernel's
// result type.
template <class R>
void ensureSlots(PairResultArena& a, HistoryBlock& h, int hw, int64_t slots, int comps,
                 int64_t projected) {
  if (a.comps != comps || a.width != int(sizeof(R)))  // another kernel's layout
    a = PairResultArena{{}, 0, 0, comps, int(sizeof(R))};
  if (slots > a.cap) {
    const int64_t want = std::max(slots, projected);
    const int64_t cap = std::max(want + want / 16 + 256, a.cap + a.cap / 4);
    regrow(a.data.get<R>(), a.cap, cap, comps, a.used);
    a.cap = cap;
  }
  // the history block has one more slot, its last, that stays zero (HistoryBlock)
  if (hw > 0 && h.cap != a.cap + 1) {  // grown just now, or last step's block (swapped in)
    regrow(h.data, h.cap, a.cap + 1, hw, std::min(a.used, std::max<int64_t>(h.cap - 1, 0)));
    h.cap = a.cap + 1;
  }
}

// Grows a scratch vector to at least n elements, to exactly n (resize alone would double
// the capacity: a thread's chunk scratch, sized by its largest chunk, held twice over).
template <class T>
void growExactly(std::vector<T>& v, std::size_t n) {
  if (v.size() >= n) return;
  v.reserve(n);
  v.resize(n);
}

}  // namespace dem
