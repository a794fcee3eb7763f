#include "core/parallel.hpp"
#include "core/spin_barrier.hpp"
#include "contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>

#include "contact/contact_law.hpp"

namespace dem {

namespace {

// The owners of a chunk's pairs [k0, k1), own[k - k0] (m + 1 entries, m = k1 - k0), from the
// row starts alone (the list stores no owner): a count of the rows that start at each pair,
// then a running sum. No branch per row: a loop over the rows mispredicts at every row's end
// (it took selectTouching from 10.7% to 13.4% of a plate drag's samples).
void ownersOfChunk(const int32_t* __restrict rowStart, int64_t i0, int64_t i1,
                   int32_t* __restrict own) {
  const int64_t k0 = rowStart[i0], m = rowStart[i1] - k0;
  std::fill(own, own + m + 1, 0);
  for (int64_t i = i0 + 1; i < i1; ++i) ++own[rowStart[i] - k0];  // (an empty last row: m)
  int32_t cur = int32_t(i0);
  for (int64_t k = 0; k < m; ++k) {
    cur += own[k];
    own[k] = cur;
  }
}

// Software prefetch of the partners' state (docs/performance.md#prefetch). A chunk's
// partners beyond its own particles lie where the Morton curve comes back to their region,
// often far ahead in the arrays; on a bed larger than the caches each such partner misses in
// every array the kernels read, and the misses of the law's AVX-512 gathers do not overlap
// (the loop waits on each). Prefetching them a little ahead lets the misses overlap. The
// distance test reads the partner's position and radius: prefetched kSelectPrefetch pairs
// ahead. The law reads its velocity, spin and inverse mass, and the contact's last history:
// prefetched one block of kLawBlock contacts ahead, the law running block by block.
// A prefetch changes no value, so results are the same bit for bit. On a bed that fits in
// the caches it only costs instructions: the plate drag of 8,500 particles ran 5% slower
// with it, so on 1 thread it runs from kPrefetchMinParticles (pair_forces.hpp) up. On 2
// threads a partner across the split is in the other core's cache, as far away as memory
// here: there the chunks with such partners prefetch at any size
// (docs/performance.md#prefetch-at-cut).
inline constexpr int64_t kSelectPrefetch = 32;
// On a bed larger than the caches (prefetchAll) a partner far along the curve comes from
// memory, a longer trip than 32 distance tests take: 64 ahead ran the bed of 1e6 1.02x
// faster on 1 thread and 1e5 1.01-1.04x, where the chunks at a 15,000 bed's 2-thread split
// ran 0.99x with it (docs/performance.md#prefetch).
inline constexpr int64_t kSelectPrefetchLarge = 64;
inline constexpr int64_t kLawBlock = 64;
// One prefetch. The empty asm keeps a loop of them scalar: GCC's vectoriser drops the
// prefetches of a loop it vectorises.
[[gnu::always_inline]] inline void prefetchLine(const void* address) {
  __builtin_prefetch(address);
  asm volatile("");
}

// Step 1 of a chunk, over its range [k0, k1) of the list (owners ownChunk[k - k0]; with
// kPrefetch, each partner's state prefetched `ahead` pairs before its test): the
// touching pairs' indices compacted into out[0..count) (the thread's scratch) with their
// owners beside them (owner[c]) and where their last history is (last[c]: the pair's posOf
// of the last evaluation, 0 if it did not touch), and before[k - k0] the count of touching
// pairs before k (k0 <= k <= k1: where a row's contacts start among the chunk's); every
// pair's slot is reset to 0 (not touching). Returns the count.
template <int kW, bool kPrefetch>
int64_t selectTouching(const ParticleState& p, const NeighborList& nl, PairForceBuffer& b,
                       int64_t k0, int64_t k1, int64_t ahead,
                       const int32_t* __restrict ownChunk,
                       int32_t* __restrict out, int32_t* __restrict owner,
                       int32_t* __restrict before, int32_t* __restrict last) {
  const int32_t* __restrict par = nl.partner.data();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict rad = p.radius.data();
  int32_t* __restrict pos = b.posOf.data();
  int64_t c = 0;
  for (int64_t k = k0; k < k1; ++k) {
    if constexpr (kPrefetch) {  // the partner `ahead` pairs ahead
      const int32_t j = par[std::min<int64_t>(k + ahead, k1 - 1)];
      prefetchLine(x + j);
      prefetchLine(y + j);
      prefetchLine(z + j);
      prefetchLine(rad + j);
    }
    const int32_t i = ownChunk[k - k0], j = par[k];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double rs = rad[i] + rad[j];
    int t = dx * dx + dy * dy + dz * dz < rs * rs;
    // t as an opaque 0/1, so the compiler keeps it a value: otherwise it branches on the
    // distance test, and touching or not is a coin toss at rest (a mispredict per pair)
    asm("" : "+r"(t));
    if constexpr (kW > 0) last[c] = pos[k];  // written always, kept only when touching
    pos[k] = 0;
    out[c] = int32_t(k);  // written always, kept only when touching: no branch
    owner[c] = i;
    before[k - k0] = int32_t(c);
    c += t;
  }
  before[k1 - k0] = int32_t(c);
  return c;
}

// Where the law reads the chunk's last history from: one array src, component q of contact c
// at src[q * cap + at[c]]. Usually the chunk's contacts that touched at the last evaluation
// were all evaluated by one thread, so their history is in one block, in nearly the order of
// the chunk's contacts: the law gathers from it directly, and a new contact reads the
// block's zero slot. Otherwise (the thread split moved) the history is copied into the
// chunk's scratch hin first. `at` comes in holding the contacts' posOf of the last
// evaluation and goes out holding the slots.
struct HistorySource {
  const double* src;
  int64_t cap;
};
HistorySource lastHistoryOf(const BlockView* lastHistory, int32_t* __restrict at, int64_t count,
                            int width, std::vector<double>& hin) {
  int32_t block = 0;
  bool single = true;
  for (int64_t c = 0; c < count; ++c) {
    const int32_t bl = at[c] >> kArenaShift;
    if (bl != 0) {
      if (block == 0) block = bl;
      single &= bl == block;
    }
  }
  if (single) {
    const BlockView v = lastHistory[block];  // block 0: the zero history, cap 0
    const int32_t zero = int32_t(std::max<int64_t>(v.cap - 1, 0));
    for (int64_t c = 0; c < count; ++c) at[c] = at[c] != 0 ? (at[c] & kSlotMask) : zero;
    return {static_cast<const double*>(v.base), v.cap};
  }
  const int64_t cap = count + 1;  // slot count stays zero
  hin.assign(std::size_t(width * cap), 0.0);
  for (int64_t c = 0; c < count; ++c) {
    const int32_t s = at[c];
    if (s != 0) {
      const BlockView v = lastHistory[s >> kArenaShift];
      const double* src = static_cast<const double*>(v.base) + (s & kSlotMask);
      for (int q = 0; q < width; ++q) hin[std::size_t(q * cap + c)] = src[q * v.cap];
    }
    at[c] = s != 0 ? int32_t(c) : int32_t(count);
  }
  return {hin.data(), cap};
}

// The particle arrays the contact law reads, as plain pointers.
struct PairInputs {
  const double *__restrict x, *__restrict y, *__restrict z;
  const double *__restrict vx, *__restrict vy, *__restrict vz;
  const double *__restrict wx, *__restrict wy, *__restrict wz;
  const double *__restrict rad, *__restrict im;
  explicit PairInputs(const ParticleState& p)
      : x(p.x.data()), y(p.y.data()), z(p.z.data()), vx(p.vx.data()), vy(p.vy.data()),
        vz(p.vz.data()), wx(p.wx.data()), wy(p.wy.data()), wz(p.wz.data()),
        rad(p.radius.data()), im(p.invMass.data()) {}
};

// The geometry of touching pair (i, j), n from j to i.
template <bool kRotation>
[[gnu::always_inline]] inline ContactGeometry pairGeometry(const PairInputs& p, int32_t i,
                                                           int32_t j) {
  const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  const double ri = p.rad[i], rj = p.rad[j];
  const double rs = ri + rj;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double inv = 1.0 / d;
  ContactGeometry g;
  g.nx = dx * inv;
  g.ny = dy * inv;
  g.nz = dz * inv;
  g.overlap = rs - d;
  // relative velocity of the contact points: v_i - v_j - (r_i w_i + r_j w_j) x n
  double ux = p.vx[i] - p.vx[j], uy = p.vy[i] - p.vy[j], uz = p.vz[i] - p.vz[j];
  if constexpr (kRotation) {
    const double sx = ri * p.wx[i] + rj * p.wx[j];
    const double sy = ri * p.wy[i] + rj * p.wy[j];
    const double sz = ri * p.wz[i] + rj * p.wz[j];
    ux -= sy * g.nz - sz * g.ny;
    uy -= sz * g.nx - sx * g.nz;
    uz -= sx * g.ny - sy * g.nx;
    g.dwx = p.wx[i] - p.wx[j];
    g.dwy = p.wy[i] - p.wy[j];
    g.dwz = p.wz[i] - p.wz[j];
  } else {
    g.dwx = g.dwy = g.dwz = 0.0;
  }
  g.vx = ux;
  g.vy = uy;
  g.vz = uz;
  // reduced mass m_i m_j / (m_i + m_j) for the damping, Eqs. (9)-(10)
  g.sqrtMass = 1.0 / std::sqrt(p.im[i] + p.im[j]);
  g.rollRadius = ri * rj / rs;
  return g;
}

// Step 2 of a chunk: the contact law for touching pairs touching[0..count), results into the
// thread's arena at slots slot0, slot0 + 1, ... (addressed as tag | slot): the force and the
// partner's torque direction; with rolling the owner's torque direction, which only the
// owner's own-row sum reads, goes to the chunk's scratch ownTorque (3 x count). The history
// is read from last (lastHistoryOf) and goes to the same slots of the thread's history
// block. The loop has no branch (contact_law.hpp) and vectorises: particle data and the last
// history are gathered by index (the history loaded as a run where its slots follow each
// other: `runs`), results and history stored contiguously. Not inlined, so
// that a profile shows the law apart from the sums, and so that GCC's choice to vectorise it
// does not hang on what surrounds it (one version of the sums beside it made GCC 12 leave the
// full model scalar).
template <bool kFriction, bool kRolling, bool kRotation, bool kUniform, class R>
[[gnu::noinline]] void contactsOf(const ParticleState& ps, const NeighborList& nl,
                                  PairForceBuffer& b, HistorySource last,
                                  const int32_t* __restrict lastAt, HistoryBlock& hnext,
                                  const PairTableView& table, double dt,
                                  const int32_t* __restrict touching,
                                  const int32_t* __restrict owner, int64_t count,
                                  PairResultArena& arena, int32_t tag,
                                  R* __restrict ownTorque, bool prefetchAhead,
                                  bool runs, int64_t& runBlocks, int64_t& gatherBlocks) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  const int64_t slot0 = arena.used, cap = arena.cap;
  R* __restrict out = arena.data.get<R>().data() + slot0;
  double* __restrict hout = kW > 0 ? hnext.data.data() + slot0 : nullptr;  // (none: kW 0)
  const int64_t hcap = hnext.cap;
  const double* __restrict hin = last.src;
  const int64_t lcap = last.cap;
  const int32_t* __restrict par = nl.partner.data();
  const int32_t* __restrict mat = ps.material.data();
  const PairInputs p(ps);
  int32_t* __restrict pos = b.posOf.data();
  // one material for every particle (the usual bed): its row, read once
  const PairParams uni = table.rows[(kUniform ? nl.material : 0) * (table.nMaterials + 1)];
  // the state the law reads of contact c's partner, and c's last history (kLawBlock)
  const auto prefetch = [&](int64_t c) {
    const int32_t j = par[touching[c]];
    prefetchLine(p.vx + j);
    prefetchLine(p.vy + j);
    prefetchLine(p.vz + j);
    prefetchLine(p.im + j);
    if constexpr (kRotation) {
      prefetchLine(p.wx + j);
      prefetchLine(p.wy + j);
      prefetchLine(p.wz + j);
    }
    for (int q = 0; q < kW; ++q) prefetchLine(hin + q * lcap + lastAt[c]);
  };
  // the law for contacts [c0, c1): one branch-free loop that vectorises. The last history is
  // gathered through lastAt, or, where the block's contacts read consecutive slots (kRun: at
  // rest 93-95% of the blocks, since a contact keeps its place in the order from step to step),
  // loaded from them as a run: vector loads instead of gathers, the same values.
  const auto law = [&]<bool kRun>(int64_t c0, int64_t c1) {
    const int64_t shift = kRun ? lastAt[c0] - c0 : 0;  // contact c's slot, in a run
#pragma GCC ivdep
    for (int64_t c = c0; c < c1; ++c) {
      const int32_t k = touching[c];
      const int32_t i = owner[c], j = par[k];
      const ContactGeometry g = pairGeometry<kRotation>(p, i, j);
      const PairParams& pp = kUniform ? uni : table.rows[mat[i] * table.nMaterials + mat[j]];
      double h[kW > 0 ? kW : 1];
      for (int q = 0; q < kW; ++q)
        h[q] = hin[q * lcap + (kRun ? shift + c : int64_t(lastAt[c]))];
      const ContactForce f =
          contactLaw<kFriction, kRolling>(pp, dt, g, h, kRolling ? h + (kFriction ? 3 : 0) : h);
      for (int q = 0; q < kW; ++q) hout[q * hcap + c] = h[q];
      pos[k] = tag | int32_t(slot0 + c);
      out[c] = R(f.fx);
      out[cap + c] = R(f.fy);
      out[2 * cap + c] = R(f.fz);
      // (rolling implies rotation, Model::validate)
      if constexpr (kRolling) {
        out[3 * cap + c] = R(f.utx - f.urx);  // the partner's
        out[4 * cap + c] = R(f.uty - f.ury);
        out[5 * cap + c] = R(f.utz - f.urz);
        ownTorque[c] = R(f.utx + f.urx);  // the owner's, summed at once (scratch)
        ownTorque[count + c] = R(f.uty + f.ury);
        ownTorque[2 * count + c] = R(f.utz + f.urz);
      } else if constexpr (kRotation) {
        out[3 * cap + c] = R(f.utx);  // both sides'
        out[4 * cap + c] = R(f.uty);
        out[5 * cap + c] = R(f.utz);
      }
    }
  };
  // blocks of kLawBlock contacts, each prefetching the next one's state (on a bed larger
  // than the caches, or split between threads) and each read as a run or gathered
  if (prefetchAhead)
    for (int64_t c = 0; c < std::min(count, kLawBlock); ++c) prefetch(c);
  for (int64_t c0 = 0; c0 < count; c0 += kLawBlock) {
    const int64_t c1 = std::min(count, c0 + kLawBlock);
    if (prefetchAhead)
      for (int64_t c = c1; c < std::min(count, c1 + kLawBlock); ++c) prefetch(c);
    if constexpr (kW > 0) {
      bool run = runs;  // the block's contacts read consecutive slots
      for (int64_t c = c0 + 1; c < c1; ++c) run &= lastAt[c] == lastAt[c - 1] + 1;
      ++(run ? runBlocks : gatherBlocks);
      if (run) {
        law.template operator()<true>(c0, c1);
        continue;
      }
    }
    law.template operator()<false>(c0, c1);
  }
}

// Particle i's own row, its contacts c in [first, last) of the chunk just evaluated (arena
// slots slot0 + c), summed in row order (ascending partner id) into its force and, unscaled,
// its torque: the first part of its sum (see gatherInPairs).
template <bool kRotation, bool kRolling, class R>
[[gnu::always_inline]] inline void sumOwnRow(ParticleState& p, int64_t i, const R* r,
                                             int64_t cap, const R* ownTorque,
                                             int64_t count, int32_t first, int32_t last) {
  double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
  for (int32_t c = first; c < last; ++c) {
    fx += r[c];
    fy += r[cap + c];
    fz += r[2 * cap + c];
    if constexpr (kRolling) {
      tx += ownTorque[c];
      ty += ownTorque[count + c];
      tz += ownTorque[2 * count + c];
    } else if constexpr (kRotation) {
      tx += r[3 * cap + c];
      ty += r[4 * cap + c];
      tz += r[5 * cap + c];
    }
  }
  p.fx[i] = fx;
  p.fy[i] = fy;
  p.fz[i] = fz;
  if constexpr (kRotation) {
    p.tx[i] = tx;
    p.ty[i] = ty;
    p.tz[i] = tz;
  }
}

// The rest of particle i's sum, in its fixed order: after its own row (sumOwnRow, ascending
// partner id), -F of its in-pairs (ascending owner id), each read through posOf; an in-pair
// out of contact reads the zero result and subtracts an exact zero. Then the torque gets its
// lever arm: T_owner = r (ut + ur), T_partner = r (ut - ur), Eq. (6).
// kSkipZero skips the in-pairs out of contact instead, with a branch: the same bits, as
// x - (+0) == x for every x, and x + (+0) == x for every x but -0, which a sum that starts at
// +0 never is (exact cancellation rounds to +0). Where most pairs are out of contact (a bed
// settling or flying) the branch is predicted and saves each of them a dependent load; in a
// dense bed it only costs (PairForceBuffer::sparseBelow).
template <class R>
struct GatherView {
  const int32_t *__restrict pos, *__restrict inStart, *__restrict inPair;
  const BlockView* arenas;  // R results
  double *__restrict fxo, *__restrict fyo, *__restrict fzo;
  double *__restrict txo, *__restrict tyo, *__restrict tzo;
  const double* __restrict rad;
  GatherView(ParticleState& p, const NeighborList& nl, const PairForceBuffer& b,
             const BlockView* views)
      : pos(b.posOf.data()), inStart(nl.inStart.data()), inPair(nl.inPair.data()),
        arenas(views), fxo(p.fx.data()), fyo(p.fy.data()), fzo(p.fz.data()),
        txo(p.tx.data()), tyo(p.ty.data()), tzo(p.tz.data()), rad(p.radius.data()) {}
};

template <bool kRotation, bool kSkipZero = false, class R>
[[gnu::always_inline]] inline void gatherInPairs(const GatherView<R>& v, int64_t i) {
  double fx = v.fxo[i], fy = v.fyo[i], fz = v.fzo[i];
  double tx = 0, ty = 0, tz = 0;
  if constexpr (kRotation) {
    tx = v.txo[i];
    ty = v.tyo[i];
    tz = v.tzo[i];
  }
  for (int32_t q = v.inStart[i]; q < v.inStart[i + 1]; ++q) {
    const int32_t s = v.pos[v.inPair[q]];
    if constexpr (kSkipZero)
      if (s == 0) continue;  // out of contact: the zero result
    const BlockView a = v.arenas[s >> kArenaShift];
    const R* __restrict r = static_cast<const R*>(a.base) + (s & kSlotMask);
    const int64_t c = a.cap;
    fx -= r[0];
    fy -= r[c];
    fz -= r[2 * c];
    if constexpr (kRotation) {
      tx += r[3 * c];
      ty += r[4 * c];
      tz += r[5 * c];
    }
  }
  v.fxo[i] = fx;
  v.fyo[i] = fy;
  v.fzo[i] = fz;
  if constexpr (kRotation) {
    const double rr = v.rad[i];
    v.txo[i] = rr * tx;
    v.tyo[i] = rr * ty;
    v.tzo[i] = rr * tz;
  }
}

// The sums after the barrier, of list[q0 .. q1): particles with pairs on two threads' chunks,
// whose partial sums, posOf entries and results the other thread wrote. Each such line comes
// from the other core's cache, as slow as memory here, and a sum's loads depend on each other
// (posOf, then the result it points to), so one by one they stall at every in-pair.
// Prefetched two stages ahead (the posOf entries and partial sums, then the results they
// point to), the misses of several particles overlap (docs/performance.md#deferred-sums). The
// sums themselves are gatherInPairs', in its order: the results are the same bit for bit.
template <bool kRotation, class R>
void gatherDeferred(const GatherView<R>& v, const int32_t* __restrict list, int64_t q0, int64_t q1,
                    int comps) {
  constexpr int64_t kAhead = 8;
  const auto prefetchEntries = [&](int64_t q) {
    const int32_t i = list[q];
    for (int32_t r = v.inStart[i]; r < v.inStart[i + 1]; ++r) prefetchLine(v.pos + v.inPair[r]);
    for (double* a : {v.fxo, v.fyo, v.fzo}) prefetchLine(a + i);
    if constexpr (kRotation)
      for (double* a : {v.txo, v.tyo, v.tzo}) prefetchLine(a + i);
  };
  const auto prefetchResults = [&](int64_t q) {
    const int32_t i = list[q];
    for (int32_t e = v.inStart[i]; e < v.inStart[i + 1]; ++e) {
      const int32_t s = v.pos[v.inPair[e]];
      if (s == 0) continue;  // the zero result
      const BlockView a = v.arenas[s >> kArenaShift];
      const R* r = static_cast<const R*>(a.base) + (s & kSlotMask);
      for (int comp = 0; comp < comps; ++comp) prefetchLine(r + comp * a.cap);
    }
  };
  for (int64_t q = q0; q < std::min(q1, q0 + 2 * kAhead); ++q) prefetchEntries(q);
  for (int64_t q = q0; q < std::min(q1, q0 + kAhead); ++q) prefetchResults(q);
  for (int64_t q = q0; q < q1; ++q) {
    if (q + 2 * kAhead < q1) prefetchEntries(q + 2 * kAhead);
    if (q + kAhead < q1) prefetchResults(q + kAhead);
    gatherInPairs<kRotation>(v, list[q]);
  }
}

// The parts of one compiled kernel (pair_forces.hpp's order).
template <bool kFriction, bool kRolling, bool kRotation, bool kSparse, class R>
struct Kernel {
  static constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  static constexpr int kComps = resultComponents(kRotation, kRolling);
  // the zero result of pairs out of contact, in memory no thread ever moves (a thread's
  // planned sums read it while another thread may be growing its own arena)
  static constexpr R kZeroResult[1] = {};

