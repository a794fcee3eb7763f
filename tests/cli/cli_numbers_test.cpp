// Number options on the command lines are checked (tools/cli_number.hpp): a value that is not
// a whole number in range stops the program with exit status 2 and a message that names the
// option, the text given and what was expected, before it reads a scene or writes a file;
// dem_bench refuses an option it does not know, a bed or a variant it does not have.
// (std::atoi read "two" as 0, which the programs took as "the default", and "1e4" as 1.)
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace fs = std::filesystem;

TEST_CASE("the programs refuse a number option that is not a whole number in range, an option "
          "without its value, and dem_bench an unknown option, naming it",
          "[cli][input]") {
  const std::string src = DEM_SOURCE_DIR;
  const fs::path dir = fs::path(DEM_BINARY_DIR) / "cli_numbers";
  fs::remove_all(dir);
  fs::create_directories(dir);
  struct Case {
    std::string args, message;
  };
  const std::string drag = std::string(DEM_PLATE_DRAG_EXE) + " " + src + "/tests/cli/tiny_plate_drag.yaml";
  const std::string study = std::string(DEM_ACCURACY_STUDY_EXE) + " " + src + "/configs/accuracy_small.yaml";
  const std::string bench = DEM_BENCH_EXE;
  const std::vector<Case> cases = {
      {drag + " --threads two", "dem_plate_drag: --threads 'two': expected a whole number from 1 to 4096"},
      {drag + " --threads 0", "dem_plate_drag: --threads '0': expected a whole number from 1 to 4096"},
      {std::string(DEM_RUN_EXE) + " " + src + "/configs/settle_small.yaml --threads 3x",
       "dem_run: --threads '3x': expected a whole number from 1 to 4096"},
      {study + " --jobs 1.5", "dem_accuracy_study: --jobs '1.5': expected a whole number from 1 to 4096"},
      {study + " --threads -2", "dem_accuracy_study: --threads '-2': expected a whole number from 1 to 4096"},
      {bench + " speed --n 1e4", "dem_bench: --n '1e4': expected a whole number >= 0"},
      {bench + " run --steps ''", "dem_bench: --steps '': expected a whole number >= 0"},
      {bench + " speed --threads 1,x", "dem_bench: --threads 'x': expected a whole number from 1 to 4096"},
      {bench + " hash --threads 0", "dem_bench: --threads '0': expected a whole number from 1 to 4096"},
      // dem_bench's other options, checked before it settles a bed
      {bench + " speed --nn 5", "dem_bench: unknown option '--nn'"},
      {bench + " speed --variants full,bogus", "dem_bench: unknown variant 'bogus'"},
      {bench + " speed --bed loose", "dem_bench: unknown bed 'loose' (rest, settle)"},
      {bench + " speed --order random", "dem_bench: --order 'random': expected sorted or unsorted"},
      // the host example's counts, and a length that is not finite
      {std::string(DEM_HOST_EXAMPLE_EXE) + " --substeps 2.5",
       "dem_host_example: --substeps '2.5': expected a whole number from 1 to"},
      {std::string(DEM_HOST_EXAMPLE_EXE) + " --depth-mm inf",
       "dem_host_example: --depth-mm: expected a number > 0, got 'inf'"},
      // an option's value missing at the end of the line
      {drag + " --threads", "dem_plate_drag: --threads needs a value"},
      {study + " --jobs", "dem_accuracy_study: --jobs needs a value"},
      {std::string(DEM_RUN_EXE) + " " + src + "/configs/settle_small.yaml --threads",
       "dem_run: --threads needs a value"},
  };
  for (const Case& c : cases) {
    const std::string log = (dir.parent_path() / "cli_numbers.log").string();
    const std::string cmd = "cd " + dir.string() + " && " + c.args + " > " + log + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(c.args << "\n" << text);
    REQUIRE(WIFEXITED(rc));
    CHECK(WEXITSTATUS(rc) == 2);
    CHECK(text.find(c.message) != std::string::npos);
    CHECK(fs::is_empty(dir));  // nothing made or written (dem_bench caches beds in the cwd)
  }
}
