// The YAML scene loader: every error class names the file, the line and the key; a full scene
// maps onto the Model with exact millimetre conversion; the shipped configs load.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem/bed.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "io/scene_errors.hpp"
#include "scenes/yaml_scenes.hpp"

using namespace dem;

namespace {

// the scene the cases edit; the line numbers in their messages are its lines
const std::string& kBase = scenes::kSmallBoxYaml;
using test::contains;
using test::errorOf;

// kBase with the first occurrence of `from` replaced by `to`
std::string edit(const std::string& from, const std::string& to) {
  return test::edit(kBase, from, to);
}

}  // namespace

TEST_CASE("the base scene loads", "[io]") {
  auto m = loadModelFromString(kBase, "scene.yaml");
  INFO((m.ok() ? std::string() : m.error().message));
  REQUIRE(m.ok());
  CHECK((*m)->walls.size() == 5);
}

TEST_CASE("a YAML syntax error names the file and yaml-cpp's line (1-based)", "[io]") {
  // the flow list opened on line 10 is never closed; yaml-cpp notices on line 11
  const std::string e = errorOf(edit("  lo: [0, 0, 0]", "  lo: [0, 0, 0"));
  INFO(e);
  CHECK(contains(e, "scene.yaml:11: YAML syntax error"));
}

TEST_CASE("an unknown key names file, line, key path and the likely intended key", "[io]") {
  const std::string e = errorOf(edit("kn: 1.0e5, kt", "k_n: 1.0e5, kt"));
  INFO(e);
  CHECK(contains(e, "scene.yaml:6: interactions[0].k_n: unknown key"));
  CHECK(contains(e, "did you mean 'kn'"));
  // a misspelt top-level section is never silently skipped
  const std::string top = errorOf(edit("time_step:", "time_stp:"));
  INFO(top);
  CHECK(contains(top, "scene.yaml:14: time_stp: unknown key (did you mean 'time_step'?)"));
}

TEST_CASE("a wrong type names the key and what was expected", "[io]") {
  const std::string e = errorOf(edit("kn: 1.0e5, kt", "kn: stiff, kt"));
  INFO(e);
  CHECK(contains(e, "scene.yaml:6: interactions[0].kn: expected a number > 0 (N/m), got 'stiff'"));
  const std::string v = errorOf(edit("  hi: [0.05, 0.03, 0.04]", "  hi: [0.05, 0.03]"));
  INFO(v);
  CHECK(contains(v, "scene.yaml:11: container.hi: expected a list of 3 numbers"));
}

TEST_CASE("a missing required key is an error, never a default", "[io]") {
  const std::string e = errorOf(edit("kn: 1.0e5, kt", "kt"));
  INFO(e);
  CHECK(contains(e, "scene.yaml:6: interactions[0].kn: missing required key, expected a number"));
  const std::string t = errorOf(edit("time_step: {dt: 1.0e-6}\n", ""));
  INFO(t);
  CHECK(contains(t, "scene.yaml:1: time_step: missing required key"));
}

TEST_CASE("an out-of-range value names the key and the accepted range", "[io]") {
  CHECK_ERROR(edit("e: 0.9", "e: 1.5"),
                 "scene.yaml:6: interactions[0].e: expected a number in (0, 1], got '1.5'");
  CHECK_ERROR(edit("mu_s: 0.3", "mu_s: -0.1"),
                 "scene.yaml:6: interactions[0].mu_s: expected a number >= 0, got '-0.1'");
  CHECK_ERROR(edit("  hi: [0.05, 0.03, 0.04]", "  hi: [0.05, 0, 0.04]"),
                 "scene.yaml:11: container.hi: expected hi > lo in every component");
}

TEST_CASE("a length given both in m and in mm is an inconsistent-units error", "[io]") {
  const std::string e = errorOf(edit("  lo: [0, 0, 0]", "  lo: [0, 0, 0]\n  lo_mm: [0, 0, 0]"));
  INFO(e);
  CHECK(contains(e, "scene.yaml:11: container.lo_mm: inconsistent units"));
  CHECK(contains(e, "'lo'"));
}

