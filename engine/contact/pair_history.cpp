#include "contact/pair_history.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace dem {

double PairHistory::value(const std::vector<int32_t>& posOf, std::size_t k, int q) const {
  const int32_t s = posOf[k];
  if (s == 0) return 0.0;
  const HistoryBlock& b = last[std::size_t(s >> kArenaShift) - 1];
  return b.data[std::size_t(q * b.cap + (s & kSlotMask))];
}

void PairHistory::set(const std::vector<int32_t>& posOf, std::size_t k, int q, double v) {
  const int32_t s = posOf[k];
  HistoryBlock& b = last.at(std::size_t(s >> kArenaShift) - 1);  // s == 0: out of range
  b.data[std::size_t(q * b.cap + (s & kSlotMask))] = v;
}

void PairHistory::detach(const NeighborList& list, const std::vector<int32_t>& posOf,
                         CarriedHistory& out) const {
  const int w = width;
  if (w == 0 || posOf.size() != list.pairs()) return;
  double h[8];
  for (std::size_t k = 0; k < list.pairs(); ++k) {
    if (posOf[k] == 0) continue;
    bool any = false;
    for (int q = 0; q < w; ++q) any |= (h[q] = value(posOf, k, q)) != 0.0;
    if (!any) continue;
    out.ownerId.push_back(list.ownerId(k));
    out.partnerId.push_back(list.partnerId(k));
    out.data.insert(out.data.end(), h, h + w);
  }
}

void PairHistory::attach(const CarriedHistory& carried, const NeighborList& list,
                         std::vector<int32_t>& posOf, int64_t maxId) {
  const int w = width;
  const int64_t np = int64_t(list.pairs());
  if (w == 0 || carried.empty()) {
    posOf.assign(std::size_t(np), 0);
    clear();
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
#pragma omp parallel for schedule(static) if (np > kParallelMin)
  for (int64_t k = 0; k < np; ++k) {
    const int32_t r = runOfId[std::size_t(list.ownerId(std::size_t(k)))];
    if (r < 0) continue;
    const int64_t pid = list.partnerId(std::size_t(k));
    const int64_t* b = carried.partnerId.data() + runStart[r];
    const int64_t* e = carried.partnerId.data() + runStart[r + 1];
    const int64_t* it = std::lower_bound(b, e, pid);
    if (it != e && *it == pid) from[std::size_t(k)] = int32_t(it - carried.partnerId.data());
  }
  assign(posOf, std::size_t(np), [&](std::size_t k, double* h) {
    const int32_t f = from[k];
    if (f < 0) return false;
    std::copy_n(carried.data.data() + std::size_t(f) * w, w, h);
    return true;
  });
}

std::size_t PairHistory::bytes() const {
  std::size_t s = 0;
  for (const auto* v : {&last, &next})
    for (const HistoryBlock& b : *v) s += b.data.capacity() * sizeof(double);
  return s;
}

}  // namespace dem
