#include "scenes/tool_meshes.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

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

ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi, const std::array<int, 3>& n) {
  ToolMeshData d;
  // grid coordinates: the ends are lo and hi themselves, so shared edges weld exactly
  auto coord = [&](int a, int i) {
    return i == 0 ? lo[a] : i == n[a] ? hi[a] : lo[a] + (hi[a] - lo[a]) * i / n[a];
  };
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      // the face normal to axis a; (u, v) cyclic after a, so e_u x e_v = e_a
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      const int32_t base = int32_t(d.vertices.size());
      for (int j = 0; j <= n[v]; ++j)
        for (int i = 0; i <= n[u]; ++i) {
          Vec3 p;
          p[a] = side ? hi[a] : lo[a];
          p[u] = coord(u, i);
          p[v] = coord(v, j);
          d.vertices.push_back(p);
        }
      auto id = [&](int i, int j) { return base + j * (n[u] + 1) + i; };
      for (int j = 0; j < n[v]; ++j)
        for (int i = 0; i < n[u]; ++i) {
          const int32_t p00 = id(i, j), p10 = id(i + 1, j), p11 = id(i + 1, j + 1), p01 = id(i, j + 1);
          if (side) {  // +a: counter-clockwise seen from outside
            d.triangles.push_back({p00, p10, p11});
            d.triangles.push_back({p00, p11, p01});
          } else {
            d.triangles.push_back({p00, p11, p10});
            d.triangles.push_back({p00, p01, p11});
          }
        }
    }
  return d;
}

ToolMeshData icosphereMesh(double radius, int levels) {
  ToolMeshData d;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double ico[12][3] = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : ico) d.vertices.push_back(Vec3(p[0], p[1], p[2]).normalized());
  d.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    // one midpoint per edge, shared by its two triangles
    std::unordered_map<uint64_t, int32_t> mid;
    mid.reserve(d.triangles.size() * 2);
    auto midpoint = [&](int32_t a, int32_t b) {
      const uint64_t key = a < b ? (uint64_t(a) << 32 | uint32_t(b)) : (uint64_t(b) << 32 | uint32_t(a));
      auto [it, fresh] = mid.emplace(key, int32_t(d.vertices.size()));
      if (fresh) d.vertices.push_back((d.vertices[a] + d.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int32_t, 3>> next;
    next.reserve(d.triangles.size() * 4);
    for (const auto& f : d.triangles) {
      const int32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    d.triangles.swap(next);
  }
  for (Vec3& p : d.vertices) p *= radius;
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
