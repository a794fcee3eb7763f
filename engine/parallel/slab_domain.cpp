// A World's slab of an MPI job (dem/mpi.hpp): x slabs, one per rank, ghosts from the two
// neighbouring slabs, migration at rebuilds with the contacts' history.
//
// Why the bits do not depend on the rank count: a particle's force is the sum of its pair
// contacts in id order (its own row by partner id, then its in-pairs by owner id:
// neighbor_list.hpp) plus its wall contacts, each evaluated from the two bodies' state and
// the pair's history. A rank holds every partner of its own particles (the ghosts within the
// cutoff of its slab), their state as their owners have it (updateGhosts, after every drift)
// and the history of every pair and wall contact of its own particles, which it evaluated
// itself since the contact began or received with a particle that arrived. What a rank
// computes for its ghosts is discarded: their state is overwritten before it is read.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "contact/wall_forces.hpp"
#include "dem/mpi.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/spatial_sort.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

// A particle as it travels: its 17 doubles of state, then its material and id bit-copied
// into a double each.
constexpr int kRecord = 19;
// What updateGhosts sends of each ghost: position, velocity, spin.
constexpr int kMotion = 9;

template <class F>
void forEachStateArray(ParticleState& p, F&& f) {
  for (auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                  &p.fz, &p.tx, &p.ty, &p.tz, &p.radius, &p.invMass})
    f(*a);
}

void packParticle(ParticleState& p, std::size_t s, std::vector<double>& out) {
  forEachStateArray(p, [&](std::vector<double>& a) { out.push_back(a[s]); });
  double m, id;
  const int64_t mat = p.material[s];
  std::memcpy(&m, &mat, sizeof m);
  std::memcpy(&id, &p.id[s], sizeof id);
  out.push_back(m);
  out.push_back(id);
}

void appendParticle(ParticleState& p, const double* r) {
  const std::size_t k = p.size();
  p.resize(k + 1);
  int q = 0;
  forEachStateArray(p, [&](std::vector<double>& a) { a[k] = r[q++]; });
  int64_t mat, id;
  std::memcpy(&mat, &r[q++], sizeof mat);
  std::memcpy(&id, &r[q++], sizeof id);
  p.material[k] = int32_t(mat);
  p.id[k] = id;
}

// Sends `out` to rank `to` and receives what rank `from` sends (either may be MPI_PROC_NULL).
std::vector<double> sendRecv(MPI_Comm comm, int to, const std::vector<double>& out, int from) {
  long long n = (long long)out.size(), m = 0;
  MPI_Sendrecv(&n, 1, MPI_LONG_LONG, to, 0, &m, 1, MPI_LONG_LONG, from, 0, comm,
               MPI_STATUS_IGNORE);
  std::vector<double> in(static_cast<std::size_t>(m));
  MPI_Sendrecv(out.data(), int(n), MPI_DOUBLE, to, 1, in.data(), int(m), MPI_DOUBLE, from, 1,
               comm, MPI_STATUS_IGNORE);
  return in;
}

// One carried pair history or wall history, as it travels: the two ids (a wall's index in
// the second), then `width` doubles.
void packIds(int64_t a, int64_t b, const double* h, int width, std::vector<double>& out) {
  double da, db;
  std::memcpy(&da, &a, sizeof da);
  std::memcpy(&db, &b, sizeof db);
  out.push_back(da);
  out.push_back(db);
  out.insert(out.end(), h, h + width);
}

int64_t idAt(const double* r) {
  int64_t v;
  std::memcpy(&v, r, sizeof v);
  return v;
}

// The pair records sorted by (owner, partner), each pair once: PairHistory::attach reads a
// run per owner, sorted by partner. Two ranks that both evaluated a pair hold the same bytes.
void sortUnique(CarriedHistory& c, int width) {
  std::vector<std::size_t> order(c.ownerId.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return c.ownerId[a] != c.ownerId[b] ? c.ownerId[a] < c.ownerId[b]
                                        : c.partnerId[a] < c.partnerId[b];
  });
  CarriedHistory out;
  for (const std::size_t k : order) {
    if (!out.ownerId.empty() && out.ownerId.back() == c.ownerId[k] &&
        out.partnerId.back() == c.partnerId[k])
      continue;
    out.ownerId.push_back(c.ownerId[k]);
    out.partnerId.push_back(c.partnerId[k]);
    out.data.insert(out.data.end(), c.data.begin() + std::ptrdiff_t(k * std::size_t(width)),
                    c.data.begin() + std::ptrdiff_t((k + 1) * std::size_t(width)));
  }
  c = std::move(out);
}

