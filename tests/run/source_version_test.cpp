// Every result records the build that made it (summary.json "engine_version"): the git commit
// of the source, 12 hex digits, "+dirty" with uncommitted changes ("+unchecked" when git
// could not tell), or "unknown" outside a checkout. A study whose points were run by
// different builds can then be told apart. Checked in every build: the form of this build's
// version and that it is "unknown" exactly when git knows no commit of the source, and the
// generator (cmake/DemSourceVersion.cmake) on a folder outside any checkout, on a fresh
// repository, and on that repository with a changed file.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/version.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = DEM_SOURCE_DIR;

// runs a shell command, returns its exit status and (trimmed) standard output
int run(const std::string& cmd, std::string* out = nullptr) {
  // (this process's own: ctest runs the file's test cases side by side, as do other builds)
  const std::string name = "dem_source_version_test_" + std::to_string(::getpid()) + ".out";
  const fs::path tmp = fs::temp_directory_path() / name;
  const int rc = std::system((cmd + " > " + tmp.string() + " 2>/dev/null").c_str());
  if (out) {
    std::ifstream in(tmp);
    std::stringstream s;
    s << in.rdbuf();
    *out = s.str();
    while (!out->empty() && std::isspace(static_cast<unsigned char>(out->back()))) out->pop_back();
  }
  fs::remove(tmp);
  return rc;
}

bool haveGit() { return run("git --version") == 0; }

// the version the generator writes for the folder src (git looks no higher than its parent)
std::string generated(const fs::path& src) {
  const fs::path out = src.parent_path() / "source_version.cpp";
  fs::remove(out);
  const std::string cmd = "GIT_CEILING_DIRECTORIES=" + src.parent_path().string() + " " +
                          DEM_CMAKE_COMMAND + " -DSRC=" + src.string() + " -DOUT=" +
                          out.string() + " -P " + kSource + "/cmake/DemSourceVersion.cmake";
  REQUIRE(run(cmd) == 0);
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::string key = "return \"";
  const std::size_t at = text.find(key);
  REQUIRE(at != std::string::npos);
  return text.substr(at + key.size(), text.find('"', at + key.size()) - at - key.size());
}

// a 12-digit commit, then nothing, "+dirty" or "+unchecked"
void checkForm(const std::string& v) {
  INFO("version " << v);
  const std::string rev = v.substr(0, v.find('+'));
  const std::string suffix = v.substr(rev.size());
  CHECK((suffix.empty() || suffix == "+dirty" || suffix == "+unchecked"));
  REQUIRE(rev.size() == 12);
  for (char c : rev) CHECK(std::isxdigit(static_cast<unsigned char>(c)));
}

}  // namespace

TEST_CASE("the engine knows the source it was built from: a commit of it, or unknown exactly "
          "when git knows none", "[run][version]") {
  const std::string v = dem::sourceVersion();
  INFO("sourceVersion() = " << v);
  std::string head;
  const bool checkout =
      haveGit() && run("git -C " + kSource + " rev-parse --short=12 HEAD", &head) == 0;
  if (!checkout) {
    // built from a tarball (or where git is missing): then the build could not tell either
    CHECK(v == "unknown");
    return;
  }
  REQUIRE(v != "unknown");
  checkForm(v);
  // the commit is one of this checkout's (HEAD may have moved on since the build)
  const std::string rev = v.substr(0, 12);
  CHECK(run("git -C " + kSource + " cat-file -e " + rev + "^{commit}") == 0);
}

TEST_CASE("the version generator: unknown outside a checkout, the commit in a repository, "
          "+dirty once a tracked file changes", "[run][version]") {
  const fs::path root =
      fs::temp_directory_path() / ("dem_source_version_test_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path plain = root / "plain" / "src";
  fs::create_directories(plain);
  std::ofstream(plain / "a.txt") << "a\n";
  CHECK(generated(plain) == "unknown");
  if (!haveGit()) {
    WARN("git is not installed: the generator's repository cases are not run");
    return;
  }
  const fs::path repo = root / "repo" / "src";
  fs::create_directories(repo);
  std::ofstream(repo / "a.txt") << "a\n";
  const std::string git = "git -C " + repo.string() + " -c user.name=t -c user.email=t@t ";
  REQUIRE(run(git + "init -q") == 0);
  REQUIRE(run(git + "add a.txt") == 0);
  REQUIRE(run(git + "commit -q -m a") == 0);
  std::string head;
  REQUIRE(run(git + "rev-parse --short=12 HEAD", &head) == 0);
  REQUIRE(head.size() == 12);
  CHECK(generated(repo) == head);
  // an untracked file leaves it clean, a changed tracked file makes it dirty
  std::ofstream(repo / "b.txt") << "b\n";
  CHECK(generated(repo) == head);
  std::ofstream(repo / "a.txt") << "changed\n";
  const std::string dirty = generated(repo);
  CHECK(dirty == head + "+dirty");
  checkForm(dirty);
  fs::remove_all(root);
}
