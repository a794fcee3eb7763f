// A rigid mesh tool: motion, culling, particle-mesh contact forces, the means it reports
// (tool_effect.hpp).
#include "tool/tool_effect.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <sstream>

#include "contact/contact_law.hpp"
#include "core/bytes.hpp"
#include "tool/mesh_contact.hpp"
#include "tool/tool_motion.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

constexpr int K = ToolEffect::kSlots;

// ---------------------------------------------------------------- contact kernel

// The candidates among particles [i0, i1), in the calling thread, into the per-candidate
// results (prepareOwnedForces, before the pair sums); addToolForces adds them to their
// particles once the sums are complete. A particle has one candidate, so it gets one
// addition, whichever thread makes it. (They used to be computed in a parallel loop of their
// own and added on one thread; now each thread does its own particles' inside the pair
// forces' region.)
template <bool kFriction, bool kRolling, bool kRotation>
void toolKernel(ToolEffect& c, WorldCore& w, int64_t i0, int64_t i1) {
  constexpr int kW = (kFriction ? 3 : 0) + (kRolling ? 3 : 0);
  const ParticleState& p = w.particles;
  const ToolMesh& mesh = c.mesh();
  const TriangleBvh& bvh = c.bvh();
  // the triangles near one candidate: reused, so a step allocates nothing once it has grown
  thread_local std::vector<int32_t> near;
  const bool solid = c.solid();
  const PairTableView t = w.tableView();
  const int toolMat = c.spec().material;
  const Mat3 R = c.rot;
  const Vec3 X = c.pose().position, V = c.pose().velocity, W = c.pose().angularVelocity;
  const Vec3 P = c.refPoint;
  const double dt = w.dt;
  // this thread's candidates in slot order: neighbours in memory are neighbours in space
  // (the re-sort's curve), so consecutive queries share the tree's paths in cache; each
  // candidate's results go to its own entries, so the order changes no bit
  const int32_t* by = c.bySlot.data();
  const int32_t* end = by + c.bySlot.size();
  const int32_t* first = std::partition_point(by, end, [&](int32_t k) { return c.slot[k] < i0; });
  for (const int32_t* it = first; it < end && c.slot[*it] < i1; ++it) {
    const int32_t k = *it;
    const int32_t i = c.slot[k];
    const double r = p.radius[i];
    const Vec3 cw(p.x[i], p.y[i], p.z[i]);
    const Vec3 ct = R.transpose() * (cw - X);  // centre in the tool frame
    const bool deep = c.deep[k] != 0;
    // the triangles closer than r, in ascending index: the hits a scan of every triangle
    // finds, in its order (so the contacts, and their sums, are those of that scan); a deep
    // candidate with none gets its nearest triangle, which is all a scan would use
    near.clear();
    const Vec3 moved = ct - Vec3(c.cullC[3 * k], c.cullC[3 * k + 1], c.cullC[3 * k + 2]);
    if (deep || c.cullDist[k] - moved.norm() <= r * (1.0 + 1e-9)) {  // (margin: round-off)
      // short of contact at the last step: the same walk gives its distance (looked for
      // within r + skin/4), which becomes the new reference if it is still short, so the
      // next steps ask nothing until it has moved that much less r; in contact, only the
      // hits (a wider walk would open every triangle of a wider footprint)
      const bool touched = c.count[k] > 0;
      const double reach = r + 0.25 * w.skin;
      double d2 = reach * reach;
      if (touched) bvh.within(ct, r, near);
      else d2 = bvh.withinAndDistance2(ct, r, reach, near);
      std::sort(near.begin(), near.end());
      if (near.empty() && deep) near.push_back(bvh.nearest(ct));
      if (near.empty()) {
        if (touched) d2 = bvh.distance2Below(ct, reach * reach);
        c.cullC[3 * k] = ct.x();
        c.cullC[3 * k + 1] = ct.y();
        c.cullC[3 * k + 2] = ct.z();
        c.cullDist[k] = std::sqrt(d2);
      }
    }
    MeshContact mc[K];
    const int nc = near.empty() ? 0
                                : findMeshContacts(mesh, solid, ct, r, near.data(),
                                                   int(near.size()), deep, mc, K);
    // the previous step's contacts of this particle
    const std::size_t base = std::size_t(k) * K;
    const int oc = c.count[k];
    Vec3 oq[K];
    int8_t os[K];
    double oh[K * (kW > 0 ? kW : 1)];
    bool used[K] = {};
    for (int o = 0; o < oc; ++o) {
      oq[o] = Vec3(c.cq[3 * (base + o)], c.cq[3 * (base + o) + 1], c.cq[3 * (base + o) + 2]);
      os[o] = c.cside[base + o];
      for (int q = 0; q < kW; ++q) oh[o * kW + q] = c.hist[(base + o) * kW + q];
    }
    Vec3 F = Vec3::Zero(), Tp = Vec3::Zero(), Tt = Vec3::Zero();
    const double sqrtMass = 1.0 / std::sqrt(p.invMass[i]);  // tool contact: damping mass m_i
    const PairParams& pp = t.rows[p.material[i] * t.nMaterials + toolMat];
    int m = 0;
    for (int j = 0; j < nc; ++j) {
      const MeshContact& h = mc[j];
      // the same contact as last step: nearest old contact point within r
      int best = -1;
      double bd = r * r;
      for (int o = 0; o < oc; ++o) {
        if (used[o]) continue;
        const double d = (h.q - oq[o]).squaredNorm();
        if (d < bd) bd = d, best = o;
      }
      if (best >= 0) used[best] = true;
      // side: solids push out; shells keep the side the contact began on (side memory),
      // except at an open boundary, where the particle may go round the free edge
      const double sg = h.sd >= 0.0 ? 1.0 : -1.0;
      const double s = solid ? 1.0 : (best >= 0 && !h.open ? double(os[best]) : sg);
      const double overlap = r - s * h.sd;
      if (!(overlap > 0.0)) continue;
      const Vec3 nw = R * (s * h.u);  // world normal, tool -> particle
      ContactGeometry g;
      g.nx = nw.x();
      g.ny = nw.y();
      g.nz = nw.z();
      g.overlap = overlap;
      // relative velocity of the two material points at the particle's contact point
      const Vec3 xc = cw - r * nw;
      Vec3 v = Vec3(p.vx[i], p.vy[i], p.vz[i]) - (V + W.cross(xc - X));
      if constexpr (kRotation) {
        const Vec3 wi(p.wx[i], p.wy[i], p.wz[i]);
        v -= r * wi.cross(nw);
        g.dwx = wi.x() - W.x();
        g.dwy = wi.y() - W.y();
        g.dwz = wi.z() - W.z();
      } else {
        g.dwx = g.dwy = g.dwz = 0.0;
      }
      g.vx = v.x();
      g.vy = v.y();
      g.vz = v.z();
      g.sqrtMass = sqrtMass;
      g.rollRadius = r;
      // history: tool frame in storage, world frame in the law
      double hw[6] = {0, 0, 0, 0, 0, 0};
      if constexpr (kW > 0) {
        if (best >= 0)
          for (int q = 0; q < kW; q += 3) {
            const Vec3 a = R * Vec3(oh[best * kW + q], oh[best * kW + q + 1], oh[best * kW + q + 2]);
            hw[q] = a.x();
            hw[q + 1] = a.y();
            hw[q + 2] = a.z();
          }
      }
      const ContactForce f =
          contactLaw<kFriction, kRolling>(pp, dt, g, hw, kFriction ? hw + 3 : hw);
      const Vec3 fv(f.fx, f.fy, f.fz);
      F += fv;
      Tt += (xc - P).cross(-fv);
      if constexpr (kRotation) {
        Tp += r * Vec3(f.utx + f.urx, f.uty + f.ury, f.utz + f.urz);
        // the rolling couple acts on the tool too (angular momentum is conserved)
        if constexpr (kRolling) Tt -= r * Vec3(f.urx, f.ury, f.urz);
      }
      // record
      const std::size_t e = base + m;
      for (int a = 0; a < 3; ++a) {
        c.cq[3 * e + a] = h.q[a];
        c.cn[3 * e + a] = nw[a];
        c.cf[3 * e + a] = fv[a];
      }
      c.cover[e] = overlap;
      c.ctri[e] = h.tri;
      c.cside[e] = int8_t(s);
      c.cfeat[e] = int8_t(h.feature);
      if constexpr (kW > 0)
        for (int q = 0; q < kW; q += 3) {
          const Vec3 a = R.transpose() * Vec3(hw[q], hw[q + 1], hw[q + 2]);
          c.hist[e * kW + q] = a.x();
          c.hist[e * kW + q + 1] = a.y();
          c.hist[e * kW + q + 2] = a.z();
        }
      ++m;
    }
    c.count[k] = m;
    c.fx[k] = F.x();
    c.fy[k] = F.y();
    c.fz[k] = F.z();
    c.tx[k] = Tp.x();
    c.ty[k] = Tp.y();
    c.tz[k] = Tp.z();
    c.gx[k] = Tt.x();
    c.gy[k] = Tt.y();
    c.gz[k] = Tt.z();
  }
}

