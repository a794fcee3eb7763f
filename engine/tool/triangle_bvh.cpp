// The tool's triangle tree (triangle_bvh.hpp): median-split build and three queries.
#include "tool/triangle_bvh.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "tool/mesh_contact.hpp"

namespace dem {

namespace {

constexpr int kLeaf = 4;      // triangles per leaf at most
constexpr int kStack = 64;    // a median split of 2^31 triangles is 30 levels deep

// a float not above (below) x, so the stored box contains the double one
float floatDown(double x) {
  float f = float(x);
  if (double(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float floatUp(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

double distance2(const std::vector<Vec3>& v, const std::array<int32_t, 3>& t, const Vec3& p) {
  const TrianglePoint q = closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]);
  return (p - q.q).squaredNorm();
}

}  // namespace

void TriangleBvh::build(const std::vector<Vec3>& v,
                        const std::vector<std::array<int32_t, 3>>& tri) {
  nodes_.clear();
  order_.resize(tri.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (tri.empty()) return;
  // per triangle: its box and centroid; the pad covers the rounding of the closest point
  std::vector<Vec3> lo(tri.size()), hi(tri.size()), mid(tri.size());
  Vec3 all0 = v[tri[0][0]], all1 = all0;
  for (std::size_t t = 0; t < tri.size(); ++t) {
    lo[t] = hi[t] = v[tri[t][0]];
    for (int k = 1; k < 3; ++k) {
      lo[t] = lo[t].cwiseMin(v[tri[t][k]]);
      hi[t] = hi[t].cwiseMax(v[tri[t][k]]);
    }
    mid[t] = (v[tri[t][0]] + v[tri[t][1]] + v[tri[t][2]]) / 3.0;
    all0 = all0.cwiseMin(lo[t]);
    all1 = all1.cwiseMax(hi[t]);
  }
  const double pad = 1e-9 * std::max((all1 - all0).maxCoeff(), 1e-12);
  nodes_.reserve(2 * (tri.size() / kLeaf + 1));
  // depth first: a node's left child follows it, its right child is linked; a median split
  // keeps the recursion about log2(n / kLeaf) deep
  auto node = [&](auto&& self, int32_t b, int32_t e) -> int32_t {
    Vec3 l = lo[order_[b]], h = hi[order_[b]];
    for (int32_t k = b + 1; k < e; ++k) {
      l = l.cwiseMin(lo[order_[k]]);
      h = h.cwiseMax(hi[order_[k]]);
    }
    Node n{};
    for (int a = 0; a < 3; ++a) {
      n.lo[a] = floatDown(l[a] - pad);
      n.hi[a] = floatUp(h[a] + pad);
    }
    const int32_t idx = int32_t(nodes_.size());
    nodes_.push_back(n);
    if (e - b <= kLeaf) {
      nodes_[idx].link = b;
      nodes_[idx].count = e - b;
      return idx;
    }
    // split at the median centroid along the longest axis of the centroids' box
    Vec3 c0 = mid[order_[b]], c1 = c0;
    for (int32_t k = b + 1; k < e; ++k) {
      c0 = c0.cwiseMin(mid[order_[k]]);
      c1 = c1.cwiseMax(mid[order_[k]]);
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (c1[a] - c0[a] > c1[axis] - c0[axis]) axis = a;
    const int32_t m = b + (e - b) / 2;
    std::nth_element(order_.begin() + b, order_.begin() + m, order_.begin() + e,
                     [&](int32_t x, int32_t y) {
                       return mid[x][axis] < mid[y][axis] || (mid[x][axis] == mid[y][axis] && x < y);
                     });
    self(self, b, m);
    const int32_t right = self(self, m, e);
    nodes_[idx].link = right;
    nodes_[idx].count = 0;
    return idx;
  };
  node(node, 0, int32_t(tri.size()));
}

void TriangleBvh::within(const std::vector<Vec3>& v,
                         const std::vector<std::array<int32_t, 3>>& tri, const Vec3& p,
                         double dist, std::vector<int32_t>& out) const {
  if (nodes_.empty()) return;
  const double r2 = dist * dist;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  for (;;) {
    const Node& nd = nodes_[n];
    if (boxDistance2(nd, p) < r2) {
      if (nd.count == 0) {
        stack[sp++] = nd.link;
        n = n + 1;
        continue;
      }
      for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
        const int32_t t = order_[k];
        if (distance2(v, tri[t], p) < r2) out.push_back(t);
      }
    }
    if (sp == 0) return;
    n = stack[--sp];
  }
}

bool TriangleBvh::anyWithin(const std::vector<Vec3>& v,
                            const std::vector<std::array<int32_t, 3>>& tri, const Vec3& p,
                            double dist) const {
  if (nodes_.empty()) return false;
  const double r2 = dist * dist;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  for (;;) {
    const Node& nd = nodes_[n];
    if (boxDistance2(nd, p) < r2) {
      if (nd.count == 0) {
        stack[sp++] = nd.link;
        n = n + 1;
        continue;
      }
      for (int32_t k = nd.link; k < nd.link + nd.count; ++k)
        if (distance2(v, tri[order_[k]], p) < r2) return true;
    }
    if (sp == 0) return false;
    n = stack[--sp];
  }
}

int32_t TriangleBvh::nearest(const std::vector<Vec3>& v,
                             const std::vector<std::array<int32_t, 3>>& tri,
                             const Vec3& p) const {
  if (nodes_.empty()) return -1;
  double best = std::numeric_limits<double>::infinity();
  int32_t bestTri = -1;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  for (;;) {
    const Node& nd = nodes_[n];
    // a box at exactly the best distance may hold an equal triangle of lower index
    if (boxDistance2(nd, p) <= best) {
      if (nd.count == 0) {
        // the nearer child first, so the best distance shrinks early
        const int32_t a = n + 1, b = nd.link;
        const bool swap = boxDistance2(nodes_[b], p) < boxDistance2(nodes_[a], p);
        stack[sp++] = swap ? a : b;
        n = swap ? b : a;
        continue;
      }
      for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
        const int32_t t = order_[k];
        const double d2 = distance2(v, tri[t], p);
        if (d2 < best || (d2 == best && t < bestTri)) best = d2, bestTri = t;
      }
    }
    if (sp == 0) return bestTri;
    n = stack[--sp];
  }
}

}  // namespace dem
