// The plate-drag benchmark end to end through its command-line program, on a tiny scene:
// every output file exists and holds finite, plausible values; a finished run is kept; a sweep
// split with --packings fits the same packings; a drag stopped by --wall-limit resumes to the
// uninterrupted result; a tool variant drags through another run's bed (--bed).
#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

#include "io/binary_io.hpp"
#include "io/json.hpp"

namespace fs = std::filesystem;
using dem::io::jsonNumber;
using dem::io::jsonValue;

namespace {

const std::string kScene = std::string(DEM_SOURCE_DIR) + "/tests/cli/tiny_plate_drag.yaml";

int runScene(const std::string& scene, const std::string& args, const std::string& log) {
  const std::string cmd = std::string(DEM_PLATE_DRAG_EXE) + " " + scene + " " + args +
                          " --threads 2 --no-plots > " + log + " 2>&1";
  return std::system(cmd.c_str());
}
int run(const std::string& args, const std::string& log) { return runScene(kScene, args, log); }
std::string logFile(const fs::path& root, const std::string& name) { return (root / (name + ".log")).string(); }

std::string slurp(const std::string& p) {
  auto t = dem::io::readFile(p);
  REQUIRE(t.ok());
  return *t;
}

int csvRows(const std::string& p) {
  std::ifstream in(p);
  std::string line;
  int n = -1;  // header
  while (std::getline(in, line))
    if (!line.empty()) ++n;
  return n;
}

}  // namespace