  // Thread t's chunks; its arena sized for its share of the contacts expected (the last
  // evaluation's, or the carried history's), so that a step rarely grows its blocks while
  // holding the old ones; the scratch for its largest chunk, allocated once.
  static void beginThread(PairEvaluation& e, int t, int nt) {
    PairForceBuffer& b = *e.buffer;
    const NeighborList& nl = *e.list;
    if (t == 0) e.team = nt;
    PairThreadPass& tp = e.pass[t];
    tp = PairThreadPass{};
    tp.threads = nt;
    tp.planned = nt == b.plan.planThreads;  // the same for every thread of the team
    std::tie(tp.firstChunk, tp.endChunk) = b.plan.chunksOf(t, nt);
    PairResultArena& arena = b.arenas[std::size_t(t)];
    arena.used = 0;
    const int32_t* rowStart = nl.rowStart.data();
    const int32_t* chunkStart = b.plan.chunkStart.data();
    const int64_t np = int64_t(nl.pairs());
    const int64_t expected = b.evaluated ? int64_t(b.contacts) : e.carried;
    const int64_t pairsHere =
        rowStart[chunkStart[tp.endChunk]] - rowStart[chunkStart[tp.firstChunk]];
    ensureSlots<R>(arena, e.history->next[std::size_t(t)], kW, 1, kComps,
                   np > 0 ? expected * pairsHere / np : 1);
    e.results[t + 1] = {arena.data.template get<R>().data(), arena.cap};
    int64_t mostPairs = 0;
    for (int64_t c = tp.firstChunk; c < tp.endChunk; ++c)
      mostPairs =
          std::max<int64_t>(mostPairs, rowStart[chunkStart[c + 1]] - rowStart[chunkStart[c]]);
    growExactly(b.touching[std::size_t(t)], std::size_t(5 * mostPairs + 2));
  }