// The results of the candidates among particles [i0, i1) added to their particles (a
// candidate not touching adds exact zeros, as it always did). Called once per run of a few
// chunks (Effect::addOwnedForces): the run's candidates are found by slot, not by a scan.
template <bool kRotation>
void addToolForces(const ToolEffect& c, WorldCore& w, int64_t i0, int64_t i1) {
  ParticleState& p = w.particles;
  const int32_t* by = c.bySlot.data();
  const int32_t* end = by + c.bySlot.size();
  const int32_t* q0 = std::partition_point(by, end, [&](int32_t k) { return c.slot[k] < i0; });
  for (const int32_t* q = q0; q < end && c.slot[*q] < i1; ++q) {
    const int32_t k = *q, i = c.slot[k];
    p.fx[i] += c.fx[k];
    p.fy[i] += c.fy[k];
    p.fz[i] += c.fz[k];
    if constexpr (kRotation) {
      p.tx[i] += c.tx[k];
      p.ty[i] += c.ty[k];
      p.tz[i] += c.tz[k];
    }
  }
}

template <bool F, bool R, bool W>
constexpr ToolEffect::Kernel entry() {
  return &toolKernel<F, R, W>;
}
constexpr ToolEffect::Kernel kTable[2][2][2] = {
    {{entry<false, false, false>(), entry<false, false, true>()},
     {entry<false, true, false>(), entry<false, true, true>()}},
    {{entry<true, false, false>(), entry<true, false, true>()},
     {entry<true, true, false>(), entry<true, true, true>()}},
};

