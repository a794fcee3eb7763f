// The tool's triangle tree (triangle_bvh.hpp): median-split build and its queries.
#include "tool/triangle_bvh.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "tool/mesh_contact.hpp"

namespace dem {

namespace {

constexpr int kLeaf = 4;    // triangles per leaf at most
constexpr int kStack = 64;  // a median split of 2^31 triangles is 30 levels deep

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

// a fixed direction in no plane or line a mesh is likely to be built along
const Vec3 kRay = Vec3(0.5773502691896257, 0.5800276898, 0.5745).normalized();

}  // namespace

void TriangleBvh::build(const std::vector<Vec3>& v,
                        const std::vector<std::array<int32_t, 3>>& tri) {
  nodes_.clear();
  corners_.clear();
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
  auto boxOf = [&](int32_t b, int32_t e) {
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
    return n;
  };
  nodes_.reserve(2 * (tri.size() / kLeaf + 1));
  nodes_.push_back(boxOf(0, int32_t(tri.size())));
  // node idx holds order_[b, e): a leaf, or split at the median centroid along the longest
  // axis of the centroids' box into two children stored side by side; the recursion is about
  // log2(n / kLeaf) deep
  auto split = [&](auto&& self, int32_t idx, int32_t b, int32_t e) -> void {
    if (e - b <= kLeaf) {
      nodes_[idx].link = b;
      nodes_[idx].count = e - b;
      return;
    }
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
    const int32_t child = int32_t(nodes_.size());
    nodes_.push_back(boxOf(b, m));
    nodes_.push_back(boxOf(m, e));
    nodes_[idx].link = child;
    nodes_[idx].count = 0;
    self(self, child, b, m);
    self(self, child + 1, m, e);
  };
  split(split, 0, 0, int32_t(tri.size()));
  // the corners in leaf order
  corners_.resize(9 * tri.size());
  for (std::size_t k = 0; k < tri.size(); ++k)
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) corners_[9 * k + 3 * c + a] = v[tri[order_[k]][c]][a];
  // the leaves' slabs and cylinders, computed from the stored (float) normal and centre so
  // that the query's arithmetic bounds what was built; padded outward
  shape_.assign(9 * nodes_.size(), 0.0f);
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& nd = nodes_[n];
    if (nd.count == 0) continue;
    Vec3 sum = Vec3::Zero(), mean = Vec3::Zero();
    for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
      const double* c = corners_.data() + 9 * std::size_t(k);
      const Vec3 a(c[0], c[1], c[2]), b(c[3], c[4], c[5]), d(c[6], c[7], c[8]);
      sum += (b - a).cross(d - a);  // area-weighted normal
      mean += (a + b + d) / (3.0 * nd.count);
    }
    float* L = shape_.data() + 9 * n;
    const Vec3 u0 = sum.norm() > 0.0 ? Vec3(sum / sum.norm()) : Vec3::UnitZ();
    for (int a = 0; a < 3; ++a) L[a] = float(u0[a]), L[5 + a] = float(mean[a]);
    const Vec3 nf(L[0], L[1], L[2]), cf(L[5], L[6], L[7]);
    const Vec3 u = nf / nf.norm();
    double o1 = 1e300, o2 = -1e300, rho = 0.0;
    for (int32_t k = nd.link; k < nd.link + nd.count; ++k)
      for (int c = 0; c < 3; ++c) {
        const double* x = corners_.data() + 9 * std::size_t(k) + 3 * c;
        const Vec3 q = Vec3(x[0], x[1], x[2]) - cf;
        const double along = u.dot(q);
        o1 = std::min(o1, along);
        o2 = std::max(o2, along);
        rho = std::max(rho, std::sqrt(std::max(q.squaredNorm() - along * along, 0.0)));
      }
    L[3] = floatDown(o1 - pad);
    L[4] = floatUp(o2 + pad);
    L[8] = floatUp(rho + pad);
  }
}