  // Chunk c of thread t: its touching pairs, the law, its particles' own rows, and the sums
  // the plan completes after it.
  static void chunk(PairEvaluation& e, int t, int64_t c) {
    ParticleState& p = *e.particles;
    const NeighborList& nl = *e.list;
    PairForceBuffer& b = *e.buffer;
    const PairPlan& plan = b.plan;
    PairThreadPass& tp = e.pass[t];
    std::vector<int32_t>& scratch = b.touching[std::size_t(t)];
    std::vector<R>& ownTorque = b.ownTorque[std::size_t(t)].template get<R>();
    PairResultArena& arena = b.arenas[std::size_t(t)];
    HistoryBlock& hnext = e.history->next[std::size_t(t)];
    const int32_t tag = int32_t(t + 1) << kArenaShift;
    const int64_t n = int64_t(p.size());
    const int32_t* rowStart = nl.rowStart.data();
    const int64_t i0 = plan.chunkStart[std::size_t(c)], i1 = plan.chunkStart[std::size_t(c) + 1];
    const int64_t k0 = rowStart[i0], k1 = rowStart[i1];
    // the chunk's touching pairs, their owners, where their last history is, where each
    // row's contacts start, and every pair's owner
    const int64_t m = k1 - k0;
    int32_t* owner = scratch.data() + m;
    int32_t* lastAt = owner + m;
    int32_t* before = lastAt + m;
    int32_t* ownChunk = before + (m + 1);
    ownersOfChunk(rowStart, i0, i1, ownChunk);
    // the far results this chunk's planned sums will read, prefetched so that their misses
    // overlap with each other and with the chunk's law instead of stalling the sums one by
    // one; and the posOf entries of the next chunk's, which give their addresses (final:
    // their chunks are done)
    if (tp.planned && !plan.farStart.empty()) {
      const int32_t* far = plan.farPair.data();
      const int32_t* pos = b.posOf.data();
      for (int32_t q = plan.farStart[c]; q < plan.farStart[c + 1]; ++q) {
        const int32_t s = pos[far[q]];
        const BlockView av = e.results[s >> kArenaShift];
        const R* r = static_cast<const R*>(av.base) + (s & kSlotMask);
        for (int comp = 0; comp < kComps; ++comp) prefetchLine(r + comp * av.cap);
      }
      if (c + 1 < tp.endChunk)
        for (int32_t q = plan.farStart[c + 1]; q < plan.farStart[c + 2]; ++q)
          prefetchLine(pos + far[q]);
    }
    // the partners' state prefetched on a bed larger than the caches, every chunk; on a
    // smaller bed split between threads, the chunks with a partner across the split, last
    // written by the other core, a trip as slow as a load from memory on these machines. A
    // chunk whose partners are all in its own thread's run finds them in its core's cache,
    // as on one thread, and the prefetch only costs it instructions: in the 2-thread plate
    // drag such chunks ran 35.0 ns a contact with it and 32.8 without, against 32.4 on 1
    // thread, while the chunks at the split ran 35.6 with it and 36.7 without
    // (docs/performance.md#prefetch-at-cut). (A team smaller than the plan's splits the
    // chunks evenly: all of them may cross.)
    const bool prefetchAll = n >= kPrefetchMinParticles;
    const int64_t ahead = prefetchAll ? kSelectPrefetchLarge : kSelectPrefetch;
    const bool prefetch =
        prefetchAll ||
        (tp.threads > 1 && (!tp.planned || plan.chunkCrosses.empty() || plan.chunkCrosses[c]));
    const int64_t count =
        prefetch ? selectTouching<kW, true>(p, nl, b, k0, k1, ahead, ownChunk, scratch.data(),
                                            owner, before, lastAt)
                 : selectTouching<kW, false>(p, nl, b, k0, k1, ahead, ownChunk, scratch.data(),
                                             owner, before, lastAt);
    const HistorySource last =
        kW > 0 ? lastHistoryOf(e.lastHistory, lastAt, count, kW, b.historyIn[std::size_t(t)])
               : HistorySource{};
    if (arena.used + count > kSlotMask) {  // 2^26 contacts in one thread's share
      std::fprintf(stderr, "dem: more than %d contacts in one thread's share of the pair "
                   "forces; run with more threads\n", int(kSlotMask));
      std::abort();
    }
    if (arena.used + count > arena.cap) {
      const int64_t need = arena.used + count;
      ensureSlots<R>(arena, hnext, kW, need, kComps,
                     need * (tp.endChunk - tp.firstChunk) / (c - tp.firstChunk + 1));
      e.results[t + 1] = {arena.data.template get<R>().data(), arena.cap};
    }
    if (kRolling && ownTorque.size() < std::size_t(3 * count))
      growExactly(ownTorque, std::size_t(3 * count + 3 * count / 8 + 64));
    const int32_t* mine = scratch.data();
    const bool uniform = nl.material >= 0 && nl.material < e.table.nMaterials;
    if (uniform)
      contactsOf<kFriction, kRolling, kRotation, true, R>(
          p, nl, b, last, lastAt, hnext, e.table, e.dt, mine, owner, count, arena, tag,
          ownTorque.data(), prefetch, b.historyRuns, tp.runBlocks, tp.gatherBlocks);
    else
      contactsOf<kFriction, kRolling, kRotation, false, R>(
          p, nl, b, last, lastAt, hnext, e.table, e.dt, mine, owner, count, arena, tag,
          ownTorque.data(), prefetch, b.historyRuns, tp.runBlocks, tp.gatherBlocks);
    // each particle's own row: its contacts are consecutive, from the first of its row
    const R* r = arena.data.template get<R>().data() + arena.used;
    for (int64_t i = i0; i < i1; ++i)
      sumOwnRow<kRotation, kRolling, R>(p, i, r, arena.cap, ownTorque.data(), count,
                                        before[rowStart[i] - k0], before[rowStart[i + 1] - k0]);
    arena.used += count;
    tp.contacts += count;
    if (tp.planned) {
      const GatherView<R> view(p, nl, b, e.results);
      for (int32_t q = plan.planStart[c]; q < plan.planStart[c + 1]; ++q)
        gatherInPairs<kRotation, kSparse>(view, plan.planOrder[q]);
    }
  }

