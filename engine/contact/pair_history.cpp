#include "contact/pair_history.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/parallel.hpp"

namespace dem {

double PairHistory::value(const std::vector<int32_t>& posOf, std::size_t k, int q) const {
  const int32_t s = posOf[k];
  return s != 0 ? at(s, q) : 0.0;
}

void PairHistory::set(const std::vector<int32_t>& posOf, std::size_t k, int q, double v) {
  const int32_t s = posOf[k];
  HistoryBlock& b = last.at(std::size_t(s >> kArenaShift) - 1);  // s == 0: out of range
  b.data[std::size_t(q * b.cap + (s & kSlotMask))] = v;
}

void PairHistory::detach(const NeighborList& list, const ParticleState& p,
                         const std::vector<int32_t>& posOf, CarriedHistory& out) const {
  const int w = width;
  if (w == 0 || posOf.size() != list.pairs() || list.pairs() == 0) return;
  if (!list.sameSlots(p)) {
    std::fprintf(stderr, "dem: internal error: contact history detached from a list whose "
                 "particles have moved slots (carry it out before a re-sort or a removal)\n");
    std::abort();
  }
  // the pairs that touched and hold a non-zero spring, in list order: flagged and counted per
  // range of owners, then copied per range from the range's first record (the same records
  // for any thread count), appended after what `out` holds
  const int64_t n = list.particles(), nr = carryRanges(n);
  const int32_t* rowStart = list.rowStart.data();
  std::vector<uint8_t> carried(list.pairs());
  std::vector<int64_t> before(std::size_t(nr) + 1, 0);
#pragma omp parallel for schedule(static) if (nr > 1)
  for (int64_t r = 0; r < nr; ++r) {
    int64_t m = 0;
    for (int32_t k = rowStart[n * r / nr]; k < rowStart[n * (r + 1) / nr]; ++k) {
      const int32_t s = posOf[std::size_t(k)];
      bool any = false;
      for (int q = 0; q < w && s != 0; ++q) any |= at(s, q) != 0.0;
      carried[std::size_t(k)] = any;
      m += any;
    }
    before[std::size_t(r) + 1] = m;
  }
  for (int64_t r = 0; r < nr; ++r) before[std::size_t(r) + 1] += before[std::size_t(r)];
  const std::size_t base = out.ownerId.size(), total = std::size_t(before[std::size_t(nr)]);
  out.ownerId.resize(base + total);
  out.partnerId.resize(base + total);
  out.data.resize((base + total) * std::size_t(w));
#pragma omp parallel for schedule(static) if (nr > 1)
  for (int64_t r = 0; r < nr; ++r) {
    std::size_t m = base + std::size_t(before[std::size_t(r)]);
    for (int64_t i = n * r / nr; i < n * (r + 1) / nr; ++i)
      for (int32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) {
        if (!carried[std::size_t(k)]) continue;
        const int32_t s = posOf[std::size_t(k)];
        out.ownerId[m] = p.id[std::size_t(i)];
        out.partnerId[m] = p.id[std::size_t(list.partner[std::size_t(k)])];
        for (int q = 0; q < w; ++q) out.data[m * std::size_t(w) + std::size_t(q)] = at(s, q);
        ++m;
      }
  }
}

void PairHistory::attach(const CarriedHistory& carried, const NeighborList& list,
                         const ParticleState& p,
                         std::vector<int32_t>& posOf, int64_t maxId) {
  const int w = width;
  const int64_t np = int64_t(list.pairs());
  if (w == 0 || carried.empty()) {
    posOf.assign(std::size_t(np), 0);  // (the blocks stay for the next steps)
    return;
  }
  // the carried runs by owner id: run r is pairs [runStart[r], runStart[r + 1])
  std::vector<int32_t> runStart, runOfId(std::size_t(maxId) + 1, -1);
  const std::size_t nc = carried.ownerId.size();
  for (std::size_t k = 0; k < nc; ++k)
    if (k == 0 || carried.ownerId[k] != carried.ownerId[k - 1]) {
      const int64_t oid = carried.ownerId[k];
      if (oid >= 0 && oid <= maxId) runOfId[std::size_t(oid)] = int32_t(runStart.size());
      runStart.push_back(int32_t(k));
    }
  runStart.push_back(int32_t(nc));
  // each list pair's carried record, or -1
  std::vector<int32_t> from(std::size_t(np), -1);
  const int64_t n = list.particles();
#pragma omp parallel for schedule(static) if (np > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    const int32_t r = runOfId[std::size_t(p.id[std::size_t(i)])];
    if (r < 0) continue;
    for (int32_t k = list.rowStart[std::size_t(i)]; k < list.rowStart[std::size_t(i) + 1]; ++k) {
      const int64_t pid = p.id[std::size_t(list.partner[std::size_t(k)])];
      const int64_t* b = carried.partnerId.data() + runStart[r];
      const int64_t* e = carried.partnerId.data() + runStart[r + 1];
      const int64_t* it = std::lower_bound(b, e, pid);
      if (it != e && *it == pid) from[std::size_t(k)] = int32_t(it - carried.partnerId.data());
    }
  }
  assign(posOf, std::size_t(np), [&](std::size_t k, double* h) {
    const int32_t f = from[k];
    if (f < 0) return false;
    std::copy_n(carried.data.data() + std::size_t(f) * w, w, h);
    return true;
  });
}

std::vector<int64_t> PairHistory::slotsFor(int64_t matched) {
  // A rebuild's contacts fit in the blocks as they are: they held the last step's contacts,
  // of which the carried ones are a subset. Kept, with their caps, the blocks are neither
  // freed and zeroed here nor regrown by the next two steps (a step keeps a block whose cap
  // matches its thread's arena): freeing and regrowing them, three allocations, took about a
  // fifth of a rebuild's time at 1e5, in memset and page faults (docs/performance.md#rebuild). A
  // block's last slot, its zero, is never written (HistoryBlock), so it needs no zeroing.
  const int64_t perBlock = kSlotMask - 1;  // the slots a posOf entry can name
  const auto slots = [&](const HistoryBlock& b) {
    return std::clamp<int64_t>(b.cap - 1, 0, perBlock);
  };
  int64_t room = 0;
  for (const HistoryBlock& b : last) room += slots(b);
  if (room < matched) {  // a restart's carried history, into fresh blocks
    last.clear();
    const int64_t blocks = (matched + perBlock - 1) / perBlock;
    last.resize(std::size_t(blocks));
    for (int64_t bi = 0; bi < blocks; ++bi) {
      HistoryBlock& b = last[std::size_t(bi)];
      b.cap = std::min(perBlock, matched - bi * perBlock) + 1;  // + the zero slot
      b.data.assign(std::size_t(b.cap * width), 0.0);
    }
  }
  std::vector<int64_t> first(last.size() + 1, 0);
  for (std::size_t bi = 0; bi < last.size(); ++bi)
    first[bi + 1] = first[bi] + slots(last[bi]);
  return first;
}

std::size_t PairHistory::bytes() const {
  std::size_t s = 0;
  for (const auto* v : {&last, &next})
    for (const HistoryBlock& b : *v) s += b.data.capacity() * sizeof(double);
  return s;
}

}  // namespace dem