void putV(ByteWriter& b, const Vec3& v) {
  b.put(v.x());
  b.put(v.y());
  b.put(v.z());
}
void putQ(ByteWriter& b, const Quat& q) {
  b.put(q.w());
  b.put(q.x());
  b.put(q.y());
  b.put(q.z());
}
bool getV(ByteReader& r, Vec3& v) {
  double a, b, c;
  if (!(r.get(a) && r.get(b) && r.get(c))) return false;
  v = Vec3(a, b, c);
  return true;
}
bool getQ(ByteReader& r, Quat& q) {
  double w, x, y, z;
  if (!(r.get(w) && r.get(x) && r.get(y) && r.get(z))) return false;
  q = Quat(w, x, y, z);
  return true;
}

}  // namespace

// ---------------------------------------------------------------- construction

ToolEffect::ToolEffect(WorldCore& w, ToolSpec spec, std::shared_ptr<const ToolMesh> mesh,
                       std::unique_ptr<ToolReportSink> report)
    : spec_(std::move(spec)), mesh_(std::move(mesh)), report_(std::move(report)) {
  const EffectSet& e = w.model().effects;
  width = (e.friction ? 3 : 0) + (e.rolling ? 3 : 0);
  kernel_ = kTable[e.friction][e.rolling][e.rotation];
  add_ = e.rotation ? &addToolForces<true> : &addToolForces<false>;
  solid_ = spec_.sides == ToolSpec::Sides::Solid ||
           (spec_.sides == ToolSpec::Sides::Auto && mesh_->closed);
  bvh_ = &mesh_->bvh;
  if (!bvh_->built()) {  // a mesh assembled by hand rather than by buildToolMesh
    ownBvh_.build(mesh_->v, mesh_->tri);
    bvh_ = &ownBvh_;
  }
  start_.position = spec_.position;
  start_.orientation = spec_.orientation.normalized();
  t0_ = w.time + spec_.motion.delay;
  drive_ = Drive::Prescribed;
  pose_ = evaluateMotion(spec_.motion, start_, w.time - t0_);
  cullX_ = pose_.position;
  cullQ_ = pose_.orientation;
  updateFrame();
  lastTime_ = w.time;
}

ToolEffect::~ToolEffect() = default;

void ToolEffect::updateFrame() {
  rot = pose_.orientation.toRotationMatrix();
  refPoint = pose_.position + rot * spec_.report.point;
}

// ---------------------------------------------------------------- motion

