#pragma once
// Verlet half list with a skin, built from the cell grid and rebuilt on the displacement
// criterion (any particle moved more than skin/2 since the last build).
//
// Each pair is stored once, owned by the particle with the smaller id; a row's partners are
// sorted by id, and each particle also has the list of pairs it is partner in (its in-pairs),
// sorted by owner id. Summing a particle's pair forces in "own row, then in-pairs" order
// therefore adds its contacts in an order fixed by ids, whatever the slot order, the thread
// count, or when the list was last rebuilt. Pairs outside contact contribute an exact zero,
// or nothing (a sum that starts at +0 is unchanged bit for bit by adding +-0). That is what
// makes runs bit-identical across thread counts and restarts, and partition-independent
// under MPI.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

struct NeighborList {
  // pairs, flat, grouped by owner row: row i (owner slot i) is pairs [rowStart[i],
  // rowStart[i + 1]); the owner is implied by the row, not stored (4 bytes per pair)
  std::vector<int32_t> partner;
  std::vector<int32_t> rowStart;  // size n+1, by owner slot
  // each particle's in-pairs, the pairs it is partner in, by owner id: pairs
  // inPair[inStart[i] .. inStart[i + 1]) (its own row, by partner id, is rowStart's)
  std::vector<int32_t> inStart, inPair;
  // a digest of the particles' ids by slot at the build: a pair's ids are its slots' ids only
  // while the slots are unchanged (WorldCore carries the history out before particles are
  // re-sorted or removed; sameSlots checks it)
  uint64_t slotDigest = 0;
  // positions at the last build, relative to refOrigin (the centre of the grid's box), in
  // single precision: the displacement criterion needs them to a small fraction of the
  // skin, not to the last bit. refError bounds what that rounding adds to a displacement
  // measured against them (2^-23 of the box's half width per axis, in quadrature; for a
  // metre-wide bed 0.1 um), and the criterion rebuilds that much early (rebuildDisplacement).
  std::vector<float> refX, refY, refZ;
  double refOrigin[3] = {0, 0, 0};
  double refError = 0.0;
  double skin = 0.0;
  double gridCell = 0.0;  // the cell edge of the grid it was built from, m (a diagnostic)
  int64_t builds = 0;
  int32_t material = -1;  // every particle's material when all share one, else -1
  int64_t candidates = 0;  // distance tests of the last build (the search's work, for tests)

  std::size_t pairs() const { return partner.size(); }
  int64_t particles() const { return int64_t(rowStart.size()) - 1; }
  // Calls f(k, i, j) for every pair k, owner slot i, partner slot j, in list order.
  template <class F>
  void forEachPair(F&& f) const {
    for (int64_t i = 0; i < particles(); ++i)
      for (int32_t k = rowStart[std::size_t(i)]; k < rowStart[std::size_t(i) + 1]; ++k)
        f(std::size_t(k), int32_t(i), partner[std::size_t(k)]);
  }
  // The owner slot of pair k (a binary search: for checks, not for loops).
  int32_t ownerOf(std::size_t k) const;
  // Whether p's first particles() slots hold the particles the list was built for (particles
  // appended since do not matter).
  bool sameSlots(const ParticleState& p) const;
  // Rebuilds from the grid: every pair closer than r_i + r_j + skin. Reuses the vectors'
  // memory (no page faults for a list of the same size); its scratch is freed on return.
  void build(const ParticleState& p, const CellGrid& grid, double skin);
  // Largest squared displacement since the last build; NaN when a position is not finite.
  double maxDisplacement2(const ParticleState& p) const;
  // The displacement since the last build past which the list must be rebuilt: half the skin,
  // less the reference positions' rounding (never negative).
  double rebuildDisplacement() const;
  // Bytes held (vector capacities).
  std::size_t bytes() const;

 private:
  void storeReferencePositions(const ParticleState& p, const CellGrid& grid);
};

}  // namespace dem
