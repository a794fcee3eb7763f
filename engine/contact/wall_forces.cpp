#include "contact/wall_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "contact/contact_law.hpp"
#include "contact/one_sided.hpp"
#include "core/parallel.hpp"
#include "dem/material.hpp"
#include "dem/particle_state.hpp"

namespace dem {

namespace {

// Candidates per block: the law runs over a block in one branch-free loop that vectorises
// (a candidate out of contact computes a value it then drops), then the block's forces are
// added to their particles in candidate order.
inline constexpr std::size_t kWallBlock = 64;

// The law for candidates [b0, b1) of one block, forces and torques into blk[q][k - b0] (zero
// out of contact), the history updated in place (dropped out of contact). Not inlined, so
// that its pointers are its own (restrict) and not the parallel region's shared variables,
// which kept GCC from vectorising the loop.
template <bool kFriction, bool kRolling, bool kRotation>
[[gnu::noinline]] void wallBlockLaw(const ParticleState& ps,
                                    const WallContacts::Plane* __restrict walls,
                                    const PairTableView& t, double dt,
                                    const int32_t* __restrict slot,
                                    const int32_t* __restrict wallOf, double* __restrict hist,
                                    std::size_t b0, std::size_t b1,
                                    double (*__restrict blk)[kWallBlock]) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  const double *__restrict x = ps.x.data(), *__restrict y = ps.y.data(),
               *__restrict z = ps.z.data();
  const double *__restrict vxs = ps.vx.data(), *__restrict vys = ps.vy.data(),
               *__restrict vzs = ps.vz.data();
  const double *__restrict wxs = ps.wx.data(), *__restrict wys = ps.wy.data(),
               *__restrict wzs = ps.wz.data();
  const double *__restrict rad = ps.radius.data(), *__restrict im = ps.invMass.data();
  const int32_t* __restrict mat = ps.material.data();
  const PairParams* __restrict rows = t.rows;
  const int nm = t.nMaterials;
  // the block's history by component: the law's loop reads and writes it contiguously (six
  // interleaved doubles per candidate kept GCC from vectorising the full model)
  double hb[kW > 0 ? kW : 1][kWallBlock];
  for (std::size_t k = b0; k < b1; ++k)
    for (int q = 0; q < kW; ++q) hb[q][k - b0] = hist[k * kW + q];
#pragma GCC ivdep
  for (std::size_t k = b0; k < b1; ++k) {
    const int32_t i = slot[k];
    const WallContacts::Plane& wl = walls[wallOf[k]];
    const double r = rad[i];
    const double dist = (x[i] - wl.px) * wl.nx + (y[i] - wl.py) * wl.ny + (z[i] - wl.pz) * wl.nz;
    const bool touching = dist < r;
    ContactGeometry g;
    g.nx = wl.nx;
    g.ny = wl.ny;
    g.nz = wl.nz;
    g.overlap = r - dist;
    // contact-point velocity v_i + w_i x (-r n); the wall is at rest
    double vx = vxs[i], vy = vys[i], vz = vzs[i];
    if constexpr (kRotation) {
      vx -= r * (wys[i] * g.nz - wzs[i] * g.ny);
      vy -= r * (wzs[i] * g.nx - wxs[i] * g.nz);
      vz -= r * (wxs[i] * g.ny - wys[i] * g.nx);
      g.dwx = wxs[i];
      g.dwy = wys[i];
      g.dwz = wzs[i];
    } else {
      g.dwx = g.dwy = g.dwz = 0.0;
    }
    g.vx = vx;
    g.vy = vy;
    g.vz = vz;
    g.sqrtMass = 1.0 / std::sqrt(im[i]);  // wall contact: damping mass m_i
    g.rollRadius = r;
    const PairParams& pp = rows[mat[i] * nm + wl.material];
    double h[kW > 0 ? kW : 1];
    const std::size_t b = k - b0;
    for (int q = 0; q < kW; ++q) h[q] = hb[q][b];
    const ContactForce f =
        contactLaw<kFriction, kRolling>(pp, dt, g, h, kRolling ? h + (kFriction ? 3 : 0) : h);
    for (int q = 0; q < kW; ++q) hb[q][b] = touching ? h[q] : 0.0;
    blk[0][b] = touching ? f.fx : 0.0;
    blk[1][b] = touching ? f.fy : 0.0;
    blk[2][b] = touching ? f.fz : 0.0;
    if constexpr (kRotation) {
      blk[3][b] = touching ? r * (f.utx + f.urx) : 0.0;
      blk[4][b] = touching ? r * (f.uty + f.ury) : 0.0;
      blk[5][b] = touching ? r * (f.utz + f.urz) : 0.0;
    }
  }
  for (std::size_t k = b0; k < b1; ++k)
    for (int q = 0; q < kW; ++q) hist[k * kW + q] = hb[q][k - b0];
}

// The law for the candidates of particles [i0, i1), in the calling thread: their forces and
// torques into c.force (kForceWidth a candidate), before the pair sums (prepareOwnedForces).
template <bool kFriction, bool kRolling, bool kRotation>
void wallKernel(WallContacts& c, StepContext& ctx, int64_t i0, int64_t i1) {
  const ParticleState& p = ctx.particles();
  const WallContacts::Plane* planes = c.planes().data();
  const PairTableView t{ctx.pairRows(), int(ctx.model().materials.size())};
  const double dt = ctx.dt();
  const auto [k0, k1] = candidateRun(c.slot, i0, i1);
  double blk[6][kWallBlock];
  double* __restrict out = c.force.data();
  constexpr int kOut = kRotation ? 6 : 3;
  for (std::size_t b0 = k0; b0 < k1; b0 += kWallBlock) {
    const std::size_t b1 = std::min(k1, b0 + kWallBlock);
    wallBlockLaw<kFriction, kRolling, kRotation>(p, planes, t, dt, c.slot.data(),
                                                 c.wall.data(), c.hist.data(), b0, b1, blk);
    for (std::size_t k = b0; k < b1; ++k)
      for (int q = 0; q < kOut; ++q) out[k * WallContacts::kForceWidth + q] = blk[q][k - b0];
  }
}

// The candidates of particles [i0, i1) added to their particles (addOwnedForces), each
// particle's in candidate order (wall index), so the sums do not depend on the split.
template <bool kRotation>
void addWallForces(const WallContacts& c, StepContext& ctx, int64_t i0, int64_t i1) {
  ParticleState& p = ctx.particles();
  const auto [k0, k1] = candidateRun(c.slot, i0, i1);
  const double* f = c.force.data();
  for (std::size_t k = k0; k < k1; ++k) {
    const int32_t i = c.slot[k];
    const double* fk = f + k * WallContacts::kForceWidth;
    p.fx[i] += fk[0];
    p.fy[i] += fk[1];
    p.fz[i] += fk[2];
    if constexpr (kRotation) {
      p.tx[i] += fk[3];
      p.ty[i] += fk[4];
      p.tz[i] += fk[5];
    }
  }
}

template <bool F, bool R, bool W>
constexpr WallContacts::Kernel entry() {
  return &wallKernel<F, R, W>;
}
constexpr WallContacts::Kernel kTable[2][2][2] = {
    {{entry<false, false, false>(), entry<false, false, true>()},
     {entry<false, true, false>(), entry<false, true, true>()}},
    {{entry<true, false, false>(), entry<true, false, true>()},
     {entry<true, true, false>(), entry<true, true, true>()}},
};

}  // namespace

