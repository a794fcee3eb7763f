#include "core/parallel.hpp"
#include "neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dem {

namespace {

// Calls f(j) for every particle j in the 27 cells around particle i.
template <class F>
inline void forEachNearby(const CellGrid& g, const ParticleState& p, std::size_t i, F&& f) {
  const int cx = g.coord(p.x[i], 0), cy = g.coord(p.y[i], 1), cz = g.coord(p.z[i], 2);
  for (int z = std::max(0, cz - 1); z <= std::min(g.dims[2] - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(g.dims[1] - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(g.dims[0] - 1, cx + 1); ++x) {
        const int c = (z * g.dims[1] + y) * g.dims[0] + x;
        for (int32_t k = g.cellStart[c]; k < g.cellStart[c + 1]; ++k) f(g.cellItems[k]);
      }
}

inline bool nearPair(const ParticleState& p, std::size_t i, std::size_t j, double skin) {
  const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  const double c = p.radius[i] + p.radius[j] + skin;
  return dx * dx + dy * dy + dz * dz < c * c;
}

}  // namespace

void NeighborList::build(const ParticleState& p, const CellGrid& grid, double skinIn) {
  skin = skinIn;
  const int64_t n = int64_t(p.size());
  rowStart.assign(n + 1, 0);
  // pass 1: count each owner's partners (partner id greater than owner id)
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    int32_t c = 0;
    forEachNearby(grid, p, i, [&](int32_t j) {
      if (p.id[j] > p.id[i] && nearPair(p, i, j, skin)) ++c;
    });
    rowStart[i + 1] = c;
  }
  for (int64_t i = 0; i < n; ++i) rowStart[i + 1] += rowStart[i];
  const int64_t np = rowStart[n];
  owner.resize(np);
  partner.resize(np);
  ownerId.resize(np);
  partnerId.resize(np);
  // pass 2: fill and sort each row by partner id
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    int32_t w = rowStart[i];
    forEachNearby(grid, p, i, [&](int32_t j) {
      if (p.id[j] > p.id[i] && nearPair(p, i, j, skin)) partner[w++] = j;
    });
    std::sort(partner.begin() + rowStart[i], partner.begin() + rowStart[i + 1],
              [&](int32_t a, int32_t b) { return p.id[a] < p.id[b]; });
    for (int32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) {
      owner[k] = int32_t(i);
      ownerId[k] = p.id[i];
      partnerId[k] = p.id[partner[k]];
    }
  }
  // transpose, each particle's in-pairs sorted by owner id
  inStart.assign(n + 1, 0);
  for (int64_t k = 0; k < np; ++k) ++inStart[partner[k] + 1];
  for (int64_t i = 0; i < n; ++i) inStart[i + 1] += inStart[i];
  inPair.resize(np);
  {
    std::vector<int32_t> fill(inStart.begin(), inStart.end() - 1);
    for (int64_t k = 0; k < np; ++k) inPair[fill[partner[k]]++] = int32_t(k);
  }
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i)
    std::sort(inPair.begin() + inStart[i], inPair.begin() + inStart[i + 1],
              [&](int32_t a, int32_t b) { return ownerId[a] < ownerId[b]; });
  // the two lists of each particle, in summation order, in one (one loop per particle in
  // the gather, not two: the loop's exit is a branch that mispredicts once per particle)
  sumStart.resize(n + 1);
  sumStart[0] = 0;
  for (int64_t i = 0; i < n; ++i)
    sumStart[i + 1] = sumStart[i] + (inStart[i + 1] - inStart[i]) + (rowStart[i + 1] - rowStart[i]);
  sumEntry.resize(2 * np);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    int32_t w = sumStart[i];
    for (int32_t q = inStart[i]; q < inStart[i + 1]; ++q) sumEntry[w++] = 2 * inPair[q] + 1;
    for (int32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) sumEntry[w++] = 2 * k;
  }
  refX = p.x;
  refY = p.y;
  refZ = p.z;
  material = n > 0 ? p.material[0] : -1;
  for (int64_t i = 1; i < n && material >= 0; ++i)
    if (p.material[i] != material) material = -1;
  ++builds;
}

double NeighborList::maxDisplacement2(const ParticleState& p) const {
  const int64_t n = int64_t(p.size());
  if (int64_t(refX.size()) != n) return 1e300;
  double m = 0.0;
  int bad = 0;  // a max reduction drops NaN, so non-finite positions are counted apart
#pragma omp parallel for schedule(static) if (n > kParallelMin) reduction(max : m) reduction(| : bad)
  for (int64_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - refX[i], dy = p.y[i] - refY[i], dz = p.z[i] - refZ[i];
    const double d2 = dx * dx + dy * dy + dz * dz;
    bad |= !std::isfinite(d2);
    m = std::max(m, d2);
  }
  return bad ? std::numeric_limits<double>::quiet_NaN() : m;
}

void PairHistory::carry(const NeighborList& oldList, const NeighborList& newList,
                        int64_t maxId) {
  const int w = width;
  std::vector<double> fresh(newList.pairs() * w, 0.0);
  if (w > 0 && !data.empty()) {
    // old rows by owner id: pairs of one owner are contiguous and sorted by partner id
    std::vector<int32_t> rowOfId(maxId + 2, -1);
    const int64_t nOld = int64_t(oldList.rowStart.size()) - 1;
    for (int64_t r = 0; r < nOld; ++r)
      if (oldList.rowStart[r + 1] > oldList.rowStart[r])
        rowOfId[oldList.ownerId[oldList.rowStart[r]]] = int32_t(r);
    const int64_t np = int64_t(newList.pairs());
#pragma omp parallel for schedule(static) if (np > kParallelMin)
    for (int64_t k = 0; k < np; ++k) {
      const int32_t r = rowOfId[newList.ownerId[k]];
      if (r < 0) continue;
      const int64_t* b = oldList.partnerId.data() + oldList.rowStart[r];
      const int64_t* e = oldList.partnerId.data() + oldList.rowStart[r + 1];
      const int64_t* it = std::lower_bound(b, e, newList.partnerId[k]);
      if (it == e || *it != newList.partnerId[k]) continue;
      const int64_t old = it - oldList.partnerId.data();
      for (int c = 0; c < w; ++c) fresh[k * w + c] = data[old * w + c];
    }
  }
  data.swap(fresh);
}

}  // namespace dem
