#pragma once
// Little helpers for the engine's files: a 64-bit FNV-1a checksum, atomic file replacement
// and reading a whole file. Buffers of bytes are built and parsed with core/bytes.hpp.
#include <cstdint>
#include <string>

#include "dem/error.hpp"

namespace dem::io {

uint64_t fnv1a64(const char* d, std::size_t n);

// Writes bytes to path through a temporary file in the same folder and a rename, so a reader
// never sees a half-written file and a crash never truncates the previous version.
Status writeFileAtomic(const std::string& path, const std::string& bytes);
Result<std::string> readFile(const std::string& path);

}  // namespace dem::io