TEST_CASE("the plate-drag CLI sweeps two packings end to end", "[cli][plate_drag]") {
  const fs::path out = fs::path(DEM_BINARY_DIR) / "cli_plate_drag_out";
  fs::remove_all(out);
  const std::string log = (out.string() + ".log");
  // a sweep split across processes: packing 1 alone first (no fit: packing 0 is missing),
  // interrupted by the wall-clock limit at its first checkpoint, in the bed's preparation ...
  const int stopped = run("--packings 1 --wall-limit 0 --out " + out.string(), log + "w");
  REQUIRE(WIFEXITED(stopped));
  CHECK(WEXITSTATUS(stopped) == 3);
  CHECK(fs::exists(out / "packing_1/bed/bed.partial.ckpt"));
  CHECK_FALSE(fs::exists(out / "packing_1/bed/bed.ckpt"));
  CHECK(slurp(log + "w").find("the bed preparation stopped") != std::string::npos);
  // ... and again at each later checkpoint, the bed's and then the drag's ...
  for (int call = 0; call < 8 && !fs::exists(out / "packing_1/drag.ckpt"); ++call) {
    const int again = run("--packings 1 --wall-limit 0 --out " + out.string(), log + "w2");
    REQUIRE(WIFEXITED(again));
    REQUIRE(WEXITSTATUS(again) == 3);
  }
  CHECK(fs::exists(out / "packing_1/drag.ckpt"));
  CHECK(fs::exists(out / "packing_1/bed/bed.ckpt"));
  CHECK_FALSE(fs::exists(out / "packing_1/bed/bed.partial.ckpt"));  // done with once kept
  CHECK_FALSE(fs::exists(out / "packing_1/summary.json"));
  const std::string bedJson = slurp((out / "packing_1/bed/bed.json").string());
  {
    std::string v;
    REQUIRE(jsonValue(bedJson, "resumed", v));
    CHECK(v == "true");
  }
  REQUIRE(run("--packings 1 --out " + out.string(), log + "p") == 0);
  CHECK(slurp(log + "p").find("resuming") != std::string::npos);
  CHECK(fs::exists(out / "packing_1/summary.json"));
  CHECK_FALSE(fs::exists(out / "packing_0"));
  CHECK_FALSE(fs::exists(out / "sweep.csv"));  // a partial sweep writes no fit
  const std::string firstHalf = slurp((out / "packing_1/summary.json").string());
  // ... --collect fits what has finished, runs nothing and names the packing still missing
  REQUIRE(run("--collect --out " + out.string(), log + "c") == 0);
  CHECK_FALSE(fs::exists(out / "packing_0"));
  CHECK(csvRows((out / "sweep.csv").string()) == 1);
  {
    std::string v;
    REQUIRE(jsonValue(slurp((out / "sweep_fit.json").string()), "missing_packings", v));
    CHECK(v == "[0]");
  }
  // ... packings the scene does not list, or a list that is not one, are refused
  CHECK(run("--packings 2 --out " + out.string(), log + "e") != 0);
  CHECK(slurp(log + "e").find("sweep.packings: packing 2") != std::string::npos);
  CHECK(run("--packings 0,,1 --out " + out.string(), log + "e2") != 0);
  CHECK(slurp(log + "e2").find("--packings '0,,1'") != std::string::npos);
  // ... and the resumed drag is the uninterrupted one: same steps, same forces, bit for bit
  {
    const fs::path ref = fs::path(DEM_BINARY_DIR) / "cli_plate_drag_ref";
    fs::remove_all(ref);
    REQUIRE(run("--packings 1 --out " + ref.string(), ref.string() + ".log") == 0);
    const std::string s = slurp((ref / "packing_1/summary.json").string());
    // (as written: a measure that is n/a is null in both, with the same reason)
    for (const char* key : {"steps", "mean_drag_N", "sigma_drag_N", "fmax_N", "f10_N", "phi_f_2",
                            "phi_f_counted_2", "phi_f_2_invalid_reason"}) {
      std::string a, b;
      INFO(key);
      CHECK(jsonValue(firstHalf, key, a) == jsonValue(s, key, b));
      CHECK(a == b);
    }
    CHECK(slurp((ref / "packing_1/drag.csv").string()) ==
          slurp((out / "packing_1/drag.csv").string()));
    // the resumed bed is the uninterrupted one too
    const std::string refBed = slurp((ref / "packing_1/bed/bed.json").string());
    for (const char* key : {"phi0", "Z", "step", "time_s", "settle_time_s", "relax_time_s",
                            "kinetic_per_particle_J"})
      CHECK(jsonNumber(bedJson, key) == jsonNumber(refBed, key));
    std::string v;
    REQUIRE(jsonValue(firstHalf, "wall_time_covers_all_calls", v));
    CHECK(v == "true");
    // the drag steps in calls of many steps, each step begun inside the one before, but for
    // those where something looks at the particles: the overlap sample every 50 steps, the
    // field probe's samples (7302 of 7490 steps when written)
    const double dragSteps = jsonNumber(s, "drag_steps_this_call");
    CHECK(dragSteps > 1000);
    CHECK(jsonNumber(s, "drag_steps_begun_ahead") > 0.95 * dragSteps);
    CHECK(jsonNumber(s, "drag_steps_begun_ahead") < dragSteps - dragSteps / 50);
    fs::remove_all(ref);
  }
  // ... then the full sweep runs packing 0, reads packing 1 back untouched and fits both
  REQUIRE(run("--sweep --out " + out.string(), log) == 0);
  CHECK(slurp((out / "packing_1/summary.json").string()) == firstHalf);

  for (int k = 0; k < 2; ++k) {
    const fs::path d = out / ("packing_" + std::to_string(k));
    INFO(d.string());
    for (const char* f : {"summary.json", "drag.csv", "surface_before.csv", "surface_after.csv",
                          "bed/bed.ckpt", "bed/bed.json"})
      CHECK(fs::exists(d / f));
    CHECK_FALSE(fs::exists(d / "drag.ckpt"));  // removed once the run finished
    // the field probe the scene asks for (docs/fields.md)
    for (const char* f : {"fields/centreline.csv", "fields/bands.csv", "fields/shear_band.json",
                          "fields/sections_xz.pvd"})
      CHECK(fs::exists(d / f));
    const std::string s = slurp((d / "summary.json").string());
    // the output contract's keys, all present and finite
    for (const char* key : {"particles", "dt_s", "steps", "phi0", "Z", "mean_drag_N",
                            "sigma_drag_N", "sigma_over_mean", "fmax_N", "f10_N",
                            "fmax_over_f10", "steady_window_m", "phi_f", "wall_time_s",
                            "particle_steps_per_s", "shear_band_found"}) {
      std::string v;
      INFO(key);
      REQUIRE(jsonValue(s, key, v));
      CHECK(v.find("nan") == std::string::npos);
      CHECK(v != "null");
    }
    CHECK(jsonNumber(s, "particles") > 1300);
    CHECK(jsonNumber(s, "dt_s") > 0.0);
    CHECK(jsonNumber(s, "mean_drag_N") > 0.0);  // the bed resists the plate
    // a poured bed of nearly equal spheres (d 2.8-3.2 mm) is a random packing, between
    // random loose packing (about 0.55 for frictional spheres) and random close packing
    // (about 0.64). phi_0 is the interior slab's, 2 d from walls, floor and surface: the
    // nearly frictionless pour (packing 0, mu_s0 0.05) comes closest to close packing, at
    // 0.630 +- 0.002 over six seeds; the two-layer frictional one reads 0.567. Above 0.65 the
    // bed has crystallised or the measure counts wrongly.
    CHECK(jsonNumber(s, "phi0") > 0.55);
    CHECK(jsonNumber(s, "phi0") < 0.65);
    CHECK(jsonNumber(s, "Z") > 3.0);
    CHECK(jsonNumber(s, "fmax_N") >= jsonNumber(s, "f10_N"));
    CHECK(jsonNumber(s, "particle_steps_per_s") > 0.0);
    // phi_f means little here: a 24 mm drag never reaches the steady state whose mass balance
    // phi_f rests on (the pile in front is still growing), so its balance may give no packing
    // fraction at all: then it is null with the reason (issue 41), else a packing fraction
    for (const char* name : {"phi_f_", "phi_f_counted_"})
      for (int r = 0; r < 3; ++r) {
        const std::string key = name + std::to_string(r);
        std::string v, why;
        INFO(key);
        REQUIRE(jsonValue(s, key, v));
        if (v == "null") {
          CHECK(jsonValue(s, key + "_invalid_reason", why));
          CHECK(why.size() > 10);
        } else {
          CHECK(jsonNumber(s, key) > 0.3);
          CHECK(jsonNumber(s, key) < 0.7405);
        }
      }
    // 24 mm at 0.2 m/s with a 0.02 s ramp is 0.13 s: about 52 rows at 400 Hz
    CHECK(csvRows((d / "drag.csv").string()) > 40);
    CHECK(csvRows((d / "surface_after.csv").string()) > 5);
  }
  // the low-friction packing is the denser one
  const double phiDense = jsonNumber(slurp((out / "packing_0/summary.json").string()), "phi0");
  const double phiLoose = jsonNumber(slurp((out / "packing_1/summary.json").string()), "phi0");
  CHECK(phiDense > phiLoose);
  CHECK(csvRows((out / "sweep.csv").string()) == 2);
  const std::string fit = slurp((out / "sweep_fit.json").string());
  std::string v;
  CHECK(jsonValue(fit, "phi_c", v));
  REQUIRE(jsonValue(fit, "missing_packings", v));
  CHECK(v == "[]");

  // a second call keeps the finished results untouched and returns at once
  const std::string before = slurp((out / "packing_0/summary.json").string());
  REQUIRE(run("--sweep --out " + out.string(), log + "2") == 0);
  CHECK(slurp((out / "packing_0/summary.json").string()) == before);

  // the estimate runs without touching the outputs
  REQUIRE(run("--estimate --out " + out.string(), log + "3") == 0);
  CHECK(slurp(log + "3").find("projected") != std::string::npos);
}

