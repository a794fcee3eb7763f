#pragma once
// Where the programs find the files they use beside their own (the plotting scripts, the
// accuracy studies, the example scenes and meshes): one folder, fixed when the project is
// configured and installed, never guessed from the current folder.
//   - DEM_DATA_DIR in the environment, when set: that folder;
//   - a program that runs from the build folder it was built in: the source tree it was
//     built from (DEM_SOURCE_DIR), wherever that build folder is;
//   - an installed program: its install prefix's share/dem, where `cmake --install` puts
//     tools/*.py, configs/, meshes/ and docs/accuracy_data/. It is found by the path from the
//     prefix's bin/ to it, fixed at configure time (DEM_DATA_FROM_BIN, "../share/dem"), so
//     an install tree works wherever it is put (cmake --install --prefix P, a package).
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace dem::cli {

struct DataDir {
  std::filesystem::path path;
  const char* why;  // how it was chosen, for a message that says where a file was looked for
};

inline DataDir dataDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("DEM_DATA_DIR"); env && *env)
    return {fs::path(env), "DEM_DATA_DIR in the environment"};
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(fs::read_symlink("/proc/self/exe", ec), ec);
  // the folder the build writes the programs into: a program there runs from its build (an
  // install prefix may lie inside the build folder, as the install tests' do, but not there)
  const fs::path built = fs::weakly_canonical(fs::path(DEM_PROGRAMS_BUILD_DIR), ec);
  if (exe.empty() || exe.parent_path() == built)  // (no path of its own: only the source)
    return {fs::path(DEM_SOURCE_DIR), "the source tree"};
  return {(exe.parent_path() / DEM_DATA_FROM_BIN).lexically_normal(), "the install prefix"};
}

// `relative` inside the data folder, and a line that names where it was looked for when it
// is not there (empty when it is)
inline std::filesystem::path dataFile(const std::string& relative, std::string* missing) {
  const DataDir d = dataDir();
  const std::filesystem::path p = d.path / relative;
  std::error_code ec;
  if (missing)
    *missing = std::filesystem::exists(p, ec)
                   ? std::string()
                   : p.string() + " not found (the data folder, from " + d.why +
                         "; DEM_DATA_DIR=FOLDER names another)";
  return p;
}

}  // namespace dem::cli