void ToolEffect::beginStep(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  // the wrench the first half kick uses
  startF_ = lastF_;
  startT_ = lastT_;
  startFt_ = lastFt_;
  startTt_ = lastTt_;
  const double tn = w.time + w.dt;  // forces of this step are computed at the step's end
  switch (drive_) {
    case Drive::Prescribed:
      pose_ = evaluateMotion(spec_.motion, start_, tn - t0_);
      break;
    case Drive::Twist: {
      const double tau = tn - setTime_;
      pose_.position = set_.position + tau * set_.velocity;
      pose_.orientation = rotateBy(set_.orientation, set_.angularVelocity, tau);
      pose_.velocity = set_.velocity;
      pose_.angularVelocity = set_.angularVelocity;
      break;
    }
    case Drive::Target:
      if (targetDone_ < targetSteps_) {
        ++targetDone_;
        pose_ = interpolatePose(fromX_, fromQ_, toX_, toQ_, double(targetDone_) / double(targetSteps_),
                                double(targetSteps_) * w.dt);
        if (targetDone_ == targetSteps_) {  // exactly on target, whatever the rounding
          pose_.position = toX_;
          pose_.orientation = toQ_;
        }
      } else {
        pose_.position = toX_;
        pose_.orientation = toQ_;
        pose_.velocity = pose_.angularVelocity = Vec3::Zero();
      }
      break;
  }
  updateFrame();
  // a moving tool counts its own motion: past skin/2 since the cull, the candidates may miss
  // a particle, so the neighbour lists (and this cull) are rebuilt this step
  const double moved = (pose_.position - cullX_).norm() +
                       rotationAngle(cullQ_, pose_.orientation) * (mesh_->maxRadius + cullReach_);
  if (moved > 0.5 * w.skin) w.listValid = false;
  checkSpeed(w);
}

void ToolEffect::setPose(WorldCore& w, const ToolPose& p) {
  drive_ = Drive::Twist;
  set_ = p;
  set_.orientation.normalize();
  setTime_ = w.time;
  pose_ = set_;
  updateFrame();
  w.forcesValid = false;  // the forces of this instant belong to the old pose
  const double moved = (pose_.position - cullX_).norm() +
                       rotationAngle(cullQ_, pose_.orientation) * (mesh_->maxRadius + cullReach_);
  if (moved > 0.5 * w.skin) w.listValid = false;
}

void ToolEffect::setTarget(WorldCore&, const Vec3& x, const Quat& q, int64_t steps) {
  drive_ = Drive::Target;
  fromX_ = pose_.position;
  fromQ_ = pose_.orientation;
  toX_ = x;
  toQ_ = q.normalized();
  targetSteps_ = std::max<int64_t>(steps, 1);
  targetDone_ = 0;
  resetMean();
}

double ToolEffect::safeSpeed(const WorldCore& w) const {
  if (!(rMin_ > 0.0) || !(w.dt > 0.0)) return 0.0;
  double v = 0.2 * rMin_ / w.dt;  // geometric: 0.2 r_min per step
  if (knMax_ > 0.0 && mMin_ > 0.0) v = std::min(v, rMin_ * std::sqrt(knMax_ / mMin_));
  return v;
}

void ToolEffect::checkSpeed(const WorldCore& w) {
  if (warned_ || !(rMin_ > 0.0)) return;
  const double speed = pose_.velocity.norm() + pose_.angularVelocity.norm() * mesh_->maxRadius;
  const double safe = safeSpeed(w);
  if (!(speed > safe)) return;
  warned_ = true;
  std::ostringstream s;
  s << "tool '" << spec_.name << "': tunnelling risk at t = " << w.time << " s: its surface moves "
    << speed << " m/s, " << speed * w.dt / rMin_
    << " of the smallest particle radius per step (safe: 0.2), and a particle hit at that "
       "speed would overlap about "
    << (knMax_ > 0.0 ? speed * std::sqrt(mMin_ / knMax_) / rMin_ : 0.0)
    << " radii (safe: 1). Safe speed " << safe << " m/s";
  if (speed * w.dt > 0.2 * rMin_) s << "; a safe step at this speed is dt <= " << 0.2 * rMin_ / speed << " s";
  warnings_.push_back(s.str());
  std::cerr << "warning: " << s.str() << "\n";
}

// ---------------------------------------------------------------- culling