WallContacts::WallContacts(const Model& model) : walls_(model.walls) {
  for (const Wall& wl : walls_)
    planes_.push_back({wl.point.x(), wl.point.y(), wl.point.z(), wl.normal.x(), wl.normal.y(),
                       wl.normal.z(), wl.material});
  const EffectSet& e = model.effects;
  width_ = (e.friction ? 3 : 0) + (e.rolling ? 3 : 0);
  kernel_ = kTable[e.friction][e.rolling][e.rotation];
  add_ = e.rotation ? &addWallForces<true> : &addWallForces<false>;
}

void WallContacts::onRebuild(StepContext& ctx) {
  const ParticleState& p = ctx.particles();
  const double skin = ctx.skin();
  const int nw = int(walls_.size());
  // old history keyed by id * nw + wall, sorted for lookup
  std::vector<std::pair<int64_t, int64_t>> old;  // key, candidate index
  old.reserve(pid.size());
  for (std::size_t k = 0; k < pid.size(); ++k) old.emplace_back(pid[k] * nw + wall[k], k);
  std::sort(old.begin(), old.end());
  // each thread finds the candidates of a run of particles, and the runs are joined in
  // thread order: the same list, in ascending slot, as one thread finds (all of this was
  // serial: 0.37 ms of a 3.9 ms rebuild of 15,000 particles on 2 threads; docs/performance.md)
  const int64_t n = int64_t(p.size());
  const int threads = n > kParallelMin ? std::max(1, omp_get_max_threads()) : 1;
  std::vector<std::vector<std::pair<int32_t, int32_t>>> found(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    std::vector<std::pair<int32_t, int32_t>>& mine = found[std::size_t(t)];
    for (int64_t i = n * t / nt; i < n * (t + 1) / nt; ++i)
      for (int q = 0; q < nw; ++q) {
        const Wall& wl = walls_[q];
        const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                            (p.y[i] - wl.point.y()) * wl.normal.y() +
                            (p.z[i] - wl.point.z()) * wl.normal.z();
        if (dist < p.radius[i] + skin) mine.emplace_back(int32_t(i), q);
      }
  }
  std::size_t count = 0;
  for (const auto& f : found) count += f.size();
  std::vector<int32_t> nslot(count);
  std::vector<int64_t> npid(count);
  std::vector<int32_t> nwall(count);
  std::size_t k = 0;
  for (auto& f : found) {
    for (const auto& [i, q] : f) {
      nslot[k] = i;
      npid[k] = p.id[std::size_t(i)];
      nwall[k] = q;
      ++k;
    }
    std::vector<std::pair<int32_t, int32_t>>().swap(f);
  }
  std::vector<double> nhist(count * width_, 0.0);
  if (width_ > 0) {
    const int64_t m = int64_t(count);
#pragma omp parallel for schedule(static) if (m > kParallelMin)
    for (int64_t c = 0; c < m; ++c) {
      const int64_t key = npid[std::size_t(c)] * nw + nwall[std::size_t(c)];
      auto it = std::lower_bound(old.begin(), old.end(), std::make_pair(key, int64_t(-1)));
      if (it != old.end() && it->first == key)
        std::memcpy(&nhist[std::size_t(c) * width_], &hist[std::size_t(it->second) * width_],
                    width_ * sizeof(double));
    }
  }
  slot.swap(nslot);
  pid.swap(npid);
  wall.swap(nwall);
  hist.swap(nhist);
  force.assign(count * kForceWidth, 0.0);
}