double TriangleBvh::leafBound2(int32_t node, const Vec3& p) const {
  const float* L = shape_.data() + 9 * std::size_t(node);
  const Vec3 nf(L[0], L[1], L[2]), cf(L[5], L[6], L[7]);
  const Vec3 u = nf / nf.norm();
  const Vec3 q = p - cf;
  const double along = u.dot(q);
  const double gn = std::max(std::max(double(L[3]) - along, along - double(L[4])), 0.0);
  const double lat = std::sqrt(std::max(q.squaredNorm() - along * along, 0.0));
  const double gl = std::max(lat - double(L[8]), 0.0);
  // (1 - 1e-9: the query's own rounding, far inside the padding)
  return (gn * gn + gl * gl) * (1.0 - 1e-9);
}

double TriangleBvh::distance2(int32_t k, const Vec3& p) const {
  const double* c = corners_.data() + 9 * std::size_t(k);
  const TrianglePoint q = closestPointOnTriangle(p, Vec3(c[0], c[1], c[2]), Vec3(c[3], c[4], c[5]),
                                                 Vec3(c[6], c[7], c[8]));
  return (p - q.q).squaredNorm();
}

void TriangleBvh::within(const Vec3& p, double dist, std::vector<int32_t>& out) const {
  if (nodes_.empty()) return;
  const double r2 = dist * dist;
  if (!(boxDistance2(nodes_[0], p) < r2)) return;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  for (;;) {
    const Node& nd = nodes_[n];
    if (nd.count > 0) {
      if (leafBound2(n, p) < r2)
        for (int32_t k = nd.link; k < nd.link + nd.count; ++k)
          if (distance2(k, p) < r2) out.push_back(order_[k]);
    } else {
      const bool a = boxDistance2(nodes_[nd.link], p) < r2;
      const bool b = boxDistance2(nodes_[nd.link + 1], p) < r2;
      if (a || b) {
        if (a && b) stack[sp++] = nd.link + 1;
        n = a ? nd.link : nd.link + 1;
        continue;
      }
    }
    if (sp == 0) return;
    n = stack[--sp];
  }
}

double TriangleBvh::withinAndDistance2(const Vec3& p, double dist, double reach,
                                       std::vector<int32_t>& out) const {
  double best = reach * reach;
  if (nodes_.empty()) return best;
  const double r2 = dist * dist;
  if (!(boxDistance2(nodes_[0], p) < best)) return best;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  for (;;) {
    const Node& nd = nodes_[n];
    if (nd.count > 0) {
      // a box farther than both the hits' distance and the nearest so far holds nothing
      // either answer needs
      if (leafBound2(n, p) < std::max(best, r2))
        for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
          const double d2 = distance2(k, p);
          if (d2 < r2) out.push_back(order_[k]);
          best = std::min(best, d2);
        }
    } else {
      const double lim = std::max(best, r2);
      const bool a = boxDistance2(nodes_[nd.link], p) < lim;
      const bool b = boxDistance2(nodes_[nd.link + 1], p) < lim;
      if (a || b) {
        if (a && b) stack[sp++] = nd.link + 1;
        n = a ? nd.link : nd.link + 1;
        continue;
      }
    }
    if (sp == 0) return best;
    n = stack[--sp];
  }
}

double TriangleBvh::distance2Below(const Vec3& p, double bound2) const {
  if (nodes_.empty()) return bound2;
  double best = bound2;
  struct Entry {
    int32_t node;
    double d2;
  };
  Entry stack[kStack];
  int sp = 0;
  Entry e{0, boxDistance2(nodes_[0], p)};
  for (;;) {
    if (e.d2 < best) {
      const Node& nd = nodes_[e.node];
      if (nd.count > 0) {
        if (leafBound2(e.node, p) < best)
          for (int32_t k = nd.link; k < nd.link + nd.count; ++k) best = std::min(best, distance2(k, p));
      } else {
        // the nearer child first, so the bound shrinks early
        Entry a{nd.link, boxDistance2(nodes_[nd.link], p)};
        Entry b{nd.link + 1, boxDistance2(nodes_[nd.link + 1], p)};
        if (b.d2 < a.d2) std::swap(a, b);
        if (b.d2 < best) stack[sp++] = b;
        e = a;
        continue;
      }
    }
    if (sp == 0) return best;
    e = stack[--sp];
  }
}

