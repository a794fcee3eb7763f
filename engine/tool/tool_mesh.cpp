// Mesh welding, repair, adjacency and the triangle grid (tool_mesh.hpp).
#include "tool/tool_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace dem {

std::string MeshReport::text() const {
  std::ostringstream s;
  s << "read " << inputTriangles << " triangles, " << inputVertices << " vertices; welded to "
    << weldedVertices << " vertices\n";
  if (nonTriangles) s << "dropped " << nonTriangles << " point/line primitives\n";
  if (degenerate) s << "repaired: dropped " << degenerate << " degenerate (zero-area) triangles\n";
  if (duplicate) s << "repaired: dropped " << duplicate << " duplicate triangles\n";
  if (flipped)
    s << "repaired: inconsistent winding, re-wound " << flipped << " triangles\n";
  if (!orientable) s << "warning: the surface is not orientable; winding left as read\n";
  if (turnedOutward) s << "repaired: closed mesh was wound inward, turned outward\n";
  if (nonManifoldEdges) s << "warning: " << nonManifoldEdges << " non-manifold edges\n";
  if (boundaryEdges) s << "open boundary: " << boundaryEdges << " edges\n";
  s << components << " component(s), " << (closed ? "closed (solid)" : "open (two-sided shell)")
    << "; edges " << convexEdges << " convex, " << flatEdges << " flat, " << concaveEdges
    << " concave\n";
  return s.str();
}

// ---------------------------------------------------------------- grid

void TriangleGrid::build(const std::vector<Vec3>& v,
                         const std::vector<std::array<int32_t, 3>>& tri, const Aabb& bounds,
                         double cell) {
  const Vec3 size = bounds.size();
  // keep the grid at most ~2e6 cells whatever the requested cell size
  double h = cell;
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor(size[a] / h) + 1.0;
    if (cells <= 2e6) break;
    h *= 1.25;
  }
  h_ = h;
  origin_ = bounds.lo;
  for (int a = 0; a < 3; ++a) n_[a] = int(std::floor(size[a] / h)) + 1;
  const std::size_t nc = std::size_t(n_[0]) * n_[1] * n_[2];
  auto cellRange = [&](const Vec3& lo, const Vec3& hi, int* c0, int* c1) {
    for (int a = 0; a < 3; ++a) {
      c0[a] = std::clamp(int(std::floor((lo[a] - origin_[a]) / h_)), 0, n_[a] - 1);
      c1[a] = std::clamp(int(std::floor((hi[a] - origin_[a]) / h_)), 0, n_[a] - 1);
    }
  };
  // counting sort of (cell, triangle) by cell
  std::vector<int32_t> count(nc + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      start_.assign(nc + 1, 0);
      for (std::size_t c = 0; c < nc; ++c) start_[c + 1] = start_[c] + count[c];
      tris_.assign(start_[nc], 0);
      std::fill(count.begin(), count.end(), 0);
    }
    for (std::size_t t = 0; t < tri.size(); ++t) {
      Vec3 lo = v[tri[t][0]], hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(v[tri[t][k]]);
        hi = hi.cwiseMax(v[tri[t][k]]);
      }
      int c0[3], c1[3];
      cellRange(lo, hi, c0, c1);
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x) {
            const std::size_t c = (std::size_t(z) * n_[1] + y) * n_[0] + x;
            if (pass == 0) ++count[c];
            else tris_[start_[c] + count[c]++] = int32_t(t);
          }
    }
  }
}

void TriangleGrid::query(const Vec3& lo, const Vec3& hi, std::vector<int32_t>& out) const {
  int c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((lo[a] - origin_[a]) / h_);
    const double u = std::floor((hi[a] - origin_[a]) / h_);
    if (u < 0.0 || l > n_[a] - 1) return;  // outside the grid: no triangle there
    c0[a] = int(std::max(l, 0.0));
    c1[a] = int(std::min(u, double(n_[a] - 1)));
  }
  for (int z = c0[2]; z <= c1[2]; ++z)
    for (int y = c0[1]; y <= c1[1]; ++y)
      for (int x = c0[0]; x <= c1[0]; ++x) {
        const std::size_t c = (std::size_t(z) * n_[1] + y) * n_[0] + x;
        out.insert(out.end(), tris_.begin() + start_[c], tris_.begin() + start_[c + 1]);
      }
}

// ---------------------------------------------------------------- winding number

double ToolMesh::windingNumber(const Vec3& p) const {
  // sum of signed solid angles, Van Oosterom & Strackee (1983)
  double sum = 0.0;
  for (const auto& t : tri) {
    const Vec3 a = v[t[0]] - p, b = v[t[1]] - p, c = v[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(det, den);
  }
  return sum / (4.0 * M_PI);
}

// ---------------------------------------------------------------- build

namespace {

struct EdgeRef {
  int32_t a, b;  // sorted vertex pair
  int32_t tri;
  int8_t local;
};

// triangle t uses the directed edge (u -> w)?
bool hasDirected(const std::array<int32_t, 3>& t, int32_t u, int32_t w) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == u && t[(k + 1) % 3] == w) return true;
  return false;
}

}  // namespace

