#include "scenes/tool_meshes.hpp"

namespace dem::scenes {

ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi) {
  ToolMeshData d;
  for (int k = 0; k < 8; ++k)
    d.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                            k & 4 ? hi.z() : lo.z());
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    d.triangles.push_back({q[0], q[1], q[2]});
    d.triangles.push_back({q[0], q[2], q[3]});
  }
  return d;
}

ToolMeshData planeMesh(double x0, double x1, double y0, double y1, int nx, int ny) {
  ToolMeshData d;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      d.vertices.emplace_back(x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, 0.0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      d.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      d.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return d;
}

ToolMeshData cornerMesh(double L) {
  ToolMeshData d;
  d.vertices = {{0, -L, 0}, {L, -L, 0}, {L, L, 0}, {0, L, 0}, {0, -L, L}, {0, L, L}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  return d;
}

}  // namespace dem::scenes
