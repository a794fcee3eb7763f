#pragma once
// Tool meshes built in code: a box, a tessellated plane, a concave corner.
#include "dem/math.hpp"
#include "dem/tool.hpp"

namespace dem::scenes {

// Axis-aligned box [lo, hi], 12 outward triangles (the tool tests' blocks and plates, the
// hard tool and guard tests, fused_steps_test's pressing plate, fields_test's blade).
ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi);

// The square [x0, x1] x [y0, y1] at z = 0, normal +z, nx * ny quads of 2 triangles each (the
// tool tests' floors and sheets, rampingSheet, the hard tests' sheets and mesh files).
ToolMeshData planeMesh(double x0, double x1, double y0, double y1, int nx, int ny);

// A concave 90-degree corner: floor z = 0 (x in [0, L]) and wall x = 0 (z in [0, L]), both
// over y in [-L, L], normals +z and +x, an open sheet (tool_contact_test, tool_mesh_test).
ToolMeshData cornerMesh(double L);

}  // namespace dem::scenes
