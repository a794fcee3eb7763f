#include "core/parallel.hpp"
#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dem {

namespace {

// Calls f(k0, k1) for the ranges of cellItems that hold the particles after item `self` in
// its own cell (ascending slots) and those of the 13 cells around it that come after its cell
// in the grid's order (z, then y, then x): every pair of particles in neighbouring cells is
// seen from exactly one of its ends, half the candidates of all 27 cells. Five ranges: the
// own cell after self through the cell x+1 (consecutive in the grid), the row y+1 at z, and
// the three rows at z+1.
template <class F>
inline void forEachForwardRange(const CellGrid& g, int cx, int cy, int cz, int32_t self, F&& f) {
  const int x0 = std::max(0, cx - 1), x1 = std::min(g.dims[0] - 1, cx + 1);
  const int own = (cz * g.dims[1] + cy) * g.dims[0] + cx;
  f(self + 1, g.cellStart[own + 1 + (cx < x1 ? 1 : 0)]);
  if (cy + 1 < g.dims[1]) {
    const int row = (cz * g.dims[1] + cy + 1) * g.dims[0];
    f(g.cellStart[row + x0], g.cellStart[row + x1 + 1]);
  }
  if (cz + 1 < g.dims[2])
    for (int y = std::max(0, cy - 1); y <= std::min(g.dims[1] - 1, cy + 1); ++y) {
      const int row = ((cz + 1) * g.dims[1] + y) * g.dims[0];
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
  // per thread: how many pairs each owner got from it, then where they go; freed on return
  // (a page fault per 4 kB when the next build allocates them again costs ~1% of the build;
  // keeping them would cost 4 bytes per particle and thread)
  std::vector<std::vector<int32_t>> got(static_cast<std::size_t>(threads));
  std::vector<int64_t> blockPairs(static_cast<std::size_t>(threads) + 1, 0);
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict rad = p.radius.data();
  const int64_t* __restrict id = p.id.data();
  const int32_t* __restrict items = grid.cellItems.data();
  const int32_t* __restrict cellOf = grid.cellOf.data();
  const int32_t* __restrict cellStart = grid.cellStart.data();
  // Each nearby pair is tested once, from the end that comes first in the grid's order
  // (forEachForwardRange): half the distance tests of a scan of all 27 cells. A pair is then
  // owned by its end with the smaller id, and each row sorted by id: the list is the same
  // whatever order the pairs were found in. The test is branch-free (every candidate is
  // written, the count advances by 0 or 1): at a coin-toss rate of yes and no, branches
  // would mispredict on every other candidate.
  int64_t tested = 0;
#pragma omp parallel num_threads(threads) if (threads > 1) reduction(+ : tested)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int64_t i0 = n * t / nt, i1 = n * (t + 1) / nt;
    // the pairs this thread found, as (owner, partner) slots: a vector of its own (a
    // push_back on a vector object beside another thread's would send their shared line
    // between the cores at every pair)
    std::vector<int32_t> mine;
    std::vector<int32_t>& count = got[std::size_t(t)];
    count.assign(std::size_t(n), 0);
    std::vector<int32_t> near;  // one particle's candidates that passed
    // room for the pairs the last build had per particle, and a tenth more (8 per particle
    // the first time): growing a vector of this size mid-scan costs a copy and page faults
    const double perParticle =
        n > 0 && !partner.empty() ? double(partner.size()) / double(n) : 8.0;
    mine.reserve(std::size_t(2.2 * perParticle * double(i1 - i0)) + 64);
    for (int64_t i = i0; i < i1; ++i) {
      const int cx = grid.coord(x[i], 0), cy = grid.coord(y[i], 1), cz = grid.coord(z[i], 2);
      const int32_t c = cellOf[i];
      // i's place among its cell's items (ascending slots: the grid's counting sort)
      const int32_t self = int32_t(
          std::lower_bound(items + cellStart[c], items + cellStart[c + 1], int32_t(i)) - items);
      std::size_t candidates = 0;
      forEachForwardRange(grid, cx, cy, cz, self,
                          [&](int32_t k0, int32_t k1) { candidates += k1 - k0; });
      tested += int64_t(candidates);
      if (near.size() < candidates) near.resize(2 * candidates + 64);
      int32_t* __restrict out = near.data();
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i] + skin;
      int32_t w = 0;
      forEachForwardRange(grid, cx, cy, cz, self, [&](int32_t k0, int32_t k1) {
        for (int32_t k = k0; k < k1; ++k) {
          const int32_t j = items[k];
          const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
          const double cut = ri + rad[j];
          out[w] = j;
          w += int(dx * dx + dy * dy + dz * dz < cut * cut);
        }
      });
      const int64_t idi = id[i];
      for (int32_t q = 0; q < w; ++q) {
        const int32_t j = out[q];
        const bool iOwns = idi < id[j];
        const int32_t owner = iOwns ? int32_t(i) : j;
        mine.push_back(owner);
        mine.push_back(iOwns ? j : int32_t(i));
        ++count[std::size_t(owner)];
      }
    }
#pragma omp barrier
    // rows: each thread the owners of its block, counted over every thread's pairs; then
    // where in each row each thread's pairs go (in thread order; the sort below fixes it)
    int64_t inBlock = 0;
    for (int64_t o = i0; o < i1; ++o) {
      int32_t len = 0;
      for (int u = 0; u < nt; ++u) len += got[std::size_t(u)][std::size_t(o)];
      rowStart[o + 1] = len;
      inBlock += len;
    }
    blockPairs[std::size_t(t) + 1] = inBlock;
#pragma omp barrier
#pragma omp single
    {
      for (int u = 0; u < nt; ++u) blockPairs[std::size_t(u) + 1] += blockPairs[std::size_t(u)];
      partner.resize(std::size_t(blockPairs[std::size_t(nt)]));
    }  // implicit barrier
    int64_t at = blockPairs[std::size_t(t)];
    for (int64_t o = i0; o < i1; ++o) {
      const int32_t len = rowStart[o + 1];
      rowStart[o + 1] = int32_t(at + len);  // the row's end; its start is the last one's
      for (int u = 0; u < nt; ++u) {
        int32_t& g = got[std::size_t(u)][std::size_t(o)];
        const int32_t k = g;
        g = int32_t(at);
        at += k;
      }
    }
#pragma omp barrier
    for (std::size_t q = 0; q < mine.size(); q += 2)
      partner[std::size_t(count[std::size_t(mine[q])]++)] = mine[q + 1];
    std::vector<int32_t>().swap(mine);
#pragma omp barrier
    for (int64_t i = i0; i < i1; ++i)
      std::sort(partner.begin() + rowStart[i], partner.begin() + rowStart[i + 1],
                [&](int32_t a, int32_t b) { return id[a] < id[b]; });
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
