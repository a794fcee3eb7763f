#pragma once
// ParaView files: particles as a VTK XML UnstructuredGrid (.vtu) of VTK_VERTEX cells with
// point data, triangle meshes with per-triangle cell data, and the .pvd collection that lists
// snapshots with their times. Binary data is either appended raw (smallest, fastest; the
// default) or base64 inline (plain ASCII XML, survives text-only transfers). Every file is
// written atomically (io::writeFileAtomic): a reader never sees a half-written snapshot.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/particle_state.hpp"

namespace dem::output {

enum class VtuEncoding { AppendedRaw, InlineBase64 };

// Builds the XML of a particle snapshot, particles in id order (so files do not depend on
// the engine's slot order). Points are the centres (Float64, m); point data: radius (m),
// velocity (m/s), angular_velocity (rad/s), force (N), id (Int64), material (Int32).
std::string particleVtu(const ParticleState& p, VtuEncoding enc = VtuEncoding::AppendedRaw);
Status writeParticleVtu(const std::string& path, const ParticleState& p,
                        VtuEncoding enc = VtuEncoding::AppendedRaw);

// One per-triangle field of a mesh: components is 1 (scalar) or 3 (vector); values holds
// components doubles per triangle.
struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// A triangle mesh (vertices in m, triangles as vertex index triples) with cell data.
// Errors when an index is out of range or a field has the wrong length.
Result<std::string> triangleMeshVtu(const std::vector<Vec3>& vertices,
                                    const std::vector<std::array<int32_t, 3>>& triangles,
                                    const std::vector<CellField>& cellData,
                                    VtuEncoding enc = VtuEncoding::AppendedRaw);
Status writeTriangleMeshVtu(const std::string& path, const std::vector<Vec3>& vertices,
                            const std::vector<std::array<int32_t, 3>>& triangles,
                            const std::vector<CellField>& cellData,
                            VtuEncoding enc = VtuEncoding::AppendedRaw);

// One snapshot of a .pvd collection: simulated time (s) and the file, relative to the .pvd.
struct PvdEntry {
  double time = 0.0;
  std::string file;
};
std::string pvdCollection(const std::vector<PvdEntry>& entries);
Status writePvd(const std::string& path, const std::vector<PvdEntry>& entries);

// RFC 4648 base64 of bytes (used for inline binary data; exposed for tests).
std::string base64(const std::string& bytes);

}  // namespace dem::output