void ToolEffect::onRebuild(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  const ParticleState& p = w.particles;
  const ToolMesh& m = *mesh_;
  const std::size_t np = p.size();
  double rMax = 0.0;
  rMin_ = 1e300;
  mMin_ = 1e300;
  for (std::size_t i = 0; i < np; ++i) {
    rMax = std::max(rMax, p.radius[i]);
    rMin_ = std::min(rMin_, p.radius[i]);
    mMin_ = std::min(mMin_, 1.0 / p.invMass[i]);
  }
  if (np == 0) rMin_ = mMin_ = 0.0;
  knMax_ = 0.0;
  const MaterialTable& mt = w.model().materials;
  for (int a = 0; a < int(mt.size()); ++a)
    if (mt.material(a).density > 0.0 && mt.pair(a, spec_.material).defined)
      knMax_ = std::max(knMax_, mt.pair(a, spec_.material).kn);
  const double skin = w.skin;
  cullReach_ = rMax + skin;
  cullX_ = pose_.position;
  cullQ_ = pose_.orientation;
  const Mat3 R = rot;
  const Vec3 X = pose_.position;
  // inside a solid, for a particle with nothing in reach: a closed manifold mesh counts a
  // ray's crossings (O(log n)), or where the ray passes too near an edge to tell, asks the
  // side of the nearest feature (the narrow phase's pseudo-normal test); both are exact this
  // far (r + skin) from the surface, as the winding number is, which any other solid uses
  // (O(triangles))
  const bool bySide = m.closed && m.report.nonManifoldEdges == 0;
  const TriangleBvh& bvh = *bvh_;
  auto inside = [&](const Vec3& c) {
    if (!bySide) return m.windingNumber(c) >= 0.5;
    if (const int ray = bvh.insideByRay(c); ray >= 0) return ray == 1;
    const int32_t t = bvh.nearest(c);
    MeshContact mc[1];
    return t >= 0 && findMeshContacts(m, true, c, 0.0, &t, 1, true, mc, 1) == 1;
  };
  // candidates, in fixed blocks of slots (the same whatever the thread count)
  constexpr std::size_t kBlock = 2048;
  const std::size_t nb = (np + kBlock - 1) / kBlock;
  struct Block {
    std::vector<int32_t> slot;
    std::vector<uint8_t> deep;
    std::vector<double> c, dist;  // tool-frame centre, distance to the mesh (within reach)
  };
  std::vector<Block> blocks(nb);
  const Aabb box = m.bounds;
#pragma omp parallel for schedule(dynamic, 1) if (nb > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    Block& B = blocks[b];
    const std::size_t i1 = std::min(np, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < i1; ++i) {
      const Vec3 c = R.transpose() * (Vec3(p.x[i], p.y[i], p.z[i]) - X);
      const double reach = p.radius[i] + skin;
      if ((c.array() < box.lo.array() - reach).any() || (c.array() > box.hi.array() + reach).any())
        continue;
      // a candidate: some triangle within r + skin (it may touch before the next rebuild),
      // or, in a solid, wholly inside
      bool isDeep = false;
      const double d2 = bvh.distance2Below(c, reach * reach);
      if (!(d2 < reach * reach)) {
        if (!solid_ || (c.array() < box.lo.array()).any() || (c.array() > box.hi.array()).any() ||
            !inside(c))
          continue;
        isDeep = true;
      }
      B.slot.push_back(int32_t(i));
      B.deep.push_back(isDeep);
      B.c.insert(B.c.end(), {c.x(), c.y(), c.z()});
      B.dist.push_back(std::sqrt(d2));
    }
  }
  // gather, then order by particle id
  std::vector<int32_t> nslot;
  std::vector<uint8_t> ndeep;
  std::vector<double> nc3, ndist;
  for (Block& B : blocks) {
    nslot.insert(nslot.end(), B.slot.begin(), B.slot.end());
    ndeep.insert(ndeep.end(), B.deep.begin(), B.deep.end());
    nc3.insert(nc3.end(), B.c.begin(), B.c.end());
    ndist.insert(ndist.end(), B.dist.begin(), B.dist.end());
  }
  const std::size_t nc = nslot.size();
  std::vector<int32_t> order(nc);
  for (std::size_t k = 0; k < nc; ++k) order[k] = int32_t(k);
  std::sort(order.begin(), order.end(),
            [&](int32_t a, int32_t b) { return p.id[nslot[a]] < p.id[nslot[b]]; });
  std::vector<int32_t> oslot(nc);
  std::vector<int64_t> opid(nc);
  std::vector<uint8_t> odeep(nc);
  std::vector<double> oc3(3 * nc), odist(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const int32_t s = order[k];
    oslot[k] = nslot[s];
    opid[k] = p.id[nslot[s]];
    odeep[k] = ndeep[s];
    for (int a = 0; a < 3; ++a) oc3[3 * k + a] = nc3[3 * s + a];
    odist[k] = ndist[s];
  }
  // carry contact records by particle id (both lists are sorted by id)
  const int W = width;
  std::vector<int32_t> ncount(nc, 0), nctri(nc * K, 0);
  std::vector<double> ncq(nc * K * 3, 0.0), ncn(nc * K * 3, 0.0), ncf(nc * K * 3, 0.0),
      ncover(nc * K, 0.0), nhist(nc * K * W, 0.0);
  std::vector<int8_t> ncside(nc * K, 0), ncfeat(nc * K, 0);
  for (std::size_t k = 0, o = 0; k < nc; ++k) {
    while (o < pid.size() && pid[o] < opid[k]) ++o;
    if (o >= pid.size() || pid[o] != opid[k]) continue;
    ncount[k] = count[o];
    std::copy_n(cq.begin() + o * K * 3, K * 3, ncq.begin() + k * K * 3);
    std::copy_n(cn.begin() + o * K * 3, K * 3, ncn.begin() + k * K * 3);
    std::copy_n(cf.begin() + o * K * 3, K * 3, ncf.begin() + k * K * 3);
    std::copy_n(cover.begin() + o * K, K, ncover.begin() + k * K);
    std::copy_n(ctri.begin() + o * K, K, nctri.begin() + k * K);
    std::copy_n(cside.begin() + o * K, K, ncside.begin() + k * K);
    std::copy_n(cfeat.begin() + o * K, K, ncfeat.begin() + k * K);
    std::copy_n(hist.begin() + o * K * W, K * W, nhist.begin() + k * K * W);
  }
  slot.swap(oslot);
  bySlot.resize(nc);
  std::iota(bySlot.begin(), bySlot.end(), 0);
  std::sort(bySlot.begin(), bySlot.end(),
            [&](int32_t a, int32_t b) { return slot[a] < slot[b]; });
  pid.swap(opid);
  deep.swap(odeep);
  cullC.swap(oc3);
  cullDist.swap(odist);
  count.swap(ncount);
  cq.swap(ncq);
  cn.swap(ncn);
  cf.swap(ncf);
  cover.swap(ncover);
  ctri.swap(nctri);
  cside.swap(ncside);
  cfeat.swap(ncfeat);
  hist.swap(nhist);
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz, &gx, &gy, &gz}) v->assign(nc, 0.0);
}