  // After the barrier. With the plan, each thread the deferred particles of its own chunks
  // (planDeferred is in ascending slot order), so that their forces are written by the
  // thread that integrates them (ThreadSplit): split any other way, their force lines went
  // to the other core and back at the kick (docs/performance.md#thread-split). Without it
  // (a team the plan is not for), every particle's in-pairs, split evenly.
  static void deferredSums(PairEvaluation& e, int t, int /*nt*/) {
    ParticleState& p = *e.particles;
    PairForceBuffer& b = *e.buffer;
    const GatherView<R> view(p, *e.list, b, e.results);
    if (e.pass[t].planned) {
      const PairPlan& plan = b.plan;
      const int32_t* d = plan.planDeferred.data();
      const int64_t nd = int64_t(plan.planDeferred.size());
      const int32_t* d0 = std::lower_bound(d, d + nd, plan.chunkStart[plan.threadChunk[t]]);
      const int32_t* d1 = std::lower_bound(d, d + nd, plan.chunkStart[plan.threadChunk[t + 1]]);
      gatherDeferred<kRotation>(view, d, d0 - d, d1 - d, kComps);
      return;
    }
    const int64_t n = int64_t(p.size());
#pragma omp for schedule(static)
    for (int64_t i = 0; i < n; ++i) gatherInPairs<kRotation, kSparse>(view, i);
    // (the loop's end is a barrier: every particle is complete)
  }
};

}  // namespace

