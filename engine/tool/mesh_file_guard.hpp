// A look at a mesh file's header before assimp reads it. assimp 5.2's OFF and PLY readers
// allocate as many vertices and faces as the header declares before reading one of them, so
// a corrupt count ("OFF\n8 1233333333333333333 0", found by fuzz/fuzz_mesh_loader) asks for
// tens of GiB and a count that fits in memory can still take the process down. Every element
// takes at least one byte of the file, so a declared count above the file's size is refused
// here with a message, and assimp never sees the file. So is a PLY header without its
// 'end_header' line, which assimp 5.2 reads forever.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace dem {

// Why the file's header cannot be right (names the count and the size, or the missing line),
// or nothing when it is or the file is not OFF or PLY. `path` picks OFF by its extension too,
// since assimp reads an .off file without the OFF keyword.
std::optional<std::string> declaredCountsExceedFile(const std::string& path);

}  // namespace dem