// ---------------------------------------------------------------- forces and reporting

void ToolEffect::prepareOwnedForces(StepContext& ctx, const OwnedParticles& own) {
  WorldCore& w = coreOf(ctx);
  kernel_(*this, w, own.begin, own.end);
}

void ToolEffect::addOwnedForces(StepContext& ctx, const OwnedParticles& own) {
  WorldCore& w = coreOf(ctx);
  add_(*this, w, own.begin, own.end);
}

void ToolEffect::addForces(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  const int64_t n = int64_t(w.particles.size());
#pragma omp parallel if (slot.size() > 512)
  {
    const auto [i0, i1] = w.pairBuffer.plan.split.range(omp_get_thread_num(), omp_get_num_threads(), n);
    kernel_(*this, w, i0, i1);
    add_(*this, w, i0, i1);
  }
  afterOwnedForces(w);
}

void ToolEffect::afterOwnedForces(StepContext&) {
  // the tool's wrench, summed in ascending particle id (the candidates' order), on one thread
  Vec3 F = Vec3::Zero(), T = Vec3::Zero();
  for (std::size_t k = 0; k < slot.size(); ++k) {
    F -= Vec3(fx[k], fy[k], fz[k]);
    T += Vec3(gx[k], gy[k], gz[k]);
  }
  lastF_ = F;
  lastT_ = T;
  lastFt_ = rot.transpose() * F;
  lastTt_ = rot.transpose() * T;
}

void ToolEffect::endOfStep(StepContext& ctx) {
  WorldCore& w = coreOf(ctx);
  lastTime_ = w.time;
  // velocity Verlet gives each step's impulse as dt (F_start + F_end) / 2
  const double h = 0.5 * w.dt;
  const Vec3 a[4] = {h * (startF_ + lastF_), h * (startT_ + lastT_), h * (startFt_ + lastFt_),
                     h * (startTt_ + lastTt_)};
  for (int q = 0; q < 4; ++q) {
    meanI_[q] += a[q];
    csvI_[q] += a[q];
  }
  meanTime_ += w.dt;
  csvTime_ += w.dt;
  ++csvSteps_;
  if (report_ && report_->writable() && spec_.report.rate > 0.0) {
    report_->begin();  // (once: the first step replaces an earlier file)
    const int64_t every = std::max<int64_t>(1, std::llround(1.0 / (spec_.report.rate * w.dt)));
    if (csvSteps_ >= every) writeCsvRow(w.time);
  }
}

