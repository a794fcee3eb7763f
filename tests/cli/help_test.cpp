// Every program in tools/ answers the command line users expect (tools/cli_help.hpp): --help
// and -h print its usage on stdout, listing each option it takes, and exit 0, also after its
// scene or mode; --version prints the program, the engine's source commit and the build type;
// a wrong option is one line on stderr naming it and pointing at --help, exit 2. Each script
// in tools/ answers --help and -h with its usage and exit 0 without calling an installer or a
// build tool (stand-ins for them on PATH record any call), and a wrong argument to a script
// that installs or builds exits 2 the same way. Nothing runs, so nothing is written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "dem/version.hpp"

namespace fs = std::filesystem;

namespace {

struct Output {
  int status = -1;  // the exit status; -1 when the command did not exit normally
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `command` run in the empty folder `cwd`, its stdout and stderr kept apart (in files beside
// the folder, so that the folder stays empty unless the command writes there)
Output run(const fs::path& cwd, const std::string& command, const std::string& env = "") {
  const fs::path out = cwd.string() + ".out", err = cwd.string() + ".err";
  const std::string cmd = "cd '" + cwd.string() + "' && " + env + command + " > '" +
                          out.string() + "' 2> '" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  Output o;
  o.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

fs::path emptyDir(const std::string& name) {
  const fs::path dir = fs::path(DEM_BINARY_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Program {
  std::string name, exe;
  std::string lead;  // an argument the options may follow (its scene, its mode); "" for none
  // the words its usage lists at the start of a line: every option its argument loop takes
  // (and its modes)
  std::vector<std::string> listed;
};

}  // namespace

TEST_CASE("every program in tools/ answers --help, -h and --version, and refuses an unknown "
          "option naming it",
          "[cli]") {
  const std::string src = DEM_SOURCE_DIR;
  std::vector<Program> programs = {
      {"dem_run", DEM_RUN_EXE, src + "/configs/settle_small.yaml",
       {"--out", "--resume", "--overwrite", "--threads", "--quiet"}},
      {"dem_plate_drag", DEM_PLATE_DRAG_EXE, src + "/tests/cli/tiny_plate_drag.yaml",
       {"--out", "--sweep", "--estimate", "--packings", "--collect", "--wall-limit", "--bed",
        "--accuracy", "--threads", "--overwrite", "--no-resume", "--no-plots", "--quiet",
        "--warnings-as-errors"}},
      {"dem_accuracy_study", DEM_ACCURACY_STUDY_EXE, src + "/configs/accuracy_small.yaml",
       {"--jobs", "--threads", "--out", "--list", "--collect", "--keep", "--point", "--no-plots",
        "--quiet"}},
      {"dem_bench", DEM_BENCH_EXE, "speed",
       {"speed", "memory", "phases", "run", "hash", "watch", "tile", "--bed", "--n", "--variants",
        "--variant", "--threads", "--reps", "--steps", "--warmup", "--csv", "--cache", "--order",
        "--checkpoint", "--every"}},
      {"dem_host_example", DEM_HOST_EXAMPLE_EXE, "",
       {"SCENE.yaml", "--substeps", "--threads", "--depth-mm", "--distance-mm", "--speed",
        "--every"}},
  };
#ifdef DEM_BULLET_EXAMPLES_EXE
  programs.push_back({"dem_bullet_examples", DEM_BULLET_EXAMPLES_EXE, "box",
                      {"box", "bucket", "--seconds", "--substeps", "--threads", "--every"}});
#else
  WARN("dem_bullet_examples is not built (no Bullet: tools/dem_bullet_examples.cmake); "
       "not checked");
#endif
  const fs::path dir = emptyDir("cli_help");
  for (const Program& p : programs) {
    INFO(p.name);
    const Output help = run(dir, p.exe + " --help");
    INFO(help.out << help.err);
    CHECK(help.status == 0);
    CHECK(help.err.empty());
    CHECK(help.out.rfind("usage: " + p.name + " ", 0) == 0);
    std::vector<std::string> listed = p.listed;
    listed.push_back("-h, --help");
    listed.push_back("--version");
    for (const std::string& word : listed) {
      INFO("the usage lists " << word);
      CHECK(help.out.find("\n  " + word + " ") != std::string::npos);
    }
    const Output h = run(dir, p.exe + " -h");
    CHECK(h.status == 0);
    CHECK(h.out == help.out);
    // after the scene or the mode, before anything is read
    const std::string lead = p.lead.empty() ? "" : " '" + p.lead + "'";
    const Output late = run(dir, p.exe + lead + " --help");
    CHECK(late.status == 0);
    CHECK(late.out == help.out);

    const Output version = run(dir, p.exe + " --version");
    CHECK(version.status == 0);
    CHECK(version.err.empty());
    CHECK(version.out == p.name + " (dem " + DEM_PROJECT_VERSION + ") source " +
                             dem::sourceVersion() + ", " + DEM_BUILD_TYPE + " build\n");

    const std::string refusal =
        p.name + ": unknown option '--no-such-option' (see " + p.name + " --help)\n";
    for (const std::string& args : {lead + " --no-such-option", std::string(" --no-such-option")}) {
      const Output wrong = run(dir, p.exe + args);
      INFO(args << "\n" << wrong.out << wrong.err);
      CHECK(wrong.status == 2);
      CHECK(wrong.err == refusal);
      CHECK(wrong.out.empty());
    }
    CHECK(fs::is_empty(dir));  // nothing made or written (dem_bench caches beds in the cwd)
  }
}

TEST_CASE("every script in tools/ answers --help and -h with its usage, installing and building "
          "nothing",
          "[cli]") {
  const fs::path tools = fs::path(DEM_SOURCE_DIR) / "tools";
  const fs::path dir = emptyDir("cli_help_scripts");
  // stand-ins for whatever installs or builds: each call is a line in calls.log
  const fs::path stubs = emptyDir("cli_help_stubs");
  const fs::path calls = stubs.string() + ".calls.log";
  fs::remove(calls);
  for (const char* tool : {"apt-get", "apt", "sudo", "dpkg-query", "cmake", "ctest", "cpack",
                           "make", "ninja", "pip", "pip3"}) {
    std::ofstream(stubs / tool) << "#!/bin/sh\necho \"" << tool << " $*\" >> '" << calls.string()
                                << "'\nexit 1\n";
    fs::permissions(stubs / tool, fs::perms::owner_all, fs::perm_options::add);
  }
  const std::string env = "PATH='" + stubs.string() + "':\"$PATH\" ";

  std::vector<fs::path> scripts;
  for (const fs::directory_entry& e : fs::directory_iterator(tools))
    if (e.path().extension() == ".sh" || e.path().extension() == ".py") scripts.push_back(e.path());
  std::sort(scripts.begin(), scripts.end());
  // (the setup and install scripts, and the make_*.py and plot_*.py ones)
  REQUIRE(scripts.size() >= 10);
  for (const fs::path& script : scripts) {
    const std::string name = script.filename().string();
    const std::string interpreter = script.extension() == ".sh" ? "bash" : "python3";
    for (const char* option : {"--help", "-h"}) {
      const Output o = run(dir, interpreter + " '" + script.string() + "' " + option, env);
      INFO(name << " " << option << "\n" << o.out << o.err);
      CHECK(o.status == 0);
      CHECK(o.err.empty());
      CHECK((o.out.rfind("Usage: ", 0) == 0 || o.out.rfind("usage: ", 0) == 0));
      CHECK(o.out.find(name) != std::string::npos);
      CHECK_FALSE(fs::exists(calls));
      CHECK(fs::is_empty(dir));
      fs::remove(calls);  // (a failure here is not counted again at the next script)
    }
  }

  // the scripts that install or build, given an argument they do not take
  for (const char* name : {"install_deps.sh", "install_fuzz_deps.sh", "setup_and_test.sh",
                           "keep_sweep_data.sh", "make_deb.sh"}) {
    const fs::path script = tools / name;
    const Output o = run(dir, "bash '" + script.string() + "' --no-such-option", env);
    INFO(name << "\n" << o.out << o.err);
    CHECK(o.status == 2);
    CHECK(o.err.find(std::string(name) + ": ") == 0);
    CHECK(o.err.find("'--no-such-option'") != std::string::npos);
    CHECK(o.err.find("--help)\n") != std::string::npos);
    CHECK(o.out.empty());
    CHECK_FALSE(fs::exists(calls));
    CHECK(fs::is_empty(dir));
    fs::remove(calls);
  }
}
