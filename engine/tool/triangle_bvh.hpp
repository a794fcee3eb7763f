#pragma once
// A bounding volume hierarchy over a tool's triangles, in the tool frame: a binary tree of
// axis-aligned boxes, split at the median centroid along the longest axis, four triangles or
// fewer per leaf. It answers the questions the tool contact asks, in O(log n) for a sphere
// near a surface of n triangles, instead of O(triangles within the skin):
//  - within: every triangle closer than a distance (the narrow phase's hits, each step);
//  - distance2Below, withinAndDistance2: how close the nearest triangle is, looked for within
//    a distance (the cull at a rebuild, and a candidate's distance reference);
//  - nearest, insideByRay: the nearest triangle, inside or outside (a particle wholly inside
//    a solid).
// Distances are the exact closest-point distances of mesh_contact.hpp (Ericson §5.1.5), the
// same expressions on the same coordinates (copied in leaf order) as the narrow phase's, so a
// query finds exactly the triangles a scan over every triangle would. Boxes are floats
// rounded outward and padded by 1e-9 of the mesh's extent (leaves also keep a slab and a
// cylinder, padded alike), so no bound excludes a triangle the exact test would keep.
// Our own rather than FCL's: FCL 0.7 answers a sphere-mesh query only through collide(), which
// returns each hit once per triangle with duplicates and no face/edge/vertex, has no query that
// lists the triangles within a distance, and measured 6 us per sphere on an 80-triangle sphere
// and 1.2 ms on a 1.3e6-triangle one, against 0.6 and 13 us for this tree with cold caches
// (bench/tool_tessellation_bench.cpp, docs/tools.md). Immutable once built; queries are
// read-only and thread-safe, and allocate nothing but the caller's vector's growth.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "dem/math.hpp"

namespace dem {

class TriangleBvh {
 public:
  // Builds the tree over `tri` (indices into `v`). Deterministic: the same mesh gives the same
  // tree on every platform (ties in the split broken by triangle index).
  void build(const std::vector<Vec3>& v, const std::vector<std::array<int32_t, 3>>& tri);
  bool built() const { return !nodes_.empty(); }
  std::size_t nodes() const { return nodes_.size(); }
  std::size_t bytes() const {
    return nodes_.size() * sizeof(Node) + order_.size() * sizeof(int32_t) +
           corners_.size() * sizeof(double) + shape_.size() * sizeof(float);
  }

  // Appends to `out` every triangle whose closest point to p is closer than `dist`
  // (|p - q|^2 < dist^2), in the tree's order (callers sort when order matters).
  void within(const Vec3& p, double dist, std::vector<int32_t>& out) const;
  // within(p, dist, out) and the distance to the mesh looked for within `reach` (>= dist) in
  // the same walk: returns min(reach^2, the smallest |p - q|^2).
  double withinAndDistance2(const Vec3& p, double dist, double reach,
                            std::vector<int32_t>& out) const;
  // The smallest |p - q|^2 over the triangles when it is below `bound2`, else bound2: the
  // distance to the mesh, looked for only within sqrt(bound2) (so a far point costs little).
  // Some triangle is closer than d exactly when the result is below d^2.
  double distance2Below(const Vec3& p, double bound2) const;
  // The triangle nearest p: the smallest |p - q|^2, the lowest index among equal ones (what a
  // scan in ascending index with a strict < keeps); -1 for an empty tree. Costs more than the
  // others far from a curved surface (every box within the distance is opened).
  int32_t nearest(const Vec3& p) const;
  // Inside a closed, consistently wound mesh, by the parity of a ray's crossings: 1 inside,
  // 0 outside, -1 when the ray passes too near an edge, a vertex or a face's plane to tell
  // (the caller then asks the nearest feature's side). O(log n) nodes.
  int insideByRay(const Vec3& p) const;

 private:
  // 32 bytes. Inner node (count 0): its two children are nodes_[link] and nodes_[link + 1],
  // side by side, so one fetch brings both boxes. Leaf (count > 0): its triangles are
  // order_[link, link + count), their corners corners_[9 link, 9 (link + count)).
  struct Node {
    float lo[3];
    int32_t link;
    float hi[3];
    int32_t count;
  };
  static double boxDistance2(const Node& n, const Vec3& p) {
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double e = std::max(std::max(double(n.lo[a]) - p[a], p[a] - double(n.hi[a])), 0.0);
      d2 += e * e;
    }
    return d2;
  }
  // |p - q|^2 to the closest point of leaf slot k's triangle
  double distance2(int32_t k, const Vec3& p) const;
  // A lower bound of |p - q|^2 over leaf `node`'s triangles, tighter than its box on a
  // curved surface: a leaf lies in the slab of its mean normal between its vertices'
  // offsets and in the cylinder of its lateral extent about that normal, and the distance to
  // their intersection is sqrt(gap along the normal^2 + gap across it^2). (An axis-aligned box
  // of a tilted patch stands off the surface by the patch's size, and lets every leaf within
  // that of a sphere's reach be opened: on a fine mesh, several times the triangles a
  // contact's footprint holds.)
  double leafBound2(int32_t node, const Vec3& p) const;

  std::vector<Node> nodes_;
  std::vector<int32_t> order_;    // triangles in leaf order
  std::vector<double> corners_;   // their corners in leaf order, 9 per triangle: a leaf's
                                  // triangles are tested without a lookup into the mesh
  std::vector<float> shape_;      // per node (leaves only): normal (3), offsets along it
                                  // (2), lateral centre (3) and radius (1), padded outward
};

}  // namespace dem