struct PairVariant {
  void (*beginThread)(PairEvaluation&, int t, int nt);
  void (*chunk)(PairEvaluation&, int t, int64_t c);
  void (*deferredSums)(PairEvaluation&, int t, int nt);
  const void* zeroResult;
};

namespace {

template <bool F, bool R, bool W, bool S, class Res>
constexpr PairVariant kVariant = {&Kernel<F, R, W, S, Res>::beginThread,
                                  &Kernel<F, R, W, S, Res>::chunk,
                                  &Kernel<F, R, W, S, Res>::deferredSums,
                                  Kernel<F, R, W, S, Res>::kZeroResult};

// The checked-in table of compiled kernels, indexed by (result precision, friction, rolling,
// rotation) (LAMMPS's sub-model registry, resolved at build time), each with its sparse and
// its dense sums. (A branch on the choice inside the dense kernel's loop, even one never
// taken, cost a bed at rest 3-4%: docs/performance.md#sparse-gather.)
template <class Res, bool F, bool R, bool W>
constexpr PairKernelChoice entry() {
  return {&kVariant<F, R, W, false, Res>, &kVariant<F, R, W, true, Res>, (F ? 3 : 0) + (R ? 3 : 0)};
}
template <class Res>
constexpr PairKernelChoice kTable[2][2][2] = {
    {{entry<Res, false, false, false>(), entry<Res, false, false, true>()},
     {entry<Res, false, true, false>(), entry<Res, false, true, true>()}},
    {{entry<Res, true, false, false>(), entry<Res, true, false, true>()},
     {entry<Res, true, true, false>(), entry<Res, true, true, true>()}},
};

// Where each thread's last history is (refreshed after each evaluation: the blocks swap).
void viewLastHistory(PairEvaluation& e) {
  static const double kZeroHistory[1] = {};
  e.lastHistory[0] = {kZeroHistory, 0};
  const PairHistory& hist = *e.history;
  for (std::size_t t = 0; t < hist.last.size() && t < std::size_t(kMaxPairThreads); ++t)
    e.lastHistory[t + 1] = {hist.last[t].data.data(), hist.last[t].cap};
}

// The sparse sums where the list's last evaluation touched few of its pairs (a bed settling
// or flying), else the dense ones. Either gives the same bits.
bool sparseNow(const PairForceBuffer& b, const NeighborList& nl) {
  return b.evaluated && double(b.contacts) < b.sparseBelow * double(nl.pairs());
}

}  // namespace

