#pragma once
// Helpers for the tool tests: code-built models with a particle and a tool material,
// meshes built in code (box, tessellated plane, concave corner), and mesh files.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"

namespace dem::test {

constexpr double kRho = 2610.0;

inline PairParams toolPair(double kn, double e, double muS, double muR) {
  PairParams p;
  p.kn = kn;
  p.kt = 0.25 * kn;
  p.e = e;
  p.muS = muS;
  p.muR = muR;
  return p;
}

// Materials: 0 glass (particles), 1 steel (walls and tools). Effects as asked.
inline std::shared_ptr<Model> toolModel(bool friction, bool rolling, bool gravity,
                                        double kn = 1e5, double e = 0.9) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", kRho});
  const int s = m->materials.add({"steel", 0.0});
  m->materials.setPair(g, g, toolPair(kn, e, 0.3, 0.03));
  m->materials.setPair(g, s, toolPair(kn, e, 0.3, 0.03));
  m->effects.friction = friction;
  m->effects.rolling = rolling;
  m->effects.rotation = friction || rolling;
  m->effects.gravity = gravity;
  m->gravity = gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  m->timeStep.dt = 1e-6;
  return m;
}

inline double sphereMass(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * kRho; }

// Axis-aligned box [lo, hi], 12 outward triangles.
inline ToolMeshData boxMesh(const Vec3& lo, const Vec3& hi) {
  ToolMeshData d;
  for (int k = 0; k < 8; ++k)
    d.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    d.triangles.push_back({q[0], q[1], q[2]});
    d.triangles.push_back({q[0], q[2], q[3]});
  }
  return d;
}

// The square [x0, x1] x [y0, y1] at z = 0, normal +z, nx * ny quads of 2 triangles each.
inline ToolMeshData planeMesh(double x0, double x1, double y0, double y1, int nx, int ny) {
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

// A concave 90-degree corner: floor z = 0 (x in [0, L]) and wall x = 0 (z in [0, L]),
// both over y in [-L, L], normals +z and +x (open sheet).
inline ToolMeshData cornerMesh(double L) {
  ToolMeshData d;
  d.vertices = {{0, -L, 0}, {L, -L, 0}, {L, L, 0}, {0, L, 0}, {0, -L, L}, {0, L, L}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  return d;
}

inline void writeAsciiStl(const std::string& path, const ToolMeshData& d) {
  std::ofstream o(path);
  o << "solid t\n";
  for (const auto& t : d.triangles) {
    o << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = d.vertices[t[k]];
      o << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    o << "  endloop\n endfacet\n";
  }
  o << "endsolid t\n";
}

inline void writeBinaryStl(const std::string& path, const ToolMeshData& d) {
  std::ofstream o(path, std::ios::binary);
  char header[80] = {};
  o.write(header, 80);
  const uint32_t n = uint32_t(d.triangles.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : d.triangles) {
    float f[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) f[3 + 3 * k + a] = float(d.vertices[t[k]][a]);
    o.write(reinterpret_cast<const char*>(f), sizeof f);
    const uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

inline void writeObj(const std::string& path, const ToolMeshData& d) {
  std::ofstream o(path);
  for (const Vec3& p : d.vertices) o << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : d.triangles) o << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

inline void writePly(const std::string& path, const ToolMeshData& d) {
  std::ofstream o(path);
  o << "ply\nformat ascii 1.0\nelement vertex " << d.vertices.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << d.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : d.vertices) o << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : d.triangles) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

inline std::string scratchDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(DEM_BINARY_DIR) / "tool_test_files" / name;
  std::filesystem::create_directories(p);
  return p.string();
}

inline ToolSpec toolSpecFrom(const ToolMeshData& d, int material = 1) {
  ToolSpec s;
  s.meshData = d;
  s.material = material;
  return s;
}

// A 40 x 40 mm blade-like sheet tilted 0.2 rad about x, ramping to (0.05, 0, 0.02) m/s in
// 2 ms: the moving tool of the small poured scenes (tool_force_test, tool_report_test).
inline ToolSpec rampingSheet() {
  ToolSpec a = toolSpecFrom(planeMesh(-0.02, 0.02, -0.02, 0.02, 8, 8));
  a.name = "sheet";
  a.orientation = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  a.motion.kind = ToolMotionSpec::Kind::Ramp;
  a.motion.velocity = Vec3(0.05, 0, 0.02);
  a.motion.accelTime = 0.002;
  return a;
}

}  // namespace dem::test