void ToolEffect::writeCsvRow(double time) {
  // the means since the last row: impulse over time
  Vec3 mean[4];
  for (int q = 0; q < 4; ++q)
    for (int a = 0; a < 3; ++a) mean[q][a] = csvI_[q][a] / csvTime_;
  report_->writeRow(time, refPoint, mean[0], mean[1], mean[2], mean[3]);
  for (Vec3& v : csvI_) v.setZero();
  csvTime_ = 0.0;
  csvSteps_ = 0;
}

ToolWrench ToolEffect::wrench() const {
  ToolWrench r;
  r.time = lastTime_;
  r.point = refPoint;
  r.world.force = lastF_;
  r.world.torque = lastT_;
  r.tool.force = lastFt_;
  r.tool.torque = lastTt_;
  return r;
}

ToolWrench ToolEffect::meanWrench() const {
  ToolWrench r;
  r.time = lastTime_;
  r.point = refPoint;
  if (meanTime_ > 0.0) {
    r.world.force = meanI_[0] / meanTime_;
    r.world.torque = meanI_[1] / meanTime_;
    r.tool.force = meanI_[2] / meanTime_;
    r.tool.torque = meanI_[3] / meanTime_;
  }
  return r;
}

void ToolEffect::resetMean() {
  for (Vec3& v : meanI_) v.setZero();
  meanTime_ = 0.0;
}

std::vector<ToolContactInfo> ToolEffect::contacts() const {
  std::vector<ToolContactInfo> out;
  for (std::size_t k = 0; k < slot.size(); ++k)
    for (int j = 0; j < count[k]; ++j) {
      const std::size_t e = k * K + j;
      ToolContactInfo c;
      c.particle = pid[k];
      c.triangle = ctri[e];
      c.feature = cfeat[e];
      c.point = pose_.position + rot * Vec3(cq[3 * e], cq[3 * e + 1], cq[3 * e + 2]);
      c.normal = Vec3(cn[3 * e], cn[3 * e + 1], cn[3 * e + 2]);
      c.overlap = cover[e];
      c.force = Vec3(cf[3 * e], cf[3 * e + 1], cf[3 * e + 2]);
      out.push_back(c);
    }
  return out;
}

std::vector<TriangleLoad> ToolEffect::triangleLoads() const {
  std::vector<TriangleLoad> out(mesh_->triangles());
  for (std::size_t k = 0; k < slot.size(); ++k)
    for (int j = 0; j < count[k]; ++j) {
      const std::size_t e = k * K + j;
      out[ctri[e]].force -= Vec3(cf[3 * e], cf[3 * e + 1], cf[3 * e + 2]);
    }
  for (std::size_t t = 0; t < out.size(); ++t) {
    const Vec3 n = rot * mesh_->normal[t];
    const double fn = out[t].force.dot(n);
    // pressing into the tool: against the outward normal
    out[t].normal = -fn;
    out[t].shear = (out[t].force - fn * n).norm();
    if (!solid_) out[t].normal = std::fabs(fn);
  }
  return out;
}

// ---------------------------------------------------------------- checkpoint

std::string ToolEffect::saveState() const {
  ByteWriter b;
  auto putPose = [&](const ToolPose& p) {
    putV(b, p.position);
    putQ(b, p.orientation);
    putV(b, p.velocity);
    putV(b, p.angularVelocity);
  };
  b.put<int32_t>(width);
  putPose(pose_);
  b.put(t0_);
  b.put<uint8_t>(uint8_t(drive_));
  putPose(set_);
  b.put(setTime_);
  putV(b, fromX_);
  putV(b, toX_);
  putQ(b, fromQ_);
  putQ(b, toQ_);
  b.put(targetSteps_);
  b.put(targetDone_);
  b.put<uint8_t>(warned_);
  b.put(lastTime_);
  for (const Vec3* v : {&lastF_, &lastT_, &lastFt_, &lastTt_}) putV(b, *v);
  for (const Vec3& v : meanI_) putV(b, v);
  b.put(meanTime_);
  for (const Vec3& v : csvI_) putV(b, v);
  b.put(csvTime_);
  b.put(csvSteps_);
  b.put<uint64_t>(report_ ? report_->bytes() : 0);
  // contact records of particles in contact, by id
  std::vector<int64_t> ids;
  std::vector<int32_t> cnt, tri;
  std::vector<double> q, n, f, ov, h;
  std::vector<int8_t> side, feat;
  for (std::size_t k = 0; k < slot.size(); ++k) {
    if (count[k] == 0) continue;
    ids.push_back(pid[k]);
    cnt.push_back(count[k]);
    q.insert(q.end(), cq.begin() + k * K * 3, cq.begin() + (k + 1) * K * 3);
    n.insert(n.end(), cn.begin() + k * K * 3, cn.begin() + (k + 1) * K * 3);
    f.insert(f.end(), cf.begin() + k * K * 3, cf.begin() + (k + 1) * K * 3);
    ov.insert(ov.end(), cover.begin() + k * K, cover.begin() + (k + 1) * K);
    tri.insert(tri.end(), ctri.begin() + k * K, ctri.begin() + (k + 1) * K);
    side.insert(side.end(), cside.begin() + k * K, cside.begin() + (k + 1) * K);
    feat.insert(feat.end(), cfeat.begin() + k * K, cfeat.begin() + (k + 1) * K);
    h.insert(h.end(), hist.begin() + k * K * width, hist.begin() + (k + 1) * K * width);
  }
  b.putVector(ids);
  b.putVector(cnt);
  b.putVector(q);
  b.putVector(n);
  b.putVector(f);
  b.putVector(ov);
  b.putVector(tri);
  b.putVector(side);
  b.putVector(feat);
  b.putVector(h);
  return b.bytes;
}