Result<ToolMesh> buildToolMesh(const std::vector<Vec3>& vin,
                               const std::vector<std::array<int32_t, 3>>& tin,
                               const std::string& source, std::size_t nonTriangles) {
  ToolMesh m;
  m.source = source;
  MeshReport& rep = m.report;
  rep.inputTriangles = tin.size();
  rep.inputVertices = vin.size();
  rep.nonTriangles = nonTriangles;
  if (tin.empty())
    return Error{source + ": the mesh has no triangles (empty mesh); expected a surface mesh"};
  for (const auto& t : tin)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= int32_t(vin.size()))
        return Error{source + ": a triangle refers to vertex " + std::to_string(t[k]) +
                     " of " + std::to_string(vin.size())};
  for (const Vec3& p : vin)
    if (!p.allFinite()) return Error{source + ": a vertex has a non-finite coordinate"};

  // weld identical and near-identical positions (assimp may leave per-facet copies; code-built
  // meshes too; exporters leave copies a rounding apart). Unwelded copies would split an edge
  // into two open edges, and a particle on that crack would get one contact from each side:
  // twice the stiffness. Tolerance 1e-9 of the bounding-box diagonal (far below any feature),
  // found through a hash of cells of that size and their 26 neighbours; the first copy wins.
  std::vector<int32_t> remap(vin.size());
  {
    Vec3 lo = vin.empty() ? Vec3::Zero() : vin[0], hi = lo;
    for (const Vec3& p : vin) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double tol = 1e-9 * (hi - lo).norm();
    auto cellOf = [&](const Vec3& p, int a) {
      return tol > 0.0 ? int64_t(std::floor((p[a] - lo[a]) / tol)) : int64_t(0);
    };
    struct KeyHash {
      std::size_t operator()(const std::array<int64_t, 3>& k) const {
        return std::size_t(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
      }
    };
    std::unordered_map<std::array<int64_t, 3>, int32_t, KeyHash> head;  // cell -> first vertex
    head.reserve(vin.size());
    std::vector<int32_t> next;  // welded vertex -> next welded vertex in its cell
    for (std::size_t i = 0; i < vin.size(); ++i) {
      const Vec3& p = vin[i];
      const std::array<int64_t, 3> c = {cellOf(p, 0), cellOf(p, 1), cellOf(p, 2)};
      int32_t found = -1;
      for (int dz = -1; dz <= 1 && found < 0; ++dz)
        for (int dy = -1; dy <= 1 && found < 0; ++dy)
          for (int dx = -1; dx <= 1 && found < 0; ++dx) {
            if (tol == 0.0 && (dx || dy || dz)) continue;
            auto it = head.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == head.end()) continue;
            for (int32_t k = it->second; k >= 0 && found < 0; k = next[k])
              if ((m.v[k] - p).cwiseAbs().maxCoeff() <= tol) found = k;
          }
      if (found < 0) {
        found = int32_t(m.v.size());
        m.v.push_back(p);
        auto [it, fresh] = head.emplace(c, found);
        next.push_back(fresh ? -1 : it->second);
        if (!fresh) it->second = found;
      }
      remap[i] = found;
    }
  }
  rep.weldedVertices = m.v.size();

  // drop degenerate triangles (repeated vertex or zero area, relative to the longest edge)
  std::vector<std::array<int32_t, 3>> tris;
  tris.reserve(tin.size());
  for (const auto& t0 : tin) {
    const std::array<int32_t, 3> t = {remap[t0[0]], remap[t0[1]], remap[t0[2]]};
    const Vec3 e0 = m.v[t[1]] - m.v[t[0]], e1 = m.v[t[2]] - m.v[t[0]], e2 = m.v[t[2]] - m.v[t[1]];
    const double l2 = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
    const double area2 = e0.cross(e1).norm();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area2 > 1e-10 * l2)) {
      ++rep.degenerate;
      continue;
    }
    tris.push_back(t);
  }
  if (tris.empty())
    return Error{source + ": all " + std::to_string(tin.size()) +
                 " triangles are degenerate (zero area); expected a surface mesh"};
  // drop duplicates (same three vertices, either winding): keep the first
  {
    std::vector<std::pair<std::array<int32_t, 3>, int32_t>> keys;
    keys.reserve(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
      auto k = tris[i];
      std::sort(k.begin(), k.end());
      keys.emplace_back(k, int32_t(i));
    }
    std::sort(keys.begin(), keys.end());
    std::vector<char> drop(tris.size(), 0);
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].first == keys[i - 1].first) drop[keys[i].second] = 1;
    std::vector<std::array<int32_t, 3>> kept;
    for (std::size_t i = 0; i < tris.size(); ++i)
      if (!drop[i]) kept.push_back(tris[i]);
    rep.duplicate = tris.size() - kept.size();
    tris.swap(kept);
  }
  // drop unreferenced vertices, keeping order
  {
    std::vector<int32_t> used(m.v.size(), -1);
    std::vector<Vec3> nv;
    for (auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        if (used[t[k]] < 0) {
          used[t[k]] = int32_t(nv.size());
          nv.push_back(m.v[t[k]]);
        }
        t[k] = used[t[k]];
      }
    m.v.swap(nv);
  }
  const int32_t nt = int32_t(tris.size());

  // edges: sorted vertex pairs with the triangles that use them
  std::vector<EdgeRef> refs;
  refs.reserve(3 * nt);
  for (int32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      int32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      refs.push_back({a, b, t, int8_t(k)});
    }
  std::sort(refs.begin(), refs.end(), [](const EdgeRef& x, const EdgeRef& y) {
    return std::tie(x.a, x.b, x.tri) < std::tie(y.a, y.b, y.tri);
  });
  m.triEdge.assign(nt, {-1, -1, -1});
  m.edgeTriStart.push_back(0);
  for (std::size_t i = 0; i < refs.size();) {
    std::size_t j = i;
    const int32_t e = int32_t(m.edgeVert.size());
    while (j < refs.size() && refs[j].a == refs[i].a && refs[j].b == refs[i].b) {
      m.triEdge[refs[j].tri][refs[j].local] = e;
      m.edgeTris.push_back(refs[j].tri);
      ++j;
    }
    m.edgeVert.push_back({refs[i].a, refs[i].b});
    m.edgeTriStart.push_back(int32_t(m.edgeTris.size()));
    i = j;
  }
  const int32_t ne = int32_t(m.edgeVert.size());
  auto edgeCount = [&](int32_t e) { return m.edgeTriStart[e + 1] - m.edgeTriStart[e]; };

  // consistent winding: walk each component over its manifold edges and re-wind neighbours
  // that use a shared edge in the same direction; undo the walk's choice if it flipped the
  // majority (an open sheet's orientation is arbitrary, so change as little as possible)
  std::vector<int32_t> comp(nt, -1);
  std::vector<char> flip(nt, 0);
  int32_t ncomp = 0;
  for (int32_t seed = 0; seed < nt; ++seed) {
    if (comp[seed] >= 0) continue;
    std::vector<int32_t> members{seed}, stack{seed};
    comp[seed] = ncomp;
    while (!stack.empty()) {
      const int32_t t = stack.back();
      stack.pop_back();
      std::array<int32_t, 3> tt = tris[t];
      if (flip[t]) std::swap(tt[1], tt[2]);
      for (int k = 0; k < 3; ++k) {
        const int32_t e = m.triEdge[t][k];
        if (edgeCount(e) != 2) continue;
        const int32_t u = m.edgeTriStart[e];
        const int32_t o = m.edgeTris[u] == t ? m.edgeTris[u + 1] : m.edgeTris[u];
        const int32_t a = tt[k], b = tt[(k + 1) % 3];
        std::array<int32_t, 3> ot = tris[o];
        if (comp[o] < 0) {
          comp[o] = ncomp;
          flip[o] = hasDirected(ot, a, b);  // same direction: o must be re-wound
          members.push_back(o);
          stack.push_back(o);
        } else if (comp[o] == ncomp) {
          if (flip[o]) std::swap(ot[1], ot[2]);
          if (hasDirected(ot, a, b)) rep.orientable = false;
        }
      }
    }
    std::size_t nflip = 0;
    for (int32_t t : members) nflip += flip[t];
    if (2 * nflip > members.size())
      for (int32_t t : members) flip[t] = !flip[t];
    ++ncomp;
  }
  rep.components = std::size_t(ncomp);
  if (rep.orientable) {
    for (int32_t t = 0; t < nt; ++t)
      if (flip[t]) {
        std::swap(tris[t][1], tris[t][2]);
        // local edges 0 (v0 v1) and 2 (v2 v0) swap; edge 1 keeps its place
        std::swap(m.triEdge[t][0], m.triEdge[t][2]);
        ++rep.flipped;
      }
  }
  for (int32_t e = 0; e < ne; ++e) {
    const int32_t c = edgeCount(e);
    rep.boundaryEdges += c == 1;
    rep.nonManifoldEdges += c > 2;
  }
  m.closed = rep.orientable && rep.boundaryEdges == 0 && rep.nonManifoldEdges == 0;
  // a closed mesh must be wound outward: positive signed volume, per component
  if (m.closed) {
    std::vector<double> vol(ncomp, 0.0);
    for (int32_t t = 0; t < nt; ++t)
      vol[comp[t]] += m.v[tris[t][0]].dot(m.v[tris[t][1]].cross(m.v[tris[t][2]]));
    for (int32_t t = 0; t < nt; ++t)
      if (vol[comp[t]] < 0.0) {
        std::swap(tris[t][1], tris[t][2]);
        std::swap(m.triEdge[t][0], m.triEdge[t][2]);
        rep.turnedOutward = true;
      }
  }
  rep.closed = m.closed;
  m.tri = std::move(tris);

  // normals
  m.normal.resize(nt);
  for (int32_t t = 0; t < nt; ++t)
    m.normal[t] =
        (m.v[m.tri[t][1]] - m.v[m.tri[t][0]]).cross(m.v[m.tri[t][2]] - m.v[m.tri[t][0]]).normalized();

  // edge kinds and side normals: convex when the neighbour bends away from the normal side
  m.edgeKind.resize(ne);
  m.edgeNormal.resize(ne);
  for (int32_t e = 0; e < ne; ++e) {
    const int32_t c = edgeCount(e);
    const int32_t t0 = m.edgeTris[m.edgeTriStart[e]];
    Vec3 sum = Vec3::Zero();
    for (int32_t u = m.edgeTriStart[e]; u < m.edgeTriStart[e + 1]; ++u) sum += m.normal[m.edgeTris[u]];
    m.edgeNormal[e] = sum.norm() > 1e-12 ? Vec3(sum.normalized()) : m.normal[t0];
    if (c == 1) {
      m.edgeKind[e] = EdgeKind::Boundary;
    } else if (c > 2 || !rep.orientable) {
      m.edgeKind[e] = EdgeKind::NonManifold;
    } else {
      const int32_t t1 = m.edgeTris[m.edgeTriStart[e] + 1];
      int32_t opp = -1;
      for (int k = 0; k < 3; ++k)
        if (m.tri[t1][k] != m.edgeVert[e][0] && m.tri[t1][k] != m.edgeVert[e][1]) opp = m.tri[t1][k];
      const Vec3 d = m.v[opp] - m.v[m.edgeVert[e][0]];
      const double h = d.dot(m.normal[t0]);
      if (std::fabs(h) <= 1e-9 * d.norm()) m.edgeKind[e] = EdgeKind::Flat, ++rep.flatEdges;
      else if (h < 0.0) m.edgeKind[e] = EdgeKind::Convex, ++rep.convexEdges;
      else m.edgeKind[e] = EdgeKind::Concave, ++rep.concaveEdges;
    }
  }

  // vertex -> triangles, angle-weighted pseudo-normals, boundary flags
  const int32_t nv = int32_t(m.v.size());
  m.vertTriStart.assign(nv + 1, 0);
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) ++m.vertTriStart[t[k] + 1];
  for (int32_t i = 0; i < nv; ++i) m.vertTriStart[i + 1] += m.vertTriStart[i];
  m.vertTris.assign(m.vertTriStart[nv], 0);
  {
    std::vector<int32_t> fill(m.vertTriStart.begin(), m.vertTriStart.end() - 1);
    for (int32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) m.vertTris[fill[m.tri[t][k]]++] = t;
  }
  m.vertNormal.assign(nv, Vec3::Zero());
  for (int32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.v[m.tri[t][k]];
      const Vec3 a = (m.v[m.tri[t][(k + 1) % 3]] - p).normalized();
      const Vec3 b = (m.v[m.tri[t][(k + 2) % 3]] - p).normalized();
      const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
      m.vertNormal[m.tri[t][k]] += angle * m.normal[t];
    }
  for (int32_t i = 0; i < nv; ++i) {
    const double l = m.vertNormal[i].norm();
    m.vertNormal[i] = l > 1e-12 ? Vec3(m.vertNormal[i] / l) : m.normal[m.vertTris[m.vertTriStart[i]]];
  }
  m.vertBoundary.assign(nv, 0);
  for (int32_t e = 0; e < ne; ++e)
    if (m.edgeOpen(e)) m.vertBoundary[m.edgeVert[e][0]] = m.vertBoundary[m.edgeVert[e][1]] = 1;

  // bounds and rotation lever
  m.bounds.lo = m.bounds.hi = m.v[0];
  for (const Vec3& p : m.v) {
    m.bounds.lo = m.bounds.lo.cwiseMin(p);
    m.bounds.hi = m.bounds.hi.cwiseMax(p);
    m.maxRadius = std::max(m.maxRadius, p.norm());
  }
  // the tree the contact queries (once per mesh: every World of a model shares it)
  m.bvh.build(m.v, m.tri);
  return m;
}

}  // namespace dem
