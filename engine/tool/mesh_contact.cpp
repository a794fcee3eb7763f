// Sphere-mesh contacts, one per feature neighbourhood (mesh_contact.hpp).
#include "tool/mesh_contact.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

namespace {

// Hits one sphere may have. A contact's footprint (radius about sqrt(2 r overlap)) holds this
// many triangles only on a mesh far finer than the particles (1,024 at 0.1 mm triangles is an
// overlap of r/10 on r = 1.5 mm); beyond it hits are dropped, and with them the contact. (At
// 96, a 1.3e6-triangle sphere of 25 mm lost the contacts of overlaps of 1% of r: the particle
// sank into it; bench/tool_tessellation_bench.)
constexpr int kMaxHits = 1024;

// The oriented direction u and signed distance sd of a hit (see the header).
void orient(const ToolMesh& m, const Vec3& c, const MeshHit& h, Vec3& u, double& sd,
            bool& open) {
  const std::array<int32_t, 3>& t = m.tri[h.tri];
  if (h.feature == Feature::Face) {
    u = m.normal[h.tri];
    sd = (c - m.v[t[0]]).dot(u);
    open = false;
    return;
  }
  Vec3 side;
  if (h.feature == Feature::Edge) {
    const int32_t e = m.triEdge[h.tri][h.local];
    side = m.edgeNormal[e];
    open = m.edgeOpen(e);
  } else {
    const int32_t vi = t[h.local];
    side = m.vertNormal[vi];
    open = m.vertBoundary[vi] != 0;
  }
  const Vec3 d = c - h.q;
  const double dist = std::sqrt(h.d2);
  if (dist == 0.0) {  // centre on the edge or vertex itself
    u = side;
    sd = 0.0;
    return;
  }
  const double sg = d.dot(side) >= 0.0 ? 1.0 : -1.0;
  u = (sg / dist) * d;
  sd = sg * dist;
}

// the hit of triangle t, or null; by bisection when the hits are in ascending triangle order
// (the tool's are: its lists are sorted), which keeps many hits from costing n^2
const MeshHit* hitOf(const MeshHit* hits, int n, bool ascending, int32_t t) {
  if (ascending) {
    const MeshHit* h = std::lower_bound(hits, hits + n, t,
                                        [](const MeshHit& a, int32_t b) { return a.tri < b; });
    return h != hits + n && h->tri == t ? h : nullptr;
  }
  for (int k = 0; k < n; ++k)
    if (hits[k].tri == t) return &hits[k];
  return nullptr;
}

}  // namespace

int meshHits(const ToolMesh& m, const Vec3& c, double r, const int32_t* tris, int ntris,
             MeshHit* hits, int maxHits) {
  const double r2 = r * r;
  int n = 0;
  for (int k = 0; k < ntris && n < maxHits; ++k) {
    const int32_t t = tris[k];
    const auto& tv = m.tri[t];
    const TrianglePoint p = closestPointOnTriangle(c, m.v[tv[0]], m.v[tv[1]], m.v[tv[2]]);
    const double d2 = (c - p.q).squaredNorm();
    if (d2 < r2) hits[n++] = {p.q, d2, t, p.feature, p.local};
  }
  return n;
}

int findMeshContacts(const ToolMesh& m, bool solid, const Vec3& c, double r,
                     const int32_t* tris, int ntris, bool deep, MeshContact* out, int maxOut) {
  MeshHit hits[kMaxHits];
  const int nh = meshHits(m, c, r, tris, ntris, hits, kMaxHits);
  if (nh == 0) {
    if (!deep || !solid) return 0;
    // wholly inside a solid? the nearest triangle decides and pushes out
    MeshHit best{Vec3::Zero(), 1e300, -1, Feature::Face, 0};
    for (int k = 0; k < ntris; ++k) {
      const auto& tv = m.tri[tris[k]];
      const TrianglePoint p = closestPointOnTriangle(c, m.v[tv[0]], m.v[tv[1]], m.v[tv[2]]);
      const double d2 = (c - p.q).squaredNorm();
      if (d2 < best.d2) best = {p.q, d2, tris[k], p.feature, p.local};
    }
    if (best.tri < 0 || maxOut < 1) return 0;
    MeshContact& o = out[0];
    orient(m, c, best, o.u, o.sd, o.open);
    if (o.sd >= 0.0) return 0;  // outside after all
    o.q = best.q;
    o.tri = best.tri;
    o.feature = best.feature;
    return 1;
  }
  const double eps2 = 1e-18 * r * r;  // (1e-9 r)^2: coincident points
  bool ascending = true;
  for (int k = 1; k < nh && ascending; ++k) ascending = hits[k - 1].tri < hits[k].tri;
  // step 2: keep the local minima of the distance over the surface
  int keep[kMaxHits];
  int nk = 0;
  for (int k = 0; k < nh; ++k) {
    const MeshHit& h = hits[k];
    bool ok = true;
    if (h.feature == Feature::Edge) {
      const int32_t e = m.triEdge[h.tri][h.local];
      for (int32_t u = m.edgeTriStart[e]; u < m.edgeTriStart[e + 1] && ok; ++u) {
        const int32_t t2 = m.edgeTris[u];
        if (t2 == h.tri) continue;
        const MeshHit* o = hitOf(hits, nh, ascending, t2);
        ok = o && (o->q - h.q).squaredNorm() <= eps2;
      }
    } else if (h.feature == Feature::Vertex) {
      const int32_t vi = m.tri[h.tri][h.local];
      for (int32_t u = m.vertTriStart[vi]; u < m.vertTriStart[vi + 1] && ok; ++u) {
        const int32_t t2 = m.vertTris[u];
        if (t2 == h.tri) continue;
        const MeshHit* o = hitOf(hits, nh, ascending, t2);
        ok = o && (o->q - h.q).squaredNorm() <= eps2;
      }
    }
    if (ok) keep[nk++] = k;
  }
  // step 3: faces before edges before vertices, then by triangle; drop coincident points
  std::sort(keep, keep + nk, [&](int a, int b) {
    if (hits[a].feature != hits[b].feature) return hits[a].feature < hits[b].feature;
    return hits[a].tri < hits[b].tri;
  });
  int n = 0;
  // solids: inside or outside, by the nearest hit's side (pseudo-normal test)
  bool inside = false;
  if (solid) {
    int best = 0;
    for (int k = 1; k < nh; ++k)
      if (hits[k].d2 < hits[best].d2) best = k;
    Vec3 u;
    double sd;
    bool open;
    orient(m, c, hits[best], u, sd, open);
    inside = sd < 0.0;
  }
  for (int a = 0; a < nk && n < maxOut; ++a) {
    const MeshHit& h = hits[keep[a]];
    bool dup = false;
    for (int b = 0; b < n && !dup; ++b) dup = (out[b].q - h.q).squaredNorm() <= eps2;
    if (dup) continue;
    MeshContact& o = out[n];
    orient(m, c, h, o.u, o.sd, o.open);
    // a solid seen from outside: a back-facing hit is the far side of a thin wall
    if (solid && !inside && o.sd < 0.0) continue;
    o.q = h.q;
    o.tri = h.tri;
    o.feature = h.feature;
    ++n;
  }
  return n;
}

}  // namespace dem
