#pragma once
// A tool's triangle mesh after welding and repair, with the adjacency the contact needs:
// triangle -> edges, edge -> triangles, vertex -> triangles, per-edge convexity, and the
// angle-weighted pseudo-normals of edges and vertices (Baerentzen & Aanaes, IEEE TVCG 11,
// 243, 2005) that tell which side of the surface a point lies on. Immutable once built;
// read-only queries are thread-safe. Coordinates in metres, in the tool frame.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/tool.hpp"
#include "tool/triangle_bvh.hpp"

namespace dem {

enum class EdgeKind : uint8_t { Convex, Flat, Concave, Boundary, NonManifold };

// What loading found and what it repaired.
struct MeshReport {
  std::size_t inputTriangles = 0, inputVertices = 0;
  std::size_t weldedVertices = 0;      // vertices after joining identical positions
  std::size_t nonTriangles = 0;        // points/lines dropped
  std::size_t degenerate = 0;          // zero-area triangles dropped
  std::size_t duplicate = 0;           // repeated triangles dropped
  std::size_t boundaryEdges = 0, nonManifoldEdges = 0;
  std::size_t flipped = 0;             // triangles re-wound for consistent winding
  bool orientable = true;              // false: winding cannot be made consistent
  bool closed = false;                 // watertight and consistently wound
  bool turnedOutward = false;          // closed mesh wound inward, flipped to outward normals
  std::size_t convexEdges = 0, flatEdges = 0, concaveEdges = 0;
  std::size_t components = 0;
  std::string text() const;            // readable lines
};

class TriangleGrid {
 public:
  // Bins every triangle's bounding box into cells of size `cell` over the mesh bounds.
  void build(const std::vector<Vec3>& v, const std::vector<std::array<int32_t, 3>>& tri,
             const Aabb& bounds, double cell);
  bool built() const { return h_ > 0.0; }
  double cell() const { return h_; }
  // Appends the triangles of every cell overlapping [lo, hi] (may repeat a triangle).
  void query(const Vec3& lo, const Vec3& hi, std::vector<int32_t>& out) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double h_ = 0.0;
  int n_[3] = {0, 0, 0};
  std::vector<int32_t> start_, tris_;
};

struct ToolMesh {
  std::string source;                          // file name or "<code>", for messages
  std::vector<Vec3> v;                         // vertices
  std::vector<std::array<int32_t, 3>> tri;     // counter-clockwise seen from the normal side
  std::vector<Vec3> normal;                    // unit triangle normals
  std::vector<std::array<int32_t, 3>> triEdge; // edge of local edge k = (v[k], v[k+1])
  std::vector<std::array<int32_t, 2>> edgeVert;
  std::vector<int32_t> edgeTriStart, edgeTris; // CSR: triangles on each edge
  std::vector<EdgeKind> edgeKind;
  std::vector<Vec3> edgeNormal;                // normalised sum of the adjacent face normals
  std::vector<int32_t> vertTriStart, vertTris; // CSR: triangles around each vertex
  std::vector<Vec3> vertNormal;                // angle-weighted pseudo-normal
  std::vector<uint8_t> vertBoundary;           // on a boundary or non-manifold edge
  bool closed = false;
  Aabb bounds;
  double maxRadius = 0.0;                      // largest |vertex|: rotation lever
  TriangleBvh bvh;                             // over tri (buildToolMesh builds it)
  MeshReport report;

  std::size_t triangles() const { return tri.size(); }
  bool edgeOpen(int32_t e) const {
    return edgeKind[e] == EdgeKind::Boundary || edgeKind[e] == EdgeKind::NonManifold;
  }
  // Generalised winding number of p (Jacobson et al. 2013): 1 inside a closed outward mesh,
  // 0 outside. O(triangles): the cull uses it only for a solid that is not a closed manifold
  // (ToolEffect::onRebuild; a closed one asks its nearest feature, through the tree).
  double windingNumber(const Vec3& p) const;
};

// Welds identical positions, drops non-triangles, degenerate and duplicate triangles, makes
// the winding consistent (outward on a closed mesh) and builds the adjacency. Errors name
// `source`: no triangles, or only degenerate ones.
Result<ToolMesh> buildToolMesh(const std::vector<Vec3>& vertices,
                               const std::vector<std::array<int32_t, 3>>& triangles,
                               const std::string& source, std::size_t nonTriangles = 0);
// (Reading a mesh file into one: loadToolMesh, io/mesh/mesh_loader.hpp.)

}  // namespace dem
