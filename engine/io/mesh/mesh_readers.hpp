// Readers of our own for PLY and OFF, the two formats whose assimp 5.2 readers a corrupt file
// takes down: they allocate what a header or a list count declares before reading it (57 GB
// for one OFF face count, 15 GB and 96 s for one PLY face of 1e9 indices), read a PLY header
// without its end line forever, and abort on an empty face (all found by
// fuzz/fuzz_mesh_loader). These read every count against the bytes left, so a corrupt file
// is an Error that names it and the line or element. Everything else goes through assimp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/math.hpp"

namespace dem {

// Vertices and triangles as the file has them (polygons fanned from their first vertex; faces
// of one or two vertices counted in nonTriangles and dropped, as assimp does), before
// welding and repair (buildToolMesh).
struct RawMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int32_t, 3>> triangles;
  std::size_t nonTriangles = 0;
};

// Which reader a file is for: PLY by its extension or its first three bytes, OFF by its
// extension or its keyword (an .off file may start with its counts).
bool isPlyFile(const std::string& path, const std::string& head);
bool isOffFile(const std::string& path, const std::string& head);

// Parse the whole file's bytes; `path` names it in errors.
Result<RawMesh> readPly(const std::string& path, const std::string& bytes);
Result<RawMesh> readOff(const std::string& path, const std::string& bytes);

}  // namespace dem
