#include "core/parallel.hpp"
#include "contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "contact/contact_law.hpp"

namespace dem {

namespace {

// Grows a per-contact array to hold n values, with slack so that a slowly growing contact
// count reallocates a few times in a run, not every step.
template <class T>
void ensureSize(std::vector<T>& v, std::size_t n) {
  if (v.size() >= n) return;
  const std::size_t target = std::max(n + n / 8, v.size() + v.size() / 4);
  v.reserve(target);  // exactly: resize alone would double the capacity
  v.resize(target);
}

// Pass 1a, over one thread's share [k0, k1) of the list: the touching pairs' indices,
// compacted into touching[k0..k0+count); every pair's slot is reset to 0 (not touching), and
// a pair found open that touched at the last evaluation drops its history (the contact has
// opened). Returns the count.
template <int kW>
int64_t selectTouching(const ParticleState& p, const NeighborList& nl, PairForceBuffer& b,
                       double* __restrict hist, int64_t k0, int64_t k1) {
  const int32_t* __restrict own = nl.owner.data();
  const int32_t* __restrict par = nl.partner.data();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict rad = p.radius.data();
  int32_t* __restrict pos = b.posOf.data();
  int32_t* __restrict out = b.touching.data() + k0;
  int64_t c = 0;
  for (int64_t k = k0; k < k1; ++k) {
    const int32_t i = own[k], j = par[k];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double rs = rad[i] + rad[j];
    int t = dx * dx + dy * dy + dz * dz < rs * rs;
    // t as an opaque 0/1, so the compiler keeps it a value: otherwise it branches on the
    // distance test, and touching or not is a coin toss at rest (a mispredict per pair)
    asm("" : "+r"(t));
    if constexpr (kW > 0) {
      if (__builtin_expect(int(pos[k] != 0) > t, 0))  // rare: a contact has just opened
        for (int q = 0; q < kW; ++q) hist[k * kW + q] = 0.0;
    }
    pos[k] = 0;
    out[c] = int32_t(k);  // written always, kept only when touching: no branch
    c += t;
  }
  return c;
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

// Pass 1b: the contact law for touching pairs touching[0..count), results into buffer slots
// slot0, slot0 + 1, ... The loop has no branch (contact_law.hpp) and vectorises: particle
// data are gathered by index, results stored contiguously, history gathered and scattered.
template <bool kFriction, bool kRolling, bool kRotation, bool kUniform>
void contactsOf(const ParticleState& ps, const NeighborList& nl, PairForceBuffer& b,
                double* __restrict hist, const PairTableView& table, double dt,
                const int32_t* __restrict touching, int64_t count, int64_t slot0) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  const int32_t* __restrict own = nl.owner.data();
  const int32_t* __restrict par = nl.partner.data();
  const int32_t* __restrict mat = ps.material.data();
  const PairInputs p(ps);
  int32_t* __restrict pos = b.posOf.data();
  // (rolling implies rotation, Model::validate; the torque arrays follow either)
  double* __restrict fx = b.fx.data() + slot0;
  double* __restrict fy = b.fy.data() + slot0;
  double* __restrict fz = b.fz.data() + slot0;
  double* __restrict tox = kRotation || kRolling ? b.tox.data() + slot0 : nullptr;
  double* __restrict toy = kRotation || kRolling ? b.toy.data() + slot0 : nullptr;
  double* __restrict toz = kRotation || kRolling ? b.toz.data() + slot0 : nullptr;
  double* __restrict tpx = kRolling ? b.tpx.data() + slot0 : nullptr;
  double* __restrict tpy = kRolling ? b.tpy.data() + slot0 : nullptr;
  double* __restrict tpz = kRolling ? b.tpz.data() + slot0 : nullptr;
  // one material for every particle (the usual bed): its row, read once
  const PairParams uni = table.rows[(kUniform ? nl.material : 0) * (table.nMaterials + 1)];
#pragma GCC ivdep
  for (int64_t c = 0; c < count; ++c) {
    const int32_t k = touching[c];
    const int32_t i = own[k], j = par[k];
    const ContactGeometry g = pairGeometry<kRotation>(p, i, j);
    const PairParams& pp = kUniform ? uni : table.rows[mat[i] * table.nMaterials + mat[j]];
    // the history in registers: indexed loads and stores the vectoriser turns into
    // gathers and scatters (it does not through a pointer into the array)
    const int64_t hk = int64_t(k) * kW;
    double h[kW > 0 ? kW : 1];
    for (int q = 0; q < kW; ++q) h[q] = hist[hk + q];
    const ContactForce f =
        contactLaw<kFriction, kRolling>(pp, dt, g, h, kRolling ? h + (kFriction ? 3 : 0) : h);
    for (int q = 0; q < kW; ++q) hist[hk + q] = h[q];
    pos[k] = int32_t(slot0 + c);
    fx[c] = f.fx;
    fy[c] = f.fy;
    fz[c] = f.fz;
    if constexpr (kRolling) {
      tox[c] = f.utx + f.urx;
      toy[c] = f.uty + f.ury;
      toz[c] = f.utz + f.urz;
      tpx[c] = f.utx - f.urx;
      tpy[c] = f.uty - f.ury;
      tpz[c] = f.utz - f.urz;
    } else if constexpr (kRotation) {
      tox[c] = f.utx;
      toy[c] = f.uty;
      toz[c] = f.utz;
    }
  }
}

// Pass 1. Each thread selects the touching pairs of its share of the list, then (after all
// shares are counted and the buffer is sized) evaluates them into its block of slots.
template <bool kFriction, bool kRolling, bool kRotation>
void computePairs(PairKernelArgs& a) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  const ParticleState& p = *a.particles;
  const NeighborList& nl = *a.list;
  PairForceBuffer& b = *a.buffer;
  double* hist = a.history->data.data();
  const int64_t np = int64_t(nl.pairs());
  if (b.posOf.size() != std::size_t(np)) resizePairBuffer(b, std::size_t(np));
  const bool uniform = nl.material >= 0 && nl.material < a.table.nMaterials;
  const int maxThreads = np > kParallelMin ? omp_get_max_threads() : 1;
  int64_t counts[256 + 1];  // thread t's first slot is 1 + counts[0] + ... + counts[t-1]
  const int threadsCap = std::min(maxThreads, 256);
#pragma omp parallel num_threads(threadsCap) if (np > kParallelMin)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int64_t k0 = np * t / nt, k1 = np * (t + 1) / nt;
    const int64_t count = selectTouching<kW>(p, nl, b, hist, k0, k1);
    counts[t] = count;
#pragma omp barrier
#pragma omp single
    {
      int64_t total = 0;
      for (int q = 0; q < nt; ++q) {
        const int64_t c = counts[q];
        counts[q] = total;
        total += c;
      }
      b.contacts = std::size_t(total);
      const std::size_t slots = std::size_t(total) + 1;  // slot 0: the zero result
      for (auto* v : {&b.fx, &b.fy, &b.fz}) ensureSize(*v, slots);
      if constexpr (kRotation || kRolling)
        for (auto* v : {&b.tox, &b.toy, &b.toz}) ensureSize(*v, slots);
      if constexpr (kRolling)
        for (auto* v : {&b.tpx, &b.tpy, &b.tpz}) ensureSize(*v, slots);
      for (auto* v : {&b.fx, &b.fy, &b.fz, &b.tox, &b.toy, &b.toz, &b.tpx, &b.tpy, &b.tpz})
        if (!v->empty()) (*v)[0] = 0.0;
    }  // implicit barrier: every thread sees the sizes and offsets
    const int32_t* mine = b.touching.data() + k0;
    const int64_t slot0 = 1 + counts[t];
    if (uniform)
      contactsOf<kFriction, kRolling, kRotation, true>(p, nl, b, hist, a.table, a.dt, mine,
                                                       count, slot0);
    else
      contactsOf<kFriction, kRolling, kRotation, false>(p, nl, b, hist, a.table, a.dt, mine,
                                                        count, slot0);
  }
}

