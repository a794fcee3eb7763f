#include "core/parallel.hpp"
#include "contact/pair_forces.hpp"

#include <cmath>

#include "contact/contact_law.hpp"

namespace dem {

namespace {

// Pass 1. One contact per list pair; pairs out of contact write exact zeros and drop their
// history (the contact has opened).
template <bool kFriction, bool kRolling, bool kRotation>
void computePairs(PairKernelArgs& a) {
  const ParticleState& p = *a.particles;
  const NeighborList& nl = *a.list;
  PairForceBuffer& b = *a.buffer;
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  double* hist = a.history->data.data();
  const int64_t np = int64_t(nl.pairs());
  const int32_t* own = nl.owner.data();
  const int32_t* par = nl.partner.data();
  const double dt = a.dt;
#pragma omp parallel for schedule(static) if (np > kParallelMin)
  for (int64_t k = 0; k < np; ++k) {
    const int32_t i = own[k], j = par[k];
    const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    const double ri = p.radius[i], rj = p.radius[j];
    const double rs = ri + rj;
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 >= rs * rs) {
      b.fx[k] = b.fy[k] = b.fz[k] = 0.0;
      if constexpr (kRotation) {
        b.utx[k] = b.uty[k] = b.utz[k] = 0.0;
        b.urx[k] = b.ury[k] = b.urz[k] = 0.0;
      }
      if constexpr (kW > 0)
        for (int c = 0; c < kW; ++c) hist[k * kW + c] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double inv = 1.0 / d;
    ContactGeometry g;
    g.nx = dx * inv;
    g.ny = dy * inv;
    g.nz = dz * inv;
    g.overlap = rs - d;
    // relative velocity of the contact points: v_i - v_j - (r_i w_i + r_j w_j) x n
    double vx = p.vx[i] - p.vx[j], vy = p.vy[i] - p.vy[j], vz = p.vz[i] - p.vz[j];
    if constexpr (kRotation) {
      const double sx = ri * p.wx[i] + rj * p.wx[j];
      const double sy = ri * p.wy[i] + rj * p.wy[j];
      const double sz = ri * p.wz[i] + rj * p.wz[j];
      vx -= sy * g.nz - sz * g.ny;
      vy -= sz * g.nx - sx * g.nz;
      vz -= sx * g.ny - sy * g.nx;
      g.dwx = p.wx[i] - p.wx[j];
      g.dwy = p.wy[i] - p.wy[j];
      g.dwz = p.wz[i] - p.wz[j];
    } else {
      g.dwx = g.dwy = g.dwz = 0.0;
    }
    g.vx = vx;
    g.vy = vy;
    g.vz = vz;
    // reduced mass m_i m_j / (m_i + m_j) for the damping, Eqs. (9)-(10)
    g.sqrtMass = 1.0 / std::sqrt(p.invMass[i] + p.invMass[j]);
    g.rollRadius = ri * rj / rs;
    const PairParams& pp = a.table.rows[p.material[i] * a.table.nMaterials + p.material[j]];
    double* h = kW > 0 ? hist + k * kW : nullptr;
    const ContactForce f =
        contactLaw<kFriction, kRolling>(pp, dt, g, h, kRolling ? h + (kFriction ? 3 : 0) : h);
    b.fx[k] = f.fx;
    b.fy[k] = f.fy;
    b.fz[k] = f.fz;
    if constexpr (kRotation) {
      b.utx[k] = f.utx;
      b.uty[k] = f.uty;
      b.utz[k] = f.utz;
      b.urx[k] = f.urx;
      b.ury[k] = f.ury;
      b.urz[k] = f.urz;
    }
  }
}

// Pass 2. Particle i receives -F from the pairs it is partner in (owners with smaller ids,
// ascending) and +F from its own row (partners with larger ids, ascending). Torques:
// T_owner = r (ut + ur), T_partner = r (ut - ur), Eq. (6).
template <bool kRotation>
void gatherPairs(PairKernelArgs& a) {
  ParticleState& p = *a.particles;
  const NeighborList& nl = *a.list;
  const PairForceBuffer& b = *a.buffer;
  const int64_t n = int64_t(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (int32_t q = nl.inStart[i]; q < nl.inStart[i + 1]; ++q) {
      const int32_t k = nl.inPair[q];
      fx -= b.fx[k];
      fy -= b.fy[k];
      fz -= b.fz[k];
      if constexpr (kRotation) {
        tx += b.utx[k] - b.urx[k];
        ty += b.uty[k] - b.ury[k];
        tz += b.utz[k] - b.urz[k];
      }
    }
    for (int32_t k = nl.rowStart[i]; k < nl.rowStart[i + 1]; ++k) {
      fx += b.fx[k];
      fy += b.fy[k];
      fz += b.fz[k];
      if constexpr (kRotation) {
        tx += b.utx[k] + b.urx[k];
        ty += b.uty[k] + b.ury[k];
        tz += b.utz[k] + b.urz[k];
      }
    }
    p.fx[i] = fx;
    p.fy[i] = fy;
    p.fz[i] = fz;
    if constexpr (kRotation) {
      const double r = p.radius[i];
      p.tx[i] = r * tx;
      p.ty[i] = r * ty;
      p.tz[i] = r * tz;
    }
  }
}

// The checked-in table of compiled kernels, indexed by (friction, rolling, rotation)
// (LAMMPS's sub-model registry, resolved at build time).
template <bool F, bool R, bool W>
constexpr PairKernelChoice entry() {
  return {&computePairs<F, R, W>, &gatherPairs<W>, (F ? 3 : 0) + (R ? 3 : 0)};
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

void resizePairBuffer(PairForceBuffer& b, std::size_t pairs, bool rotation) {
  b.fx.resize(pairs);
  b.fy.resize(pairs);
  b.fz.resize(pairs);
  const std::size_t r = rotation ? pairs : 0;
  for (auto* v : {&b.utx, &b.uty, &b.utz, &b.urx, &b.ury, &b.urz}) v->resize(r);
}

}  // namespace dem
