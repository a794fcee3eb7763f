#pragma once
// A tool's mesh file, read and built into the tool's ToolMesh (tool/tool_mesh.hpp, the type io
// produces; tool itself reads no files).
#include <string>

#include "dem/error.hpp"
#include "tool/tool_mesh.hpp"

namespace dem {

// Reads a mesh file (PLY and OFF by our readers, mesh_readers.hpp; any other format assimp
// reads through assimp), scales it to metres and builds it (buildToolMesh).
Result<ToolMesh> loadToolMesh(const std::string& path, double scale);

}  // namespace dem
