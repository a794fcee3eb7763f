#pragma once
// Verlet half list with a skin, built from the cell grid and rebuilt on the displacement
// criterion (any particle moved more than skin/2 since the last build).
//
// Each pair is stored once, owned by the particle with the smaller id; a row's partners are
// sorted by id, and each particle also has the list of pairs it is partner in, sorted by
// owner id. Summing a particle's pair forces in "in-pairs then own row" order therefore adds
// its contacts in ascending partner id, whatever the slot order, the thread count, or when the
// list was last rebuilt. Pairs outside contact contribute an exact zero. That is what makes
// runs bit-identical across thread counts and restarts, and partition-independent under MPI.
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "neighbor/cell_grid.hpp"

namespace dem {

struct NeighborList {
  // pairs, flat, grouped by owner row
  std::vector<int32_t> owner, partner;
  std::vector<int64_t> ownerId, partnerId;
  std::vector<int32_t> rowStart;  // size n+1, by owner slot
  // transpose: pairs in which each particle is the partner
  std::vector<int32_t> inStart, inPair;
  // each particle's summation order in one list: its in-pairs (by owner id), then its own
  // row (by partner id), as 2 k + 1 (partner side: -F) or 2 k (owner side: +F)
  std::vector<int32_t> sumStart, sumEntry;
  // reference positions at the last build
  std::vector<double> refX, refY, refZ;
  double skin = 0.0;
  int64_t builds = 0;
  int32_t material = -1;  // every particle's material when all share one, else -1

  std::size_t pairs() const { return owner.size(); }
  // Rebuilds from the grid: every pair closer than r_i + r_j + skin.
  void build(const ParticleState& p, const CellGrid& grid, double skin);
  // Largest squared displacement since the last build; NaN when a position is not finite.
  double maxDisplacement2(const ParticleState& p) const;

 private:
  std::vector<std::vector<int32_t>> found_;  // per-thread scratch of build(), reused
};

// Contact history that follows pairs across rebuilds, keyed by the pair's ids.
// width = doubles per pair (3 tangential + 3 rolling, or fewer when sub-models are off).
struct PairHistory {
  int width = 0;
  std::vector<double> data;  // pairs * width
  // scratch of carry(), kept between rebuilds so its memory is reused
  std::vector<double> spare;
  std::vector<int32_t> rowOfId;
  // Moves history from the old list's pairs to the new list's pairs with the same ids.
  void carry(const NeighborList& oldList, const NeighborList& newList, int64_t maxId);
};

}  // namespace dem