// Pass 2. Particle i receives -F from the pairs it is partner in (owners with smaller ids,
// ascending) and +F from its own row (partners with larger ids, ascending), in that order
// (NeighborList::sumEntry); a pair out of contact reads slot 0 and adds an exact zero.
// Torques: T_owner = r (ut + ur), T_partner = r (ut - ur), Eq. (6).
// x - y is x + (-y) in IEEE arithmetic, so the partner side adds (-1) * F: the same sums
// bit for bit as subtracting, without a branch on the side.
template <bool kRolling, bool kRotation>
void gatherPairs(PairKernelArgs& a) {
  ParticleState& p = *a.particles;
  const NeighborList& nl = *a.list;
  const PairForceBuffer& b = *a.buffer;
  const int64_t n = int64_t(p.size());
  const int32_t* __restrict pos = b.posOf.data();
  const int32_t* __restrict start = nl.sumStart.data();
  const int32_t* __restrict entry = nl.sumEntry.data();
  const double* __restrict bfx = b.fx.data();
  const double* __restrict bfy = b.fy.data();
  const double* __restrict bfz = b.fz.data();
  const double* __restrict tox = b.tox.data();
  const double* __restrict toy = b.toy.data();
  const double* __restrict toz = b.toz.data();
  // without rolling, ut - ur = ut + ur = ut
  const double* __restrict tpx = kRolling ? b.tpx.data() : tox;
  const double* __restrict tpy = kRolling ? b.tpy.data() : toy;
  const double* __restrict tpz = kRolling ? b.tpz.data() : toz;
  double* __restrict fxo = p.fx.data();
  double* __restrict fyo = p.fy.data();
  double* __restrict fzo = p.fz.data();
  double* __restrict txo = p.tx.data();
  double* __restrict tyo = p.ty.data();
  double* __restrict tzo = p.tz.data();
  const double* __restrict rad = p.radius.data();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (int32_t q = start[i]; q < start[i + 1]; ++q) {
      const int32_t e = entry[q];
      const int32_t side = e & 1;
      const int32_t s = pos[e >> 1];
      const double sg = side ? -1.0 : 1.0;
      fx += sg * bfx[s];
      fy += sg * bfy[s];
      fz += sg * bfz[s];
      if constexpr (kRotation) {
        tx += (side ? tpx : tox)[s];
        ty += (side ? tpy : toy)[s];
        tz += (side ? tpz : toz)[s];
      }
    }
    fxo[i] = fx;
    fyo[i] = fy;
    fzo[i] = fz;
    if constexpr (kRotation) {
      const double r = rad[i];
      txo[i] = r * tx;
      tyo[i] = r * ty;
      tzo[i] = r * tz;
    }
  }
}

// The checked-in table of compiled kernels, indexed by (friction, rolling, rotation)
// (LAMMPS's sub-model registry, resolved at build time).
template <bool F, bool R, bool W>
constexpr PairKernelChoice entry() {
  return {&computePairs<F, R, W>, &gatherPairs<R, W>, (F ? 3 : 0) + (R ? 3 : 0)};
}
constexpr PairKernelChoice kTable[2][2][2] = {
    {{entry<false, false, false>(), entry<false, false, true>()},
     {entry<false, true, false>(), entry<false, true, true>()}},
    {{entry<true, false, false>(), entry<true, false, true>()},
     {entry<true, true, false>(), entry<true, true, true>()}},
};

}  // namespace

PairKernelChoice selectPairKernel(const EffectSet& e) {
  return kTable[e.friction][e.rolling][e.rotation];
}

void resizePairBuffer(PairForceBuffer& b, std::size_t pairs) {
  b.posOf.assign(pairs, 1);  // "touched at the last evaluation": see the header
  b.touching.resize(pairs);
  b.contacts = 0;
}

}  // namespace dem
