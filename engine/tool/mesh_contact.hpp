#pragma once
// Sphere-mesh contact geometry in the tool frame: which contacts a sphere (c, r) has with a
// triangle mesh, one per feature neighbourhood.
//
// 1. Every candidate triangle gives its closest point to c (Ericson, Real-Time Collision
//    Detection, 2005, §5.1.5), which also says whether it lies inside the face, on an edge or
//    on a vertex. Triangles closer than r are hits.
// 2. A contact is a local minimum of the distance from c over the whole surface. A face point
//    always is. An edge point is one only if every other triangle on that edge has its own
//    closest point there too (else a neighbour is closer and that neighbour's contact is the
//    real one: the sphere over a box's top face near an edge touches the top face, not the
//    edge). A vertex point likewise needs every triangle around the vertex to agree.
// 3. Points that coincide (within 1e-9 r) are one contact: the shared edge or vertex of a
//    flat tessellation is reported once, whichever triangles report it.
// So a sphere on a tessellated plane has exactly the one contact it has on the plane, a
// convex edge or vertex gives one contact along the closest-point direction, and each face
// of a concave corner keeps its own.
//
// Sides. Each contact has an oriented surface direction u (the face normal, or for an edge
// or vertex the direction c - q turned to the side of the edge's or vertex's pseudo-normal)
// and the signed distance sd of c along it; the geometric side is sign(sd). The contact's
// normal is s u and its overlap r - s sd, where s is the side the particle is kept on:
//  - solid (closed) meshes: s = +1. The particle is inside when the nearest hit says so
//    (pseudo-normal test, Baerentzen & Aanaes 2005); outside, back-facing hits are the far
//    side of a thin wall and are dropped; inside, every hit pushes out.
//  - shells (open meshes): two-sided; the caller keeps each contact's side from when it
//    began (side memory), so a particle pushed past the mid-plane is pushed back to where it
//    came from; at an open boundary the side follows the geometry (a particle may go round
//    a free edge).
#include <cstdint>

#include "dem/math.hpp"
#include "tool/tool_mesh.hpp"

namespace dem {

enum class Feature : uint8_t { Face = 0, Edge = 1, Vertex = 2 };

// Closest point on triangle (a, b, c) to p, Ericson §5.1.5. `local` is the vertex (0, 1, 2)
// or the edge (0: ab, 1: bc, 2: ca) the point lies on.
struct TrianglePoint {
  Vec3 q;
  Feature feature;
  uint8_t local;
};

inline TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::Vertex, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::Vertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, Feature::Edge, 0};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::Vertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, Feature::Edge, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Feature::Edge, 1};
  const double den = 1.0 / (va + vb + vc);
  return {a + ab * (vb * den) + ac * (vc * den), Feature::Face, 0};
}

// One hit of step 1.
struct MeshHit {
  Vec3 q;
  double d2;  // squared distance |c - q|^2
  int32_t tri;
  Feature feature;
  uint8_t local;
};

// One contact after steps 2-3.
struct MeshContact {
  Vec3 q;         // closest point on the tool
  Vec3 u;         // oriented unit direction (see above)
  double sd;      // signed distance of c along u
  int32_t tri;    // the triangle that reported it (lowest index among those that agree)
  Feature feature;
  bool open;      // on an open boundary (shells: the side follows the geometry)
};

// Step 1 alone: every candidate triangle closer than r (what FCL's collide reports, one per
// triangle). Returns the number written (at most maxHits).
int meshHits(const ToolMesh& m, const Vec3& c, double r, const int32_t* tris, int ntris,
             MeshHit* hits, int maxHits);

// Steps 1-3. For solid meshes only the contacts that act are returned (s = +1 for each);
// for shells every contact is returned and the caller chooses s. `deep`: c may be wholly
// inside a solid (farther than r from every triangle); then the nearest triangle pushes
// out. Returns the number of contacts written (at most maxOut).
// `solid`: treat the mesh as a solid (it must be closed); false: a two-sided shell.
int findMeshContacts(const ToolMesh& m, bool solid, const Vec3& c, double r,
                     const int32_t* tris, int ntris, bool deep, MeshContact* out, int maxOut);

}  // namespace dem