void WallContacts::prepareOwnedForces(StepContext& ctx, const OwnedParticles& own) {
  kernel_(*this, ctx, own.begin, own.end);
}

void WallContacts::addOwnedForces(StepContext& ctx, const OwnedParticles& own) {
  add_(*this, ctx, own.begin, own.end);
}

void WallContacts::addForces(StepContext& ctx) {
#pragma omp parallel if (slot.size() > std::size_t(kParallelMin))
  {
    const auto [i0, i1] = ctx.threadRange(omp_get_thread_num(), omp_get_num_threads());
    kernel_(*this, ctx, i0, i1);
    add_(*this, ctx, i0, i1);
  }
}

std::size_t WallContacts::touching(const StepContext& ctx) const {
  const ParticleState& p = ctx.particles();
  std::size_t c = 0;
  for (std::size_t k = 0; k < slot.size(); ++k) {
    const Wall& wl = walls_[wall[k]];
    const int32_t i = slot[k];
    const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                        (p.y[i] - wl.point.y()) * wl.normal.y() +
                        (p.z[i] - wl.point.z()) * wl.normal.z();
    c += dist < p.radius[i];
  }
  return c;
}

std::string WallContacts::saveState() const {
  // records of (id, wall, history) for candidates with non-zero history
  std::string out;
  auto put = [&out](const void* d, std::size_t n) {
    out.append(static_cast<const char*>(d), n);
  };
  const int64_t w = width_;
  put(&w, sizeof w);
  for (std::size_t k = 0; k < pid.size(); ++k) {
    bool any = false;
    for (int q = 0; q < width_; ++q) any |= hist[k * width_ + q] != 0.0;
    if (!any) continue;
    put(&pid[k], sizeof(int64_t));
    const int64_t wi = wall[k];
    put(&wi, sizeof wi);
    put(&hist[k * width_], width_ * sizeof(double));
  }
  return out;
}

bool WallContacts::restoreState(const std::string& bytes) {
  if (bytes.size() < sizeof(int64_t)) return false;
  int64_t w;
  std::memcpy(&w, bytes.data(), sizeof w);
  if (w != width_) return false;
  const std::size_t rec = 2 * sizeof(int64_t) + width_ * sizeof(double);
  const std::size_t body = bytes.size() - sizeof w;
  if (body % rec != 0) return false;
  const std::size_t n = body / rec;
  slot.assign(n, -1);
  pid.resize(n);
  wall.resize(n);
  hist.resize(n * width_);
  const char* d = bytes.data() + sizeof w;
  for (std::size_t k = 0; k < n; ++k, d += rec) {
    int64_t wi;
    std::memcpy(&pid[k], d, sizeof(int64_t));
    std::memcpy(&wi, d + sizeof(int64_t), sizeof wi);
    if (wi < 0 || wi >= int64_t(walls_.size())) return false;
    wall[k] = int32_t(wi);
    std::memcpy(&hist[k * width_], d + 2 * sizeof(int64_t), width_ * sizeof(double));
  }
  return true;
}

}  // namespace dem
