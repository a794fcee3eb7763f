#pragma once
// Tool meshes built in code: a box (plain or finely tessellated), a tessellated plane, a
// concave corner, an icosphere.
#include <array>

#include "dem/math.hpp"
#include "dem/tool.hpp"

namespace dem::scenes {

// Axis-aligned box [lo, hi], 12 outward triangles (the tool tests' blocks and plates, the
// hard tool and guard tests, fused_steps_test's pressing plate, fields_test's blade).
ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi);

// The same box with each face cut into a grid of n[a] x n[b] quads (2 triangles each) along
// its edges' axes: 4 (n0 n1 + n1 n2 + n2 n0) triangles. Vertices on the box's faces, edges
// and corners have exactly the coordinates of boxMesh's (lo and hi themselves), so every face
// lies exactly in the plane of the 12-triangle box's (the tessellation test of
// tool_tessellation_test).
ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi, const std::array<int, 3>& n);

// A sphere of `radius` about the origin: the icosahedron's 20 faces, each split into 4 by its
// edges' midpoints `levels` times (20 * 4^levels triangles), every vertex on the sphere
// (bench/tool_tessellation_bench: the same tool at 80 to 1.3e6 triangles).
ToolMeshData icosphereMesh(double radius, int levels);

// The square [x0, x1] x [y0, y1] at z = 0, normal +z, nx * ny quads of 2 triangles each (the
// tool tests' floors and sheets, rampingSheet, the hard tests' sheets and mesh files).
ToolMeshData planeMesh(double x0, double x1, double y0, double y1, int nx, int ny);

// A concave 90-degree corner: floor z = 0 (x in [0, L]) and wall x = 0 (z in [0, L]), both
// over y in [-L, L], normals +z and +x, an open sheet (tool_contact_test, tool_mesh_test).
ToolMeshData cornerMesh(double L);

}  // namespace dem::scenes