TEST_CASE("a tool variant drags through another run's prepared bed, and only a scene of that bed "
          "may", "[cli][plate_drag]") {
  const fs::path root = fs::path(DEM_BINARY_DIR) / "cli_plate_drag_bed";
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string log = (root / "log").string();
  // the scene's own run prepares the bed
  REQUIRE(run("--out " + (root / "flat").string(), log + "1") == 0);
  const std::string flat = slurp((root / "flat/summary.json").string());
  // a variant that differs in its tool only: the plate turned 30 degrees about z
  std::string text = slurp(kScene);
  const std::string meshLine = "mesh: ../../meshes/plate_small.stl";
  REQUIRE(text.find(meshLine) != std::string::npos);
  const std::string absMesh = "mesh: " + std::string(DEM_SOURCE_DIR) + "/meshes/plate_small.stl";
  text.replace(text.find(meshLine), meshLine.size(), absMesh);
  const std::string posLine = "position_mm: [12, 13.5, 0]";
  REQUIRE(text.find(posLine) != std::string::npos);
  std::string turned = text;
  turned.replace(turned.find(posLine), posLine.size(),
                 posLine + "\n    orientation: {axis: [0, 0, 1], angle_deg: 30}");
  const std::string turnedScene = (root / "turned.yaml").string();
  std::ofstream(turnedScene) << turned;
  const std::string bed = (root / "flat/bed").string();
  REQUIRE(runScene(turnedScene, "--bed " + bed + " --out " + (root / "turned").string(),
                   log + "2") == 0);
  const std::string t = slurp((root / "turned/summary.json").string());
  // its estimate is of the drag alone, through the prepared bed's particles
  const std::string printed = slurp(log + "2");
  CHECK(printed.find("to drag; the bed is the one prepared in " + bed) != std::string::npos);
  const long long bedParticles =
      std::llround(jsonNumber(slurp((root / "flat/bed/bed.json").string()), "particles"));
  CHECK(printed.find("particles    " + std::to_string(bedParticles) + "\n") != std::string::npos);
  // each phi_f printed: a number, or n/a with its reason (issue 41)
  for (int k = 0; k < 3; ++k) {
    const std::size_t at = printed.find("phi_f[" + std::to_string(k) + "]     ");
    REQUIRE(at != std::string::npos);
    const char next = printed[at + 13];
    CHECK((std::isdigit(static_cast<unsigned char>(next)) || printed.compare(at + 13, 5, "n/a (") == 0));
  }
  CHECK_FALSE(fs::exists(root / "turned/bed"));  // nothing prepared
  std::string folder;
  REQUIRE(jsonValue(t, "bed_folder", folder));
  CHECK(folder == bed);
  // the same packing: the bed's measures are the flat run's to the bit; the drag is its own
  // (the plate, inserted at another angle, displaces other particles)
  for (const char* key : {"phi0", "Z"}) CHECK(jsonNumber(t, key) == jsonNumber(flat, key));
  CHECK(jsonNumber(t, "mean_drag_N") > 0.0);
  CHECK(jsonNumber(t, "mean_drag_N") != jsonNumber(flat, "mean_drag_N"));
  // a scene of another bed (another bed seed) is refused, naming the file and the key
  std::string reseeded = text;
  const std::string seedLine = "seed: 3";
  REQUIRE(reseeded.find(seedLine) != std::string::npos);
  reseeded.replace(reseeded.find(seedLine), seedLine.size(), "seed: 4");
  const std::string reseededScene = (root / "reseeded.yaml").string();
  std::ofstream(reseededScene) << reseeded;
  CHECK(runScene(reseededScene, "--bed " + bed + " --out " + (root / "reseeded").string(),
                 log + "3") != 0);
  const std::string refused = slurp(log + "3");
  INFO(refused);
  CHECK(refused.find("bed.json: bed_fingerprint") != std::string::npos);
  CHECK(refused.find("prepared for another scene") != std::string::npos);
  CHECK_FALSE(fs::exists(root / "reseeded/summary.json"));
  // a sweep prepares a bed per packing, and a folder without a bed is no bed
  CHECK(runScene(turnedScene, "--sweep --bed " + bed + " --out " + (root / "s").string(),
                 log + "4") != 0);
  CHECK(slurp(log + "4").find("--bed: a sweep prepares one bed per packing") != std::string::npos);
  CHECK(runScene(turnedScene, "--bed " + (root / "none").string() + " --out " +
                 (root / "n").string(), log + "5") != 0);
  CHECK(slurp(log + "5").find("expected a prepared bed") != std::string::npos);
}