PairKernelChoice selectPairKernel(const EffectSet& e, PairResultPrecision precision) {
  return precision == PairResultPrecision::Double
             ? kTable<double>[e.friction][e.rolling][e.rotation]
             : kTable<float>[e.friction][e.rolling][e.rotation];
}

void beginPairForces(PairEvaluation& e, const PairKernelChoice& kernel) {
  const NeighborList& nl = *e.list;
  PairForceBuffer& b = *e.buffer;
  PairHistory& hist = *e.history;
  const int64_t n = int64_t(e.particles->size());
  const int64_t np = int64_t(nl.pairs());
  if (b.posOf.size() != std::size_t(np)) resizePairBuffer(b, std::size_t(np));
  const int64_t full = (n + kPairChunk - 1) / kPairChunk;  // chunks of kPairChunk
  const bool parallel = np > kParallelMin && full > 1;
  e.threads =
      parallel ? std::max(1, std::min({omp_get_max_threads(), int(full), kMaxPairThreads})) : 1;
  // posOf holds the last evaluation's contacts once the list has been evaluated once; right
  // after a rebuild it marks the pairs whose history was carried, which touched at the last
  // evaluation (none without history). Either way the plan weighs them as contacts at once:
  // a plan by pairs alone is made again after the first evaluation, and each plan is a
  // serial pass over the list (0.2 ms of the plate drag's 0.45 ms step on 2 threads).
  e.carried = 0;
  if (!b.evaluated)
    for (const int32_t s : b.posOf) e.carried += s != 0;
  const bool contactsKnown = b.evaluated || e.carried > 0;
  PairPlan& plan = b.plan;
  if (plan.planThreads != e.threads || (!plan.planByContacts && contactsKnown) ||
      plan.paceReplan)
    buildPairPlan(nl, b.posOf, plan, e.threads, contactsKnown);
  const std::size_t threads = std::size_t(e.threads);
  if (b.touching.size() < threads) b.touching.resize(threads);
  if (b.ownTorque.size() < threads) b.ownTorque.resize(threads);
  if (b.historyIn.size() < threads) b.historyIn.resize(threads);
  // this step's history blocks, one per thread; the last step's (posOf's) are only read
  if (hist.next.size() < threads) hist.next.resize(threads);
  if (hist.last.size() < threads) hist.last.resize(threads);
  viewLastHistory(e);
  // each thread's contacts go to its own arena; no count is shared between threads, and an
  // arena grows only in its own thread
  b.arenas.resize(threads);
  e.sparse = sparseNow(b, nl);
  e.variant = e.sparse ? kernel.sparse : kernel.dense;
  e.results[0] = {e.variant->zeroResult, 0};
  e.team = 1;
}

