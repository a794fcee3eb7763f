#include "core/parallel.hpp"
#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dem {

namespace {

// Calls f(k0, k1) for the ranges of cellItems that hold the particles of the 27 cells around
// a point in cell (cx, cy, cz): the three cells of one x-row are consecutive in the grid, so
// their items are one range (9 ranges, not 27 loops of two or three items).
template <class F>
inline void forEachNearbyRange(const CellGrid& g, int cx, int cy, int cz, F&& f) {
  const int x0 = std::max(0, cx - 1), x1 = std::min(g.dims[0] - 1, cx + 1);
  for (int z = std::max(0, cz - 1); z <= std::min(g.dims[2] - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(g.dims[1] - 1, cy + 1); ++y) {
      const int row = (z * g.dims[1] + y) * g.dims[0];
      f(g.cellStart[row + x0], g.cellStart[row + x1 + 1]);
    }
}

// A digest of the ids of the first n slots: changes when any of them moves or goes.
// (a weighted sum, which vectorises: two ids that trade slots, or an id that goes, change it)
uint64_t digestOfSlots(const ParticleState& p, int64_t n) {
  const int64_t* __restrict id = p.id.data();
  uint64_t h = uint64_t(n);
  for (int64_t i = 0; i < n; ++i) h += uint64_t(id[i] + 1) * uint64_t(2 * i + 1);
  return h;
}

}  // namespace

void NeighborList::storeReferencePositions(const ParticleState& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  const std::vector<double>* const pos[3] = {&p.x, &p.y, &p.z};
  std::vector<float>* const ref[3] = {&refX, &refY, &refZ};
  double error2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    // the grid's box holds every particle (it spans their bounding box): its centre is the
    // origin, and no coordinate is further from it than half its width
    const double half = 0.5 * grid.dims[a] * grid.cell;
    refOrigin[a] = grid.lo[a] + half;
    std::vector<float>& r = *ref[a];
    r.resize(n);
    const double* __restrict v = pos[a]->data();
    float* __restrict out = r.data();
    const double o = refOrigin[a];
    for (std::size_t i = 0; i < n; ++i) out[i] = float(v[i] - o);
    // a stored coordinate is within half an ulp of a float of magnitude <= half: 2^-24 of
    // it, doubled for the subtraction's own rounding and any slack
    error2 += (half * 0x1p-23) * (half * 0x1p-23);
  }
  refError = std::sqrt(error2);
}

double NeighborList::rebuildDisplacement() const { return std::max(0.0, 0.5 * skin - refError); }

void NeighborList::build(const ParticleState& p, const CellGrid& grid, double skinIn) {
  skin = skinIn;
  gridCell = grid.cell;
  const int64_t n = int64_t(p.size());
  rowStart.assign(n + 1, 0);
  const int threads = n > kParallelMin ? std::max(1, omp_get_max_threads()) : 1;
  // per-thread rows of partners, freed on return (a page fault per 4 kB when the next build
  // allocates them again costs ~1% of the build; keeping them would cost 4 bytes per pair)
  std::vector<std::vector<int32_t>> found(static_cast<std::size_t>(threads));
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict rad = p.radius.data();
  const int64_t* __restrict id = p.id.data();
  const int32_t* __restrict items = grid.cellItems.data();
  // One scan of the cells per particle: each thread appends the partners (larger id, closer
  // than r_i + r_j + skin) of its block of particles to its own buffer, row after row, each
  // row sorted by id; after the prefix sum over row lengths, it copies its rows into place.
  // The test is branch-free (every candidate is written, the count advances by 0 or 1): at
  // a coin-toss rate of yes and no, branches would mispredict on every other candidate.
  int64_t tested = 0;
#pragma omp parallel num_threads(threads) if (threads > 1) reduction(+ : tested)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int64_t i0 = n * t / nt, i1 = n * (t + 1) / nt;
    std::vector<int32_t>& mine = found[std::size_t(t)];
    mine.resize(std::size_t(8 * (i1 - i0) + 64));
    std::size_t used = 0;
    for (int64_t i = i0; i < i1; ++i) {
      const int cx = grid.coord(x[i], 0), cy = grid.coord(y[i], 1), cz = grid.coord(z[i], 2);
      std::size_t candidates = 0;
      forEachNearbyRange(grid, cx, cy, cz, [&](int32_t k0, int32_t k1) { candidates += k1 - k0; });
      tested += int64_t(candidates);
      if (used + candidates > mine.size()) mine.resize(2 * (used + candidates) + 64);
      int32_t* __restrict out = mine.data() + used;
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i] + skin;
      const int64_t idi = id[i];
      int32_t w = 0;
      forEachNearbyRange(grid, cx, cy, cz, [&](int32_t k0, int32_t k1) {
        for (int32_t k = k0; k < k1; ++k) {
          const int32_t j = items[k];
          const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
          const double c = ri + rad[j];
          const int keep = int(id[j] > idi) & int(dx * dx + dy * dy + dz * dz < c * c);
          out[w] = j;
          w += keep;
        }
      });
      std::sort(out, out + w, [&](int32_t a, int32_t b) { return id[a] < id[b]; });
      rowStart[i + 1] = w;
      used += std::size_t(w);
    }
