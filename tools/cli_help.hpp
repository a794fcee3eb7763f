#pragma once
// The command line every program in tools/ answers alike: --help and -h print its usage on
// stdout and exit 0, --version prints the program, the engine's source commit and the build
// type; a wrong option or a missing value is one line on stderr that names it and points at
// --help, with exit status 2 (bad usage), before anything is read or written.
#include <cstdarg>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "dem/version.hpp"

// set for every program by tools/CMakeLists.txt (dem_add_tool)
#ifndef DEM_PROJECT_VERSION
#define DEM_PROJECT_VERSION "unknown"
#endif
#ifndef DEM_BUILD_TYPE
#define DEM_BUILD_TYPE "unknown"
#endif

namespace dem::cli {

struct Program {
  const char* name;   // as the messages name it: "dem_run"
  std::string usage;  // the --help text: a "usage:" line, then the options, newline-terminated
};

// The answer to --help, -h or --version (printed; the exit status 0), or nullopt for any other
// argument.
inline std::optional<int> standardOption(const Program& p, std::string_view arg) {
  if (arg == "--help" || arg == "-h") {
    std::fputs(p.usage.c_str(), stdout);
    return 0;
  }
  if (arg == "--version") {
    // the source commit is the one results record as "engine_version" (dem/version.hpp)
    std::printf("%s (dem %s) source %s, %s build\n", p.name, DEM_PROJECT_VERSION,
                dem::sourceVersion(), DEM_BUILD_TYPE);
    return 0;
  }
  return std::nullopt;
}

// "<program>: <message> (see <program> --help)" on stderr; returns 2, the bad-usage status.
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
inline int usageError(const Program& p, const char* format, ...) {
  char message[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, sizeof message, format, args);
  va_end(args);
  std::fprintf(stderr, "%s: %s (see %s --help)\n", p.name, message, p.name);
  return 2;
}

inline int unknownOption(const Program& p, std::string_view arg) {
  return usageError(p, "unknown option '%.*s'", int(arg.size()), arg.data());
}

inline int missingValue(const Program& p, std::string_view option) {
  return usageError(p, "%.*s needs a value", int(option.size()), option.data());
}

// An argument that is none of the program's options: its one file (`what`: "scene file"), kept
// in `file`; nullopt then. An unknown option or a second file is a usage error: 2.
inline std::optional<int> fileArgument(const Program& p, const std::string& arg, std::string& file,
                                       const char* what) {
  if (!arg.empty() && arg[0] == '-') return unknownOption(p, arg);
  if (!file.empty())
    return usageError(p, "more than one %s ('%s', '%s')", what, file.c_str(), arg.c_str());
  file = arg;
  return std::nullopt;
}

// A command line without what the program needs (its scene, say): the usage on stderr, 2.
inline int badUsage(const Program& p) {
  std::fputs(p.usage.c_str(), stderr);
  return 2;
}

}  // namespace dem::cli