void beginPairThread(PairEvaluation& e, int t, int nt) { e.variant->beginThread(e, t, nt); }
void pairChunk(PairEvaluation& e, int t, int64_t c) { e.variant->chunk(e, t, c); }
void pairDeferredSums(PairEvaluation& e, int t, int nt) { e.variant->deferredSums(e, t, nt); }

void finishPairForces(PairEvaluation& e) {
  PairForceBuffer& b = *e.buffer;
  PairHistory& hist = *e.history;
  // posOf now addresses this step's history: it becomes the last
  for (int t = 0; t < e.team; ++t) std::swap(hist.last[std::size_t(t)], hist.next[std::size_t(t)]);
  // a copy of the last history is needed only in a step after the thread split moved (a
  // rebuild's new plan, another thread count): freed, not held between steps (it is as
  // large as a chunk's contacts' history, 19 B per particle of a 10,000-particle bed at 2
  // threads)
  for (std::vector<double>& v : b.historyIn) std::vector<double>().swap(v);
  int64_t contacts = 0;
  for (int t = 0; t < e.team; ++t) {
    contacts += e.pass[t].contacts;
    b.historyRunBlocks += e.pass[t].runBlocks;
    b.historyGatherBlocks += e.pass[t].gatherBlocks;
  }
  b.contacts = std::size_t(contacts);
  b.evaluated = true;
  if (e.sparse) ++b.sparseEvaluations;
  if (e.team > 1 && e.team == b.plan.planThreads) {
    for (int t = 0; t < e.team; ++t) b.plan.threadSeconds[std::size_t(t)] = e.pass[t].seconds;
    updateThreadPaces(b.plan);
  }
  viewLastHistory(e);
}

bool pairVariantServesNext(const PairEvaluation& e) {
  return !e.buffer->plan.paceReplan && sparseNow(*e.buffer, *e.list) == e.sparse;
}

}  // namespace dem