#pragma omp barrier
#pragma omp single
    {
      for (int64_t i = 0; i < n; ++i) rowStart[i + 1] += rowStart[i];
      const int64_t np = rowStart[n];
      partner.resize(np);
    }  // implicit barrier
    std::copy(mine.begin(), mine.begin() + used, partner.begin() + rowStart[i0]);
    std::vector<int32_t>().swap(mine);
  }
  const int64_t np = rowStart[n];
  candidates = tested;
  slotDigest = digestOfSlots(p, n);
  // transpose: each particle's in-pairs, sorted by owner id
  inStart.assign(static_cast<std::size_t>(n) + 1, 0);
  inPair.resize(static_cast<std::size_t>(np));
  for (int64_t k = 0; k < np; ++k) ++inStart[partner[k] + 1];
  for (int64_t i = 0; i < n; ++i) inStart[i + 1] += inStart[i];
  {
    std::vector<int32_t> fill(inStart.begin(), inStart.end() - 1);
    for (int64_t k = 0; k < np; ++k) inPair[fill[partner[k]]++] = int32_t(k);
  }
  {
    // each pair's owner slot, for the sort: the build's scratch (the found rows, as large,
    // are already freed)
    std::vector<int32_t> ownerOfPair(static_cast<std::size_t>(np));
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int64_t i = 0; i < n; ++i)
      for (int32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) ownerOfPair[k] = int32_t(i);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int64_t i = 0; i < n; ++i)
      std::sort(inPair.begin() + inStart[i], inPair.begin() + inStart[i + 1],
                [&](int32_t a, int32_t b) { return id[ownerOfPair[a]] < id[ownerOfPair[b]]; });
  }
  storeReferencePositions(p, grid);
  material = n > 0 ? p.material[0] : -1;
  for (int64_t i = 1; i < n && material >= 0; ++i)
    if (p.material[i] != material) material = -1;
  ++builds;
}

int32_t NeighborList::ownerOf(std::size_t k) const {
  // the last row that starts at or before k
  return int32_t(std::upper_bound(rowStart.begin(), rowStart.end(), int32_t(k)) -
                 rowStart.begin()) - 1;
}

bool NeighborList::sameSlots(const ParticleState& p) const {
  return int64_t(p.size()) >= particles() && digestOfSlots(p, particles()) == slotDigest;
}

std::size_t NeighborList::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return b(partner) + b(rowStart) + b(inStart) + b(inPair) + b(refX) + b(refY) + b(refZ);
}

double NeighborList::maxDisplacement2(const ParticleState& p) const {
  const int64_t n = int64_t(p.size());
  if (int64_t(refX.size()) != n) return 1e300;
  double m = 0.0;
  int bad = 0;  // a max reduction drops NaN, so non-finite positions are counted apart
#pragma omp parallel for schedule(static) if (n > kParallelMin) reduction(max : m) reduction(| : bad)
  for (int64_t i = 0; i < n; ++i) {
    const double dx = (p.x[i] - refOrigin[0]) - double(refX[i]);
    const double dy = (p.y[i] - refOrigin[1]) - double(refY[i]);
    const double dz = (p.z[i] - refOrigin[2]) - double(refZ[i]);
    const double d2 = dx * dx + dy * dy + dz * dz;
    bad |= !std::isfinite(d2);
    m = std::max(m, d2);
  }
  return bad ? std::numeric_limits<double>::quiet_NaN() : m;
}

}  // namespace dem