int32_t TriangleBvh::nearest(const Vec3& p) const {
  if (nodes_.empty()) return -1;
  double best = std::numeric_limits<double>::infinity();
  int32_t bestTri = -1;
  struct Entry {
    int32_t node;
    double d2;
  };
  Entry stack[kStack];
  int sp = 0;
  Entry e{0, boxDistance2(nodes_[0], p)};
  for (;;) {
    // a box at exactly the best distance may hold an equal triangle of lower index
    if (e.d2 <= best) {
      const Node& nd = nodes_[e.node];
      if (nd.count > 0) {
        if (leafBound2(e.node, p) <= best)
        for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
          const double d2 = distance2(k, p);
          const int32_t t = order_[k];
          if (d2 < best || (d2 == best && t < bestTri)) best = d2, bestTri = t;
        }
      } else {
        // the nearer child first, so the best distance shrinks early
        Entry a{nd.link, boxDistance2(nodes_[nd.link], p)};
        Entry b{nd.link + 1, boxDistance2(nodes_[nd.link + 1], p)};
        if (b.d2 < a.d2) std::swap(a, b);
        stack[sp++] = b;
        e = a;
        continue;
      }
    }
    if (sp == 0) return bestTri;
    e = stack[--sp];
  }
}

int TriangleBvh::insideByRay(const Vec3& p) const {
  if (nodes_.empty()) return 0;
  const Vec3 inv(1.0 / kRay.x(), 1.0 / kRay.y(), 1.0 / kRay.z());
  // the ray p + t kRay, t > 0, against a box (slabs; kRay has no zero component)
  auto hitsBox = [&](const Node& n) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      double u = (double(n.lo[a]) - p[a]) * inv[a], w = (double(n.hi[a]) - p[a]) * inv[a];
      if (u > w) std::swap(u, w);
      t0 = std::max(t0, u);
      t1 = std::min(t1, w);
    }
    return t0 <= t1;
  };
  const double extent = double(nodes_[0].hi[0] - nodes_[0].lo[0]) +
                        double(nodes_[0].hi[1] - nodes_[0].lo[1]) +
                        double(nodes_[0].hi[2] - nodes_[0].lo[2]);
  const double eps = 1e-9;  // barycentric margin, and the plane margin in units of extent
  int crossings = 0;
  int32_t stack[kStack];
  int sp = 0;
  int32_t n = 0;
  if (!hitsBox(nodes_[0])) return 0;
  for (;;) {
    const Node& nd = nodes_[n];
    if (nd.count > 0) {
      // Moller-Trumbore; a crossing near an edge, a vertex or the start cannot be counted
      // for sure, nor a ray nearly in the triangle's plane
      for (int32_t k = nd.link; k < nd.link + nd.count; ++k) {
        const double* c = corners_.data() + 9 * std::size_t(k);
        const Vec3 a(c[0], c[1], c[2]), e1 = Vec3(c[3], c[4], c[5]) - a, e2 = Vec3(c[6], c[7], c[8]) - a;
        const Vec3 h = kRay.cross(e2);
        const double det = e1.dot(h);
        const double scale = e1.norm() * e2.norm();
        if (std::fabs(det) <= eps * scale) {
          // parallel: harmless unless the ray runs in the triangle's plane through it
          const Vec3 nrm = e1.cross(e2);
          if (std::fabs((p - a).dot(nrm)) <= eps * extent * nrm.norm()) return -1;
          continue;
        }
        const double f = 1.0 / det;
        const Vec3 s = p - a;
        const double u = f * s.dot(h);
        const Vec3 q = s.cross(e1);
        const double w = f * kRay.dot(q);
        const double t = f * e2.dot(q);
        if (u < -eps || w < -eps || u + w > 1.0 + eps || t < -eps * extent) continue;  // missed
        if (u <= eps || w <= eps || u + w >= 1.0 - eps || t <= eps * extent) return -1;
        ++crossings;
      }
    } else {
      const bool a = hitsBox(nodes_[nd.link]), b = hitsBox(nodes_[nd.link + 1]);
      if (a || b) {
        if (a && b) stack[sp++] = nd.link + 1;
        n = a ? nd.link : nd.link + 1;
        continue;
      }
    }
    if (sp == 0) return crossings & 1;
    n = stack[--sp];
  }
}

}  // namespace dem