TEST_CASE("the program refuses issue 41's scenes before anything runs, naming the key, and "
          "makes warnings errors on request", "[cli][plate_drag]") {
  const fs::path root = fs::path(DEM_BINARY_DIR) / "cli_plate_drag_refused";
  fs::remove_all(root);
  fs::create_directories(root);
  std::string text = slurp(kScene);
  const std::string meshLine = "mesh: ../../meshes/plate_small.stl";
  REQUIRE(text.find(meshLine) != std::string::npos);
  text.replace(text.find(meshLine), meshLine.size(),
               "mesh: " + std::string(DEM_SOURCE_DIR) + "/meshes/plate_small.stl");
  // the scene with some of its plate_drag lines replaced
  auto variant = [&](const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& lines) {
    std::string t = text;
    for (const auto& [from, to] : lines) {
      REQUIRE(t.find(from) != std::string::npos);
      t.replace(t.find(from), from.size(), to);
    }
    const std::string path = (root / (name + ".yaml")).string();
    std::ofstream(path) << t;
    return path;
  };
  struct Case {
    std::string name;
    std::vector<std::pair<std::string, std::string>> lines;
    std::string key;
  };
  const std::vector<Case> cases = {
      // a plate deeper than the bed: its tip would be below the floor
      {"deep", {{"depth_mm: 12", "depth_mm: 200"}}, "plate_drag.depth_mm: 200 mm: "},
      // at 3 m/s one 5 ms average spans 15 mm: the steady window holds no sample
      {"fast",
       {{"speed: 0.2", "speed: 3.0"}, {"ramp_time: 0.02", "ramp_time: 0.005"},
        {"distance_mm: 24", "distance_mm: 30"}, {"steady_window_mm: [14, 24]", "steady_window_mm: [20, 30]"},
        {"average_rate: 400", "average_rate: 200"}},
       "plate_drag.steady_window_mm: [20, 30] mm holds "}};
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string scene = variant(c.name, c.lines);
    const fs::path out = root / c.name;
    const int rc = runScene(scene, "--out " + out.string(), logFile(root, c.name));
    const std::string printed = slurp(logFile(root, c.name));
    INFO(printed);
    REQUIRE(WIFEXITED(rc));
    CHECK(WEXITSTATUS(rc) == 1);
    CHECK(printed.find(scene + ":") != std::string::npos);  // the file and its line
    CHECK(printed.find(c.key) != std::string::npos);
    CHECK(printed.find("projected") == std::string::npos);  // refused before the estimate
    CHECK_FALSE(fs::exists(out));                           // and before any bed
  }
  // the tiny scene drags at Froude 0.34: a warning, which --warnings-as-errors refuses
  const fs::path out = root / "strict";
  const int rc = runScene(kScene, "--estimate --warnings-as-errors --out " + out.string(),
                          logFile(root, "strict"));
  const std::string printed = slurp(logFile(root, "strict"));
  INFO(printed);
  REQUIRE(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);
  CHECK(printed.find("warning: " + kScene) != std::string::npos);
  CHECK(printed.find("plate_drag.speed: 0.2 m/s: Froude number") != std::string::npos);
  CHECK(printed.find("--warnings-as-errors") != std::string::npos);
  CHECK(runScene(kScene, "--estimate --out " + out.string(), logFile(root, "lax")) == 0);
  CHECK(slurp(logFile(root, "lax")).find("plate_drag.speed: 0.2 m/s: Froude number") != std::string::npos);
  fs::remove_all(root);
}