TEST_CASE("effects and sections that do not fit together are errors", "[io]") {
  // gravity given while the gravity effect is off would be silently ignored
  CHECK_ERROR(edit("effects: [gravity, ", "gravity: [0, 0, -1]\neffects: ["),
                 "scene.yaml:8: gravity: gravity is given but 'gravity' is not in effects");
  CHECK_ERROR(edit("[gravity, rotation,", "[gravity, ghost, rotation,"),
                 "scene.yaml:8: effects[1]: expected one of gravity, rotation");
  CHECK_ERROR(edit("name: t", "tools: []"), "scene.yaml:1: tools: tools are given but 'tools' "
                                                        "is not in effects");
  CHECK_ERROR(edit("rotation, friction", "friction"),
                 "scene.yaml:8: effects: 'rolling' needs 'rotation'");
  // the walls need their pair row with the particle material
  CHECK_ERROR(edit("  - {pair: [glass, wall], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, "
                              "mu_r: 0.03}\n",
                              ""),
                 "scene.yaml:12: container.material: no interactions row for pair [glass, wall]");
  CHECK_ERROR(edit("dt: 1.0e-6}", "dt: 1.0e-6, fraction_of_contact_time: 0.1}"),
                 "expected exactly one of: dt, fraction_of_contact_time");
}

TEST_CASE("a full scene maps onto the Model, millimetres converted exactly", "[io]") {
  const std::string yaml = R"(name: full
materials:
  - {name: glass, density: 2610}
  - {name: steel, density: 7800}
  - {name: wall}
interactions:
  - {pair: [glass, glass], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, steel], kn: 2.0e5, kt: 5.0e4, e: 0.8, mu_s: 0.4, mu_r: 0.05}
  - {pair: [steel, steel], kn: 3.0e5, kt: 7.5e4, e: 0.7, mu_s: 0.5, mu_r: 0.0}
  - {pair: [glass, wall], kn: 1.0e5, kt: 2.5e4, e: 0.5, mu_s: 0.2, mu_r: 0.01}
  - {pair: [wall, steel], kn: 1.0e5, kt: 2.5e4, e: 1.0, mu_s: 0.0, mu_r: 0.0}
effects: [gravity, rotation, friction, rolling, walls]
gravity: [0.5, 0, -9.0]
container:
  lo_mm: [0, -10, 0]
  hi_mm: [50, 30, 40]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 300
    region: {lo: [0, 0, 0.01], hi_mm: [50, 30, 40]}
    sizes: {table_mm: [[0.70, 0], [0.80, 0.5], [0.88, 1]]}
    material: steel
    seed: 7
    initial_speed: 0.1
    mu_s0: 0.1
    mu_r0: 0.01
    settle_time: 0.2
    relax_kinetic: 1.0e-9
    max_relax_time: 1.5
    layers: 3