class SlabDomain : public Domain {
 public:
  SlabDomain(MPI_Comm comm, std::vector<double> cuts) : cuts_(std::move(cuts)) {
    MPI_Comm_dup(comm, &comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    left_ = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    right_ = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
  }
  ~SlabDomain() override { MPI_Comm_free(&comm_); }

  void updateGhosts(WorldCore& w) override;
  double agreeOnDisplacement(double moved2) override;
  void redistribute(WorldCore& w, CarriedHistory& carried, bool sort) override;
  Status supports(const WorldCore& w) const override;

 private:
  int slabOf(double x) const {
    const auto it = std::upper_bound(cuts_.begin() + 1, cuts_.end() - 1, x);
    return int(it - (cuts_.begin() + 1));
  }
  double cutoff(const WorldCore& w) const;
  // An exchange in two phases, 0: to the right neighbour, from the left; 1: to the left, from
  // the right. What a rank sends in phase k is for its side kSends[k] (0: left, 1: right) and
  // what it receives comes from its side kFills[k].
  static constexpr int kSends[2] = {1, 0}, kFills[2] = {0, 1};
  std::vector<double> shift(int phase, const std::vector<double>& out) const {
    return phase == 0 ? sendRecv(comm_, right_, out, left_) : sendRecv(comm_, left_, out, right_);
  }
  void migrate(WorldCore& w, CarriedHistory& carried);
  void makeGhosts(WorldCore& w, double h);

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, left_ = MPI_PROC_NULL, right_ = MPI_PROC_NULL;
  std::vector<double> cuts_;  // slab r is [cuts_[r], cuts_[r + 1]); the end slabs run on
  bool distributed_ = false;  // every rank holds only its own particles and its ghosts
  // the owned slots whose copies each neighbour holds (0: left, 1: right), and the ghosts
  // each neighbour's copies fill: slots [ghostStart_[side], + ghostCount_[side])
  std::vector<int32_t> sendSlots_[2];
  std::size_t ghostStart_[2] = {0, 0}, ghostCount_[2] = {0, 0};
};

double SlabDomain::cutoff(const WorldCore& w) const {
  double r = 0.0;
  for (std::size_t i = 0; i < w.ownedCount(); ++i) r = std::max(r, w.particles.radius[i]);
  MPI_Allreduce(MPI_IN_PLACE, &r, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return 2.0 * r + w.skin;
}

Status SlabDomain::supports(const WorldCore& w) const {
  for (const auto& e : w.effects())
    if (!dynamic_cast<const WallContacts*>(e.get()))
      return Error{w.model().sourceFile + ": effect '" + e->name() +
                   "' does not run decomposed over MPI ranks yet (pairs, walls and gravity "
                   "do); run it on one rank"};
  return {};
}

double SlabDomain::agreeOnDisplacement(double moved2) {
  // {the largest displacement, whether any rank's is NaN}: MPI's max of a NaN is not defined
  double v[2] = {std::isnan(moved2) ? 0.0 : moved2, std::isnan(moved2) ? 1.0 : 0.0};
  MPI_Allreduce(MPI_IN_PLACE, v, 2, MPI_DOUBLE, MPI_MAX, comm_);
  return v[1] > 0.0 ? std::nan("") : v[0];
}

void SlabDomain::updateGhosts(WorldCore& w) {
  if (!distributed_) return;
  ParticleState& p = w.particles;
  for (int phase = 0; phase < 2; ++phase) {
    std::vector<double> out;
    out.reserve(sendSlots_[kSends[phase]].size() * kMotion);
    for (const int32_t s : sendSlots_[kSends[phase]])
      for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        out.push_back((*a)[std::size_t(s)]);
    const std::vector<double> in = shift(phase, out);
    const std::size_t g0 = ghostStart_[kFills[phase]];
    for (std::size_t k = 0; k < ghostCount_[kFills[phase]]; ++k) {
      const double* r = in.data() + k * kMotion;
      int q = 0;
      for (auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        (*a)[g0 + k] = r[q++];
    }
  }
}

void SlabDomain::redistribute(WorldCore& w, CarriedHistory& carried, bool sort) {
  ParticleState& p = w.particles;
  p.resize(w.ownedCount());  // the ghosts go: they are made again below
  migrate(w, carried);
  w.owned = p.size();
  const double h = cutoff(w);
  if (sort && p.size() > 1) {
    CellGrid grid;
    grid.build(p, h);
    p.permute(spatialOrder(p, grid));
  }
  makeGhosts(w, h);
  distributed_ = true;
}

// The particles outside this rank's slab go to the rank whose slab holds them, with the
// history of their pair and wall contacts; this rank's records of pairs between two of its
// ghosts are dropped (it evaluated them from state it did not own, since an arbitrary step).
void SlabDomain::migrate(WorldCore& w, CarriedHistory& carried) {
  ParticleState& p = w.particles;
  const int hw = w.history.width;
  WallContacts* walls = w.findEffect<WallContacts>();
  const EffectSet& fx = w.model().effects;  // a wall contact's history: WallContacts' width
  const int ww = (fx.friction ? 3 : 0) + (fx.rolling ? 3 : 0);
  std::vector<char> leave(p.size(), 0);
  std::vector<int> destOf(std::size_t(w.nextId), -1);  // by id: where a leaving particle goes
  std::vector<char> mine(std::size_t(w.nextId), 0);      // by id: owned here before it
  for (std::size_t s = 0; s < p.size(); ++s) {
    const int r = slabOf(p.x[s]);
    if (r != rank_) {
      leave[s] = 1;
      destOf[std::size_t(p.id[s])] = r;
    }
    mine[std::size_t(p.id[s])] = 1;
  }
  if (!distributed_) {  // every rank holds every particle and every record: each keeps its own
    p.removeIf(leave);
    return;
  }
  // what goes to each neighbour (0: left, 1: right): particles, pair records, wall records
  std::vector<double> parts[2], pairs[2], wallRecs[2];
  auto sideOf = [&](int r) { return r < rank_ ? 0 : 1; };
  for (std::size_t s = 0; s < p.size(); ++s)
    if (leave[s]) packParticle(p, s, parts[sideOf(destOf[std::size_t(p.id[s])])]);
  CarriedHistory kept;
  for (std::size_t k = 0; k < carried.ownerId.size(); ++k) {
    const int64_t a = carried.ownerId[k], b = carried.partnerId[k];
    const double* h = carried.data.data() + k * std::size_t(hw);
    const int da = destOf[std::size_t(a)], db = destOf[std::size_t(b)];
    if (da >= 0) packIds(a, b, h, hw, pairs[sideOf(da)]);
    if (db >= 0 && (da < 0 || sideOf(db) != sideOf(da))) packIds(a, b, h, hw, pairs[sideOf(db)]);
    if (!mine[std::size_t(a)] && !mine[std::size_t(b)]) continue;  // two ghosts': dropped
    kept.ownerId.push_back(a);
    kept.partnerId.push_back(b);
    kept.data.insert(kept.data.end(), h, h + hw);
  }
  if (walls)
    for (std::size_t k = 0; k < walls->pid.size(); ++k) {
      const int d = destOf[std::size_t(walls->pid[k])];
      if (d >= 0) packIds(walls->pid[k], walls->wall[k], walls->hist.data() + k * ww, ww,
                          wallRecs[sideOf(d)]);
    }
  p.removeIf(leave);
  std::vector<int64_t> arrived;
  std::vector<double> wallsIn;
  for (int phase = 0; phase < 2; ++phase) {
    const std::vector<double> in = shift(phase, parts[kSends[phase]]);
    for (std::size_t k = 0; k + kRecord <= in.size(); k += kRecord) {
      appendParticle(p, in.data() + k);
      arrived.push_back(p.id.back());
    }
    const std::vector<double> hin = shift(phase, pairs[kSends[phase]]);
    for (std::size_t k = 0; k + 2 + hw <= hin.size(); k += std::size_t(2 + hw)) {
      kept.ownerId.push_back(idAt(&hin[k]));
      kept.partnerId.push_back(idAt(&hin[k + 1]));
      kept.data.insert(kept.data.end(), hin.begin() + std::ptrdiff_t(k + 2),
                       hin.begin() + std::ptrdiff_t(k + 2 + hw));
    }
    const std::vector<double> win = shift(phase, wallRecs[kSends[phase]]);
    wallsIn.insert(wallsIn.end(), win.begin(), win.end());
  }
  sortUnique(kept, hw);
  carried = std::move(kept);
  // the arrivals' wall records replace what this rank evaluated for them as ghosts
  if (walls && ww > 0) {
    std::vector<char> arrivedId(std::size_t(w.nextId), 0);
    for (const int64_t id : arrived) arrivedId[std::size_t(id)] = 1;
    std::vector<int32_t> slot;
    std::vector<int64_t> pid;
    std::vector<int32_t> wall;
    std::vector<double> hist;
    for (std::size_t k = 0; k < walls->pid.size(); ++k) {
      if (arrivedId[std::size_t(walls->pid[k])]) continue;
      slot.push_back(-1);
      pid.push_back(walls->pid[k]);
      wall.push_back(walls->wall[k]);
      hist.insert(hist.end(), walls->hist.begin() + std::ptrdiff_t(k * ww),
                  walls->hist.begin() + std::ptrdiff_t((k + 1) * ww));
    }
    for (std::size_t k = 0; k + 2 + ww <= wallsIn.size(); k += std::size_t(2 + ww)) {
      slot.push_back(-1);
      pid.push_back(idAt(&wallsIn[k]));
      wall.push_back(int32_t(idAt(&wallsIn[k + 1])));
      hist.insert(hist.end(), wallsIn.begin() + std::ptrdiff_t(k + 2),
                  wallsIn.begin() + std::ptrdiff_t(k + 2 + ww));
    }
    walls->slot = std::move(slot);
    walls->pid = std::move(pid);
    walls->wall = std::move(wall);
    walls->hist = std::move(hist);
  }
}

// Copies of this rank's particles within h (the cutoff) of each neighbour's slab go to it, and
// its copies of theirs are appended after this rank's own particles.
void SlabDomain::makeGhosts(WorldCore& w, double h) {
  ParticleState& p = w.particles;
  const std::size_t n = p.size();
  sendSlots_[0].clear();
  sendSlots_[1].clear();
  for (std::size_t s = 0; s < n; ++s) {
    if (left_ != MPI_PROC_NULL && p.x[s] < cuts_[std::size_t(rank_)] + h)
      sendSlots_[0].push_back(int32_t(s));
    if (right_ != MPI_PROC_NULL && p.x[s] >= cuts_[std::size_t(rank_) + 1] - h)
      sendSlots_[1].push_back(int32_t(s));
  }
  for (int phase = 0; phase < 2; ++phase) {
    std::vector<double> out;
    for (const int32_t s : sendSlots_[kSends[phase]]) packParticle(p, std::size_t(s), out);
    const std::vector<double> in = shift(phase, out);
    ghostStart_[kFills[phase]] = p.size();
    ghostCount_[kFills[phase]] = in.size() / kRecord;
    for (std::size_t k = 0; k + kRecord <= in.size(); k += kRecord) appendParticle(p, in.data() + k);
  }
}

}  // namespace

Status decompose(World& world, MPI_Comm comm) {
  WorldCore& c = coreOf(world);
  const Model& m = c.model();
  if (c.domain) return Error{m.sourceFile + ": the World is decomposed already"};
  int size = 1;
  MPI_Comm_size(comm, &size);
  const double lo = m.container.lo.x(), hi = m.container.hi.x();
  if (!(hi > lo))
    return Error{m.sourceFile + ": container: a decomposed World cuts the container into x "
                                "slabs, and the model has none"};
  if (c.dt == 0.0)
    if (Status s = world.resolveTimeStep(); !s) return s;
  std::vector<double> cuts(std::size_t(size) + 1);
  for (int r = 0; r <= size; ++r) cuts[std::size_t(r)] = lo + (hi - lo) * double(r) / size;
  double rMax = 0.0;
  for (double r : c.particles.radius) rMax = std::max(rMax, r);
  const double h = 2.0 * rMax + c.skin, width = (hi - lo) / size;
  if (size > 1 && width < h)
    return Error{m.sourceFile + ": container: " + std::to_string(size) + " x slabs of " +
                 std::to_string(width) + " m are narrower than the cutoff " + std::to_string(h) +
                 " m (the largest diameter plus the skin) that a slab's ghosts span; use at most " +
                 std::to_string(std::max(1, int((hi - lo) / h))) + " ranks"};
  auto d = std::make_unique<SlabDomain>(comm, std::move(cuts));
  if (Status s = d->supports(c); !s) return s;
  c.owned = c.particles.size();
  c.domain = std::move(d);
  c.listValid = false;  // the next evaluation keeps this rank's particles and makes its ghosts
  return {};
}

ParticleState gatherParticles(const World& world, MPI_Comm comm, int root) {
  const WorldCore& c = coreOf(world);
  ParticleState& p = const_cast<ParticleState&>(c.particles);  // (packParticle only reads)
  std::vector<double> mine;
  for (std::size_t s = 0; s < c.ownedCount(); ++s) packParticle(p, s, mine);
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int n = int(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), starts(static_cast<std::size_t>(size), 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::vector<double> all;
  if (rank == root) {
    for (int r = 1; r < size; ++r) starts[std::size_t(r)] = starts[std::size_t(r) - 1] + counts[std::size_t(r) - 1];
    all.resize(std::size_t(starts.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), starts.data(), MPI_DOUBLE,
              root, comm);
  ParticleState out;
  if (rank != root) return out;
  ParticleState unordered;
  for (std::size_t k = 0; k + kRecord <= all.size(); k += kRecord) appendParticle(unordered, all.data() + k);
  const std::vector<int32_t> order = unordered.slotsInIdOrder();
  unordered.permute(order);
  return unordered;
}

}  // namespace dem
