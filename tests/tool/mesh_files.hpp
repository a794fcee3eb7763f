#pragma once
// Mesh files for the tests that read tools from disk: a mesh (scenes/tool_meshes.hpp) written
// as ASCII or binary STL, OBJ or PLY, into a scratch folder of the build.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem/tool.hpp"

namespace dem::test {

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

}  // namespace dem::test