time_step: {fraction_of_contact_time: 0.05}
neighbor: {skin_mm: 0.07, skin_fraction: 0.3, sort_every: 10}
output: {directory: out/full, vtu_interval: 0.05, series_interval: 0.005, checkpoint_interval: 0.1, progress_interval: 0}
run: {duration: 0.25}
)";
  auto r = loadSceneFromString(yaml, "full.yaml");
  INFO((r.ok() ? std::string() : r.error().message));
  REQUIRE(r.ok());
  const Scene& sc = *r;
  const Model& m = *sc.model;
  CHECK(m.sourceFile == "full.yaml");
  CHECK(m.name == "full");
  REQUIRE(m.materials.size() == 3);
  const int glass = m.materials.find("glass"), steel = m.materials.find("steel"),
            wall = m.materials.find("wall");
  CHECK(m.materials.material(steel).density == 7800.0);
  CHECK(m.materials.material(wall).density == 0.0);
  // pair rows are symmetric and carry the derived damping of Eqs. (9)-(10)
  const PairParams& gs = m.materials.pair(steel, glass);
  CHECK(gs.defined);
  CHECK(gs.kn == 2.0e5);
  CHECK(gs.kt == 5.0e4);
  CHECK(gs.e == 0.8);
  CHECK(gs.muS == 0.4);
  CHECK(gs.muR == 0.05);
  // -2 ln(0.8) / sqrt(pi^2 + ln(0.8)^2) = 0.141701
  CHECK(gs.cDamp == Approx(0.141701).epsilon(1e-5));
  CHECK(m.materials.pair(wall, steel).cDamp == 0.0);  // e = 1: no damping
  CHECK(m.materials.pair(glass, wall).e == 0.5);
  CHECK(m.effects.gravity);
  CHECK(m.effects.rotation);
  CHECK(m.effects.friction);
  CHECK(m.effects.rolling);
  CHECK(m.effects.walls);
  CHECK_FALSE(m.effects.tools);
  CHECK(m.gravity == Vec3(0.5, 0, -9.0));
  // a length in mm is exactly the double of the same length written in metres
  CHECK(m.container.lo == Vec3(0, -0.01, 0));
  CHECK(m.container.hi == Vec3(0.05, 0.03, 0.04));
  REQUIRE(m.walls.size() == 5);
  CHECK(m.walls[0].name == "x-");
  CHECK(m.walls[0].normal == Vec3(1, 0, 0));
  CHECK(m.walls[0].point == m.container.lo);
  CHECK(m.walls[1].normal == Vec3(-1, 0, 0));
  CHECK(m.walls[1].point == m.container.hi);
  CHECK(m.walls[3].normal == Vec3(0, -1, 0));
  CHECK(m.walls[4].name == "z-");
  CHECK(m.walls[4].normal == Vec3(0, 0, 1));
  CHECK(m.walls[4].material == wall);
  REQUIRE(sc.bed.source == BedSpec::Source::Falling);
  const FallingBedSpec& f = sc.bed.falling;
  CHECK(f.count == 300);
  CHECK(f.region.lo == Vec3(0, 0, 0.01));
  CHECK(f.region.hi == Vec3(0.05, 0.03, 0.04));
  CHECK(f.material == steel);
  CHECK(f.seed == 7);
  CHECK(f.initialSpeed == 0.1);
  CHECK(f.muS0 == 0.1);
  CHECK(f.muR0 == 0.01);
  CHECK(f.settleTime == 0.2);
  CHECK(f.relaxKinetic == 1.0e-9);
  CHECK(f.maxRelaxTime == 1.5);
  CHECK(f.layers == 3);
  REQUIRE(f.sizes.kind == SizeDistribution::Kind::Table);
  REQUIRE(f.sizes.tableD.size() == 3);
  CHECK(f.sizes.tableD[0] == 0.70e-3);
  CHECK(f.sizes.tableD[2] == 0.88e-3);
  CHECK(f.sizes.tableF[1] == 0.5);
  CHECK(f.sizes.median() == Approx(0.8e-3).epsilon(1e-12));
  CHECK(m.timeStep.dt == 0.0);
  CHECK(m.timeStep.fractionOfContactTime == 0.05);
  CHECK(m.neighbor.skin == 0.07e-3);  // 0.07 / 1000 would be one ulp off
  CHECK(m.neighbor.skinFraction == 0.3);
  CHECK(m.neighbor.sortEvery == 10);
  CHECK(sc.output.directory == "out/full");
  CHECK(sc.output.vtuInterval == 0.05);
  CHECK(sc.output.seriesInterval == 0.005);
  CHECK(sc.output.checkpointInterval == 0.1);
  CHECK(sc.output.progressInterval == 0.0);
  CHECK(sc.run.duration == 0.25);
  // loadModel reads the same file's physics: the same model
  auto physics = loadModelFromString(yaml, "full.yaml");
  REQUIRE(physics.ok());
  CHECK((*physics)->materials.pair(steel, glass).kn == gs.kn);
  CHECK((*physics)->walls.size() == m.walls.size());
}

TEST_CASE("optional sections take the documented defaults", "[io]") {
  auto r = loadSceneFromString(kBase, "scene.yaml");
  REQUIRE(r.ok());
  const Scene& sc = *r;
  const Model& m = *sc.model;
  CHECK(m.name == "t");
  CHECK(m.gravity == Vec3(0, 0, -9.81));
  CHECK(sc.bed.source == BedSpec::Source::None);
  CHECK(m.neighbor.skin == 0.0);
  CHECK(m.neighbor.skinFraction == 0.2);
  CHECK(m.neighbor.sortEvery == 20);
  CHECK(sc.output.directory.empty());
  CHECK(sc.output.progressInterval == 2.0);
  CHECK(sc.run.duration == 0.0);
}

TEST_CASE("precision.pair_results picks single or double, unset follows the build's default",
          "[io][precision]") {
  auto unset = loadModelFromString(kBase, "scene.yaml");
  REQUIRE(unset.ok());
  CHECK_FALSE((*unset)->precision.pairResults.has_value());
  CHECK((*unset)->precision.resolvedPairResults() == defaultPairResultPrecision());
  for (const auto& [name, want] : {std::pair{"single", PairResultPrecision::Single},
                                   std::pair{"double", PairResultPrecision::Double}}) {
    auto m = loadModelFromString(kBase + "precision: {pair_results: " + name + "}\n",
                                 "scene.yaml");
    INFO((m.ok() ? std::string() : m.error().message));
    REQUIRE(m.ok());
    CHECK((*m)->precision.resolvedPairResults() == want);
    CHECK(std::string(pairResultPrecisionName(want)) == name);
  }
  CHECK_ERROR(kBase + "precision: {pair_results: half}\n",
              "scene.yaml:15: precision.pair_results: expected single or double, got 'half'");
  CHECK_ERROR(kBase + "precision: {pair_result: double}\n", "pair_results");
}