bool ToolEffect::restoreState(const std::string& bytes) {
  ByteReader r(bytes.data(), bytes.size());
  auto getPose = [&](ToolPose& p) {
    return getV(r, p.position) && getQ(r, p.orientation) && getV(r, p.velocity) &&
           getV(r, p.angularVelocity);
  };
  int32_t wd = 0;
  uint8_t drive = 0, warned = 0;
  bool ok = r.get(wd) && wd == width && getPose(pose_) && r.get(t0_) && r.get(drive) &&
            getPose(set_) && r.get(setTime_) && getV(r, fromX_) && getV(r, toX_) &&
            getQ(r, fromQ_) && getQ(r, toQ_) && r.get(targetSteps_) && r.get(targetDone_) &&
            r.get(warned) && r.get(lastTime_);
  for (Vec3* v : {&lastF_, &lastT_, &lastFt_, &lastTt_}) ok = ok && getV(r, *v);
  for (Vec3& v : meanI_) ok = ok && getV(r, v);
  ok = ok && r.get(meanTime_);
  for (Vec3& v : csvI_) ok = ok && getV(r, v);
  uint64_t csvBytes = 0;
  ok = ok && r.get(csvTime_) && r.get(csvSteps_) && r.get(csvBytes);
  if (!ok || drive > 2) return false;
  drive_ = Drive(drive);
  warned_ = warned != 0;
  const uint64_t kMax = uint64_t(1) << 36;
  std::vector<int64_t> ids;
  std::vector<int32_t> cnt, tri;
  std::vector<double> q, n, f, ov, h;
  std::vector<int8_t> side, feat;
  ok = r.getVector(ids, kMax) && r.getVector(cnt, kMax) && r.getVector(q, kMax) &&
       r.getVector(n, kMax) && r.getVector(f, kMax) && r.getVector(ov, kMax) &&
       r.getVector(tri, kMax) && r.getVector(side, kMax) && r.getVector(feat, kMax) &&
       r.getVector(h, kMax) && r.remaining() == 0;
  const std::size_t nc = ids.size();
  if (!ok || cnt.size() != nc || q.size() != nc * K * 3 || n.size() != nc * K * 3 ||
      f.size() != nc * K * 3 || ov.size() != nc * K || tri.size() != nc * K ||
      side.size() != nc * K || feat.size() != nc * K || h.size() != nc * K * width)
    return false;
  for (std::size_t k = 0; k < nc; ++k)
    if (cnt[k] < 0 || cnt[k] > K || (k > 0 && ids[k] <= ids[k - 1])) return false;
  for (int32_t t : tri)
    if (t < 0 || t >= int32_t(mesh_->triangles())) return false;
  // the records wait, keyed by id, for the rebuild that follows a load
  slot.assign(nc, -1);
  bySlot.clear();  // (no candidate has a slot before the rebuild)
  pid = ids;
  deep.assign(nc, 0);
  cullC.assign(3 * nc, 0.0);
  cullDist.assign(nc, 0.0);
  count = cnt;
  cq = q;
  cn = n;
  cf = f;
  cover = ov;
  ctri = tri;
  cside = side;
  cfeat = feat;
  hist = h;
  updateFrame();
  // the CSV: cut back to its length at the checkpoint, then appended to
  if (report_ && !report_->resumeAt(csvBytes)) return false;
  return true;
}

}  // namespace dem
