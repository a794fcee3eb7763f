#include "contact/wall_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "contact/contact_law.hpp"
#include "contact/one_sided.hpp"
#include "core/parallel.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

template <bool kFriction, bool kRolling, bool kRotation>
void wallKernel(WallContacts& c, WorldCore& w) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  ParticleState& p = w.particles;
  const std::vector<Wall>& walls = w.model().walls;
  const PairTableView t = w.tableView();
  const std::size_t n = c.slot.size();
  const double dt = w.dt;
  // each thread a run of whole particles, each particle's candidates added in candidate order
  // (wall index): the sums do not depend on the thread count, and need no per-candidate store
#pragma omp parallel if (n > std::size_t(kParallelMin))
  {
    const auto [k0, k1] = particleAlignedRun(c.slot, std::size_t(omp_get_thread_num()),
                                             std::size_t(omp_get_num_threads()));
    for (std::size_t k = k0; k < k1; ++k) {
      const int32_t i = c.slot[k];
      const Wall& wl = walls[c.wall[k]];
      const double r = p.radius[i];
      const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                          (p.y[i] - wl.point.y()) * wl.normal.y() +
                          (p.z[i] - wl.point.z()) * wl.normal.z();
      if (dist >= r) {
        if constexpr (kW > 0)
          for (int q = 0; q < kW; ++q) c.hist[k * kW + q] = 0.0;
        continue;
      }
      ContactGeometry g;
      g.nx = wl.normal.x();
      g.ny = wl.normal.y();
      g.nz = wl.normal.z();
      g.overlap = r - dist;
      // contact-point velocity v_i + w_i x (-r n); the wall is at rest
      double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
      if constexpr (kRotation) {
        vx -= r * (p.wy[i] * g.nz - p.wz[i] * g.ny);
        vy -= r * (p.wz[i] * g.nx - p.wx[i] * g.nz);
        vz -= r * (p.wx[i] * g.ny - p.wy[i] * g.nx);
        g.dwx = p.wx[i];
        g.dwy = p.wy[i];
        g.dwz = p.wz[i];
      } else {
        g.dwx = g.dwy = g.dwz = 0.0;
      }
      g.vx = vx;
      g.vy = vy;
      g.vz = vz;
      g.sqrtMass = 1.0 / std::sqrt(p.invMass[i]);  // wall contact: damping mass m_i
      g.rollRadius = r;
      const PairParams& pp = t.rows[p.material[i] * t.nMaterials + wl.material];
      double* h = kW > 0 ? c.hist.data() + k * kW : nullptr;
      const ContactForce f =
          contactLaw<kFriction, kRolling>(pp, dt, g, h, kRolling ? h + (kFriction ? 3 : 0) : h);
      p.fx[i] += f.fx;
      p.fy[i] += f.fy;
      p.fz[i] += f.fz;
      if constexpr (kRotation) {
        p.tx[i] += r * (f.utx + f.urx);
        p.ty[i] += r * (f.uty + f.ury);
        p.tz[i] += r * (f.utz + f.urz);
      }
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
  const EffectSet& e = model.effects;
  width_ = (e.friction ? 3 : 0) + (e.rolling ? 3 : 0);
  kernel_ = kTable[e.friction][e.rolling][e.rotation];
}

void WallContacts::onRebuild(WorldCore& w) {
  const ParticleState& p = w.particles;
  const double skin = w.skin;
  const int nw = int(walls_.size());
  // old history keyed by id * nw + wall, sorted for lookup
  std::vector<std::pair<int64_t, int64_t>> old;  // key, candidate index
  old.reserve(pid.size());
  for (std::size_t k = 0; k < pid.size(); ++k) old.emplace_back(pid[k] * nw + wall[k], k);
  std::sort(old.begin(), old.end());
  std::vector<int32_t> nslot;
  std::vector<int64_t> npid;
  std::vector<int32_t> nwall;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int q = 0; q < nw; ++q) {
      const Wall& wl = walls_[q];
      const double dist = (p.x[i] - wl.point.x()) * wl.normal.x() +
                          (p.y[i] - wl.point.y()) * wl.normal.y() +
                          (p.z[i] - wl.point.z()) * wl.normal.z();
      if (dist < p.radius[i] + skin) {
        nslot.push_back(int32_t(i));
        npid.push_back(p.id[i]);
        nwall.push_back(q);
      }
    }
  // to their size: push_back leaves up to twice the candidates' memory, held until the next
  // rebuild
  nslot.shrink_to_fit();
  npid.shrink_to_fit();
  nwall.shrink_to_fit();
  std::vector<double> nhist(nslot.size() * width_, 0.0);
  if (width_ > 0)
    for (std::size_t k = 0; k < nslot.size(); ++k) {
      const int64_t key = npid[k] * nw + nwall[k];
      auto it = std::lower_bound(old.begin(), old.end(), std::make_pair(key, int64_t(-1)));
      if (it != old.end() && it->first == key)
        std::memcpy(&nhist[k * width_], &hist[it->second * width_], width_ * sizeof(double));
    }
  slot.swap(nslot);
  pid.swap(npid);
  wall.swap(nwall);
  hist.swap(nhist);
}

void WallContacts::addForces(WorldCore& w) { kernel_(*this, w); }

std::size_t WallContacts::touching(const WorldCore& w) const {
  std::size_t c = 0;
  for (std::size_t k = 0; k < slot.size(); ++k) {
    const Wall& wl = walls_[wall[k]];
    const int32_t i = slot[k];
    const double dist = (w.particles.x[i] - wl.point.x()) * wl.normal.x() +
                        (w.particles.y[i] - wl.point.y()) * wl.normal.y() +
                        (w.particles.z[i] - wl.point.z()) * wl.normal.z();
    c += dist < w.particles.radius[i];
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