TEST_CASE("a falling bed is checked against the container and its sizes", "[io]") {
  const std::string bed = R"(bed:
  falling:
    count: 10
    region: {lo: [0, 0, 0], hi: [0.06, 0.03, 0.05]}
    sizes: {uniform: {d_min_mm: 1.8, d_max_mm: 2.2}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.2
    relax_kinetic: 1.0e-9
    max_relax_time: 1.0
)";
  // the region reaches x = 0.06 m, past the container's 0.05 m; the bed starts on line 15.
  // (Its top, 0.05 m, may be above the container's 0.04 m: the top is open, particles pour in.)
  CHECK_ERROR(kBase + bed, "scene.yaml:18: bed.falling.region: expected a region "
                                       "inside the container's footprint");
  const std::string inside = edit("  hi: [0.05, 0.03, 0.04]", "  hi: [0.06, 0.03, 0.04]") + bed;
  auto ok = loadSceneFromString(inside, "scene.yaml");
  INFO((ok.ok() ? std::string() : ok.error().message));
  REQUIRE(ok.ok());
  CHECK(ok->bed.falling.sizes.dMin == 1.8e-3);
  CHECK(ok->bed.falling.layers == 1);  // optional: one cloud
  std::string noLayers = inside;
  noLayers.replace(noLayers.find("    max_relax_time: 1.0\n"), 24,
                   "    max_relax_time: 1.0\n    layers: 0\n");
  CHECK_ERROR(noLayers, "scene.yaml:28: bed.falling.layers: expected an integer in [1, 1000], "
                        "got '0'");
  // a missing key of the falling method is an error, not a default
  std::string noSeed = inside;
  noSeed.erase(noSeed.find("    seed: 1\n"), 12);
  CHECK_ERROR(noSeed, "scene.yaml:17: bed.falling.seed: missing required key");
  std::string zero = inside;
  zero.replace(zero.find("count: 10"), 9, "count: 0");
  CHECK_ERROR(zero, "scene.yaml:17: bed.falling.count: expected an integer >= 1, "
                                "got '0'");
  std::string frac = inside;
  frac.replace(frac.find("count: 10"), 9, "count: 10.5");
  CHECK_ERROR(frac, "bed.falling.count: expected an integer >= 1, got '10.5'");
  std::string wallBed = inside;
  wallBed.replace(wallBed.find("material: glass"), 15, "material: wall");
  CHECK_ERROR(wallBed, "scene.yaml:20: bed.falling.material: expected a particle "
                                   "material");
}

TEST_CASE("a file bed's path is relative to the YAML file's folder", "[io]") {
  const std::filesystem::path dir =
      std::filesystem::path(DEM_BINARY_DIR) / "tests" / "io_scene_loader_tmp";
  std::filesystem::create_directories(dir);
  const std::filesystem::path yaml = dir / "scene.yaml";
  std::ofstream(yaml) << kBase << "bed: {file: {path: beds/bed.csv, material: glass}}\n";
  auto m = loadScene(yaml.string());
  INFO((m.ok() ? std::string() : m.error().message));
  REQUIRE(m.ok());
  CHECK(m->bed.source == BedSpec::Source::File);
  CHECK(m->bed.file.path == (dir / "beds" / "bed.csv").lexically_normal().string());
  CHECK(m->bed.file.material == m->model->materials.find("glass"));
  // a missing scene file is an error naming it (either loader)
  REQUIRE_FALSE(loadScene((dir / "nope.yaml").string()).ok());
  auto missing = loadModel((dir / "nope.yaml").string());
  REQUIRE_FALSE(missing.ok());
  CHECK(contains(missing.error().message, "nope.yaml: cannot open"));
}

TEST_CASE("configs/settle_small.yaml loads and its bed fits its insertion region", "[io]") {
  auto m = loadScene(std::string(DEM_SOURCE_DIR) + "/configs/settle_small.yaml");
  INFO((m.ok() ? std::string() : m.error().message));
  REQUIRE(m.ok());
  const FallingBedSpec& bed = m->bed.falling;
  CHECK(m->bed.source == BedSpec::Source::Falling);
  CHECK(bed.count >= 3000);
  CHECK(bed.count <= 4000);
  CHECK(bed.sizes.median() == Approx(2e-3));
  CHECK(m->model->walls.size() == 5);  // open top
  // the random insertion places every particle (fast: no stepping)
  World w(m->model);
  REQUIRE(insertRandomParticles(w, bed).ok());
  CHECK(int64_t(w.particleCount()) == bed.count);
}
