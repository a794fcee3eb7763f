// libFuzzer target: the mesh loader (our PLY and OFF readers or assimp, then welding, repair
// and adjacency). The first byte picks the file extension (so assimp's STL and OBJ readers and
// ours are all reached; an .stl or .obj that starts with "ply" or an OFF keyword reaches ours
// too); the rest is written to a file, since loadToolMesh reads files. A mesh that loads must
// be finite and consistent; anything else must be an Error value with a message.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "io/mesh/mesh_loader.hpp"
#include "tool/tool_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".stl", ".obj", ".ply", ".off"};
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir ? dir : "/tmp") + "/dem_fuzz_mesh_" +
                           std::to_string(::getpid()) + kExt[data[0] % 4];
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  auto m = dem::loadToolMesh(path, 1e-3);
  std::remove(path.c_str());
  if (!m.ok()) {
    if (m.error().message.empty()) __builtin_trap();
    return 0;
  }
  // what loaded is usable by the contact code
  const dem::ToolMesh& t = *m;
  if (t.tri.empty() || t.normal.size() != t.tri.size()) __builtin_trap();
  for (const auto& tr : t.tri)
    for (int k = 0; k < 3; ++k)
      if (tr[k] < 0 || std::size_t(tr[k]) >= t.v.size()) __builtin_trap();
  for (const auto& n : t.normal)
    if (!n.allFinite()) __builtin_trap();
  return 0;
}
