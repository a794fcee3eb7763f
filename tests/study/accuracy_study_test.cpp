// The accuracy study end to end on a tiny scene (tests/study/tiny_study.yaml): two noise
// repeats and two swept settings through dem_accuracy_study. Every output is there and
// complete, each point's cost estimate and its wall time over it are in study.csv, a second
// call keeps the finished points, a scene is placed on the study's results with a warning
// where it lies outside them, and --collect --keep brings back the rows of points whose
// folders are gone. How close the estimate comes to the wall time is a benchmark's question
// (bench/estimate_check.sh --study runs this study and prints the ratios): under ctest -j2 the
// wall time depends on what runs beside it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dem/version.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "dem/studies/accuracy_study.hpp"

namespace fs = std::filesystem;
using dem::io::jsonNumber;
using dem::io::jsonValue;

namespace {

const std::string kStudy = std::string(DEM_SOURCE_DIR) + "/tests/study/tiny_study.yaml";

std::string slurp(const std::string& p) {
  auto t = dem::io::readFile(p);
  REQUIRE(t.ok());
  return *t;
}

// study.csv as maps of column -> text, one per row
std::vector<std::map<std::string, std::string>> readCsv(const std::string& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> head;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> out(1);
    for (char c : l) {
      if (c == ',') out.emplace_back();
      else out.back() += c;
    }
    return out;
  };
  if (!std::getline(in, line)) return rows;
  head = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    REQUIRE(f.size() == head.size());
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < head.size(); ++i) r[head[i]] = f[i];
    rows.push_back(r);
  }
  return rows;
}

bool hasMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("the accuracy study runs two settings and its noise repeats end to end",
          "[study][accuracy]") {
  const fs::path out = fs::path(DEM_BINARY_DIR) / "study_accuracy_out";
  fs::remove_all(out);
  const std::string log = out.string() + ".log";
  auto study = [&](const std::string& logFile) {
    const std::string cmd = std::string(DEM_ACCURACY_STUDY_EXE) + " " + kStudy + " --out " +
                            out.string() + " --jobs 2 --threads 1 > " + logFile + " 2>&1";
    return std::system(cmd.c_str());
  };
  REQUIRE(study(log) == 0);

  // every point's folder holds a finished drag, its estimate and its log
  const char* points[] = {"reference_seed_1", "reference_seed_2", "dt_fraction_0.1",
                          "skin_fraction_0.4"};
  for (const char* p : points) {
    const fs::path d = out / p;
    INFO(d.string());
    for (const char* f : {"summary.json", "point.json", "drag.csv", "log.txt"}) CHECK(fs::exists(d / f));
    const std::string s = slurp((d / "summary.json").string());
    // the keys the study adds to summary.json
    CHECK(jsonNumber(s, "max_overlap_over_d") > 0.0);
    CHECK(jsonNumber(s, "max_overlap_over_d") < 0.05);
    CHECK(jsonNumber(s, "peak_memory_bytes") > 1e6);
    CHECK(jsonNumber(s, "drag_wall_time_s") > 0.0);
    // the CPU-time rate: the process's threads at most keep their cores busy, so it is at
    // least the wall-clock rate over the threads (1 here), and a sane rate
    CHECK(jsonNumber(s, "threads") == 1);
    CHECK(jsonNumber(s, "particle_steps_per_cpu_s") >= 0.9 * jsonNumber(s, "particle_steps_per_s"));
    CHECK(jsonNumber(s, "particle_steps_per_cpu_s") < 1e9);
    // the builds that ran the drag and prepared its bed: this one
    std::string version, bedVersion;
    REQUIRE(jsonValue(s, "engine_version", version));
    REQUIRE(jsonValue(s, "bed_engine_version", bedVersion));
    CHECK(version == dem::sourceVersion());
    CHECK(bedVersion == dem::sourceVersion());
  }
  // the dt point dragged through the reference bed; the skin point prepared its own
  CHECK(fs::exists(out / "reference_seed_1/bed/bed.ckpt"));
  CHECK_FALSE(fs::exists(out / "dt_fraction_0.1/bed"));
  CHECK(fs::exists(out / "skin_fraction_0.4/bed/bed.ckpt"));
  // the skin changes the cost, never the physics: the skin point prepared its own bed and
  // dragged it, and gives the reference run's packing and forces to the last digit
  {
    const std::string ref = slurp((out / "reference_seed_1/summary.json").string());
    const std::string skin = slurp((out / "skin_fraction_0.4/summary.json").string());
    for (const char* k : {"phi0", "Z", "mean_drag_N", "sigma_drag_N", "fmax_over_f10"}) {
      INFO(k);
      CHECK(jsonNumber(skin, k) == jsonNumber(ref, k));
    }
  }

  const auto rows = readCsv((out / "study.csv").string());
  REQUIRE(rows.size() == 4);
  for (const auto& r : rows) {
    INFO(r.at("point"));
    for (const char* c : {"wall_s", "drag_wall_s", "estimated_s", "particle_steps_per_s",
                          "particle_steps_per_cpu_s", "threads",
                          "peak_memory_bytes", "max_overlap_over_d", "mean_drag_N", "sigma_drag_N",
                          "fmax_over_f10", "dev_mean_drag_N", "z_mean_drag_N",
                          "z_sigma_drag_N", "z_fmax_over_f10"})
      CHECK_FALSE(r.at(c).empty());
    // phi_f, the mean over the ranges, is empty exactly where a range's is n/a in the point's
    // summary.json (null with its reason: this 15 mm drag's surface can fall by more than the
    // swept section, issue 41), and its z only where phi_f is a number
    {
      const std::string s = slurp((out / r.at("point") / "summary.json").string());
      bool na = false;
      for (const char* k : {"phi_f_0", "phi_f_1"}) {
        std::string v, why;
        REQUIRE(jsonValue(s, k, v));
        if (v == "null") {
          na = true;
          CHECK(jsonValue(s, std::string(k) + "_invalid_reason", why));
        }
      }
      CHECK(r.at("phi_f").empty() == na);
      if (!r.at("z_phi_f").empty()) CHECK_FALSE(r.at("phi_f").empty());
    }
    CHECK(std::strtod(r.at("mean_drag_N").c_str(), nullptr) > 0.0);
    // the estimate printed before the point ran, and the point's wall time over it: the
    // row's own wall time over its own estimate (to the csv's digits)
    const double ratio = std::strtod(r.at("wall_over_estimate").c_str(), nullptr);
    const double wall = std::strtod(r.at("wall_s").c_str(), nullptr);
    const double est = std::strtod(r.at("estimated_s").c_str(), nullptr);
    CHECK(wall > 0.0);
    CHECK(est > 0.0);
    CHECK(ratio == Approx(wall / est).epsilon(1e-3));
    // the estimate is the one written to the point's folder before it ran, the wall time
    // the one its summary reports
    const fs::path dir = out / r.at("point");
    CHECK(jsonNumber(slurp((dir / "point.json").string()), "estimated_wall_s") ==
          Approx(est).epsilon(1e-6));
    CHECK(jsonNumber(slurp((dir / "summary.json").string()), "wall_time_s") ==
          Approx(wall).epsilon(1e-6));
    if (r.at("setting") != "reference") CHECK((r.at("error") == "0" || r.at("error") == "1"));
  }
  const std::string js = slurp((out / "study.json").string());
  CHECK(jsonNumber(js, "noise_repeats") == 2);
  CHECK(jsonNumber(js, "finished") == 4);
  CHECK(jsonNumber(js, "noise_spread_mean_drag_N") > 0.0);
  std::string missing;
  REQUIRE(jsonValue(js, "missing", missing));
  CHECK(missing.empty());
  if (hasMatplotlib()) {
    CHECK(fs::exists(out / "accuracy.png"));
    // the generated page names every point
    const fs::path md = out / "accuracy.md";
    const std::string doc = "/usr/bin/python3 " + std::string(DEM_SOURCE_DIR) +
                            "/tools/make_accuracy_doc.py --data " + out.string() + " --out " +
                            md.string() + " > " + log + "_doc 2>&1";
    REQUIRE(std::system(doc.c_str()) == 0);
    const std::string text = slurp(md.string());
    for (const char* p : points) CHECK(text.find(p) != std::string::npos);
  }

  // a second call keeps every finished point, and its log: the second run's lines are added
  // under their own heading, after the first run's
  const std::string before = slurp((out / "reference_seed_1/summary.json").string());
  const std::string logBefore = slurp((out / "reference_seed_1/log.txt").string());
  REQUIRE(logBefore.find("run started") != std::string::npos);
  REQUIRE(study(log + "2") == 0);
  CHECK(slurp((out / "reference_seed_1/summary.json").string()) == before);
  const std::string logAfter = slurp((out / "reference_seed_1/log.txt").string());
  CHECK(logAfter.rfind(logBefore, 0) == 0);
  CHECK(logAfter.size() > logBefore.size());
  CHECK(logAfter.find("run started", logBefore.size()) != std::string::npos);

  // placing scenes on the study: the reference is at the reference, a stiffer k_n is outside
  auto st = dem::loadAccuracyStudy(kStudy);
  REQUIRE(st.ok());
  auto at = dem::placeOnAccuracyStudy(st->base, dem::fallingBedSizes(*st->base.scene.model, st->base.scene.bed.falling),
                                      (out / "study.csv").string());
  REQUIRE(at.ok());
  REQUIRE(at->size() == 7);  // header, dt, k_n, size, skin, effects, pair results
  for (std::size_t k = 1; k < at->size(); ++k) {
    INFO((*at)[k].text);
    CHECK((*at)[k].text.find("not studied") == std::string::npos);
  }
  // the study ran in the build's default precision: the scene's is its reference
  CHECK((*at)[6].text.find(std::string("pair_results   ") +
                           dem::pairResultPrecisionName(dem::defaultPairResultPrecision()) +
                           ": the study's reference") != std::string::npos);
  CHECK_FALSE((*at)[6].warning);
  // the other precision, which this study did not run, is said to be not studied
  dem::AccuracyPoint other = st->points.front();
  other.s.pairResults = other.s.pairResults == dem::PairResultPrecision::Single
                            ? dem::PairResultPrecision::Double
                            : dem::PairResultPrecision::Single;
  auto otherCfg = dem::pointConfig(*st, other);
  REQUIRE(otherCfg.ok());
  auto otherAt = dem::placeOnAccuracyStudy(*otherCfg, dem::fallingBedSizes(*otherCfg->scene.model, otherCfg->scene.bed.falling),
                                           (out / "study.csv").string());
  REQUIRE(otherAt.ok());
  REQUIRE(otherAt->size() == 7);
  CHECK((*otherAt)[6].warning);
  CHECK((*otherAt)[6].text.find("not studied") != std::string::npos);
  dem::AccuracyPoint stiff = st->points.front();
  stiff.s.kn *= 100.0;
  auto cfg = dem::pointConfig(*st, stiff);
  REQUIRE(cfg.ok());
  auto far = dem::placeOnAccuracyStudy(*cfg, dem::fallingBedSizes(*cfg->scene.model, cfg->scene.bed.falling),
                                       (out / "study.csv").string());
  REQUIRE(far.ok());
  CHECK((*far)[2].warning);
  CHECK((*far)[2].text.find("not studied") != std::string::npos);
  // a bed read from a file: its sizes are read before the run, so a file of the study's own
  // sizes sits at the reference (D50 3 mm, from the uniform 2.8-3.2 mm), one of larger
  // particles outside the studied sizes, with a warning
  dem::PlateDragConfig fileScene = st->base;
  dem::BedSpec& fileBed = fileScene.scene.bed;
  fileBed.source = dem::BedSpec::Source::File;
  fileBed.file.material = fileBed.falling.material;
  fileBed.falling = dem::FallingBedSpec{};
  const auto placeFile = [&](const std::string& name, double dMm) {
    const fs::path path = out / name;
    std::ofstream(path) << "x y z radius\n0.01 0.01 0.005 " << 0.5e-3 * (dMm - 0.2) << "\n"
                        << "0.02 0.01 0.005 " << 0.5e-3 * dMm << "\n"
                        << "0.03 0.01 0.005 " << 0.5e-3 * (dMm + 0.2) << "\n";
    fileBed.file.path = path.string();
    auto sizes = dem::bedSizes(fileScene.scene);
    REQUIRE(sizes.ok());
    auto notes = dem::placeOnAccuracyStudy(fileScene, *sizes, (out / "study.csv").string());
    REQUIRE(notes.ok());
    REQUIRE(notes->size() == 7);  // header, five settings, pair results
    return *notes;
  };
  const auto same = placeFile("same_sizes.txt", 3.0);
  CHECK(same[2].text.find("the study's reference") != std::string::npos);  // k_n
  INFO(same[3].text);
  CHECK(same[3].text.find("3 mm: the study's reference") != std::string::npos);
  CHECK_FALSE(same[3].warning);
  const auto larger = placeFile("larger.txt", 4.5);
  INFO(larger[3].text);
  CHECK(larger[3].text.find("4.5 mm: not studied") != std::string::npos);
  CHECK(larger[3].warning);
  // a missing study file is an error the CLI reports in one line
  CHECK_FALSE(dem::placeOnAccuracyStudy(st->base, dem::fallingBedSizes(*st->base.scene.model, st->base.scene.bed.falling),
                                        (out / "none.csv").string())
                   .ok());

  // --collect --keep: points whose folders are gone come back from a kept study.csv, their
  // measures as kept and their deviations computed again, here against the same reference
  // and noise, so every cell is as before, to the digit (deviations are computed from the
  // measures as study.csv prints them, for run and kept points alike)
  const fs::path keptCsv = out.string() + "_kept.csv";
  fs::copy_file(out / "study.csv", keptCsv, fs::copy_options::overwrite_existing);
  const auto full = readCsv(keptCsv.string());
  auto collect = [&](const fs::path& keptFile, const std::string& logFile) {
    const std::string cmd = std::string(DEM_ACCURACY_STUDY_EXE) + " " + kStudy + " --out " +
                            out.string() + " --collect --no-plots --keep " + keptFile.string() +
                            " > " + logFile + " 2>&1";
    return std::system(cmd.c_str());
  };
  fs::remove_all(out / "reference_seed_2");
  fs::remove_all(out / "skin_fraction_0.4");
  REQUIRE(collect(keptCsv, log + "k") == 0);
  {
    const auto merged = readCsv((out / "study.csv").string());
    REQUIRE(merged.size() == full.size());
    for (std::size_t i = 0; i < merged.size(); ++i) {
      INFO(merged[i].at("point"));
      const bool gone = merged[i].at("point") == "reference_seed_2" || merged[i].at("point") == "skin_fraction_0.4";
      CHECK(merged[i].at("source") == (gone ? "kept" : "run"));
      for (const auto& [col, text] : full[i]) {
        INFO(col);
        if (col != "source") CHECK(merged[i].at(col) == text);
      }
    }
    const std::string j = slurp((out / "study.json").string());
    CHECK(jsonNumber(j, "kept") == 2);
    CHECK(jsonNumber(j, "noise_repeats") == 2);
    CHECK(jsonNumber(j, "noise_spread_mean_drag_N") == jsonNumber(js, "noise_spread_mean_drag_N"));
  }
  // a file that rewrites one cell of a row: returns the row's line in the file
  auto rewrite = [&](const fs::path& to, const std::string& point, const std::string& col,
                     const std::string& value) {
    std::ifstream in(keptCsv);
    std::ofstream o(to);
    std::string line, head;
    std::getline(in, head);
    o << head << "\n";
    std::vector<std::string> names(1);
    for (char c : head) c == ',' ? (void)names.emplace_back() : (void)(names.back() += c);
    int at = 0;
    for (int ln = 2; std::getline(in, line); ++ln) {
      std::vector<std::string> f(1);
      for (char c : line) c == ',' ? (void)f.emplace_back() : (void)(f.back() += c);
      if (f[0] == point) {
        at = ln;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (names[k] == col) f[k] = value;
      }
      for (std::size_t k = 0; k < f.size(); ++k) o << (k ? "," : "") << f[k];
      o << "\n";
    }
    return at;
  };
  // a kept time-step point measured on another reference bed is refused, and named as missing
  const fs::path otherBed = out.string() + "_kept_other_bed.csv";
  rewrite(otherBed, "dt_fraction_0.1", "phi0", "0.5");
  fs::remove_all(out / "dt_fraction_0.1");
  CHECK(collect(otherBed, log + "b") != 0);
  {
    const std::string text = slurp(log + "b");
    CHECK(text.find("not kept     dt_fraction_0.1: dragged through another reference bed") != std::string::npos);
    CHECK(text.find("missing      dt_fraction_0.1") != std::string::npos);
    CHECK(readCsv((out / "study.csv").string()).size() == full.size() - 1);
    std::string refused;
    REQUIRE(jsonValue(slurp((out / "study.json").string()), "refused_kept", refused));
    CHECK(refused.find("dt_fraction_0.1") != std::string::npos);
  }
  // a kept row that is not the study's point of that name is an error naming file and line
  const fs::path otherSeed = out.string() + "_kept_other_seed.csv";
  const int line = rewrite(otherSeed, "reference_seed_2", "seed", "7");
  REQUIRE(line > 1);
  CHECK(collect(otherSeed, log + "s") != 0);
  CHECK(slurp(log + "s").find(otherSeed.string() + ":" + std::to_string(line) + ": point "
                              "'reference_seed_2' has setting reference = 2, seed 7") != std::string::npos);
  // a file that is not a study.csv, and --keep on a run that would start the kept points again
  const fs::path notStudy = out.string() + "_not_study.csv";
  std::ofstream(notStudy) << "a,b\n1,2\n";
  CHECK(collect(notStudy, log + "n") != 0);
  CHECK(slurp(log + "n").find(notStudy.string() + ":1: no column 'point'") != std::string::npos);
  const std::string run = std::string(DEM_ACCURACY_STUDY_EXE) + " " + kStudy + " --out " +
                          out.string() + " --keep " + keptCsv.string() + " > " + log + "r 2>&1";
  CHECK(std::system(run.c_str()) != 0);
  CHECK(slurp(log + "r").find("--keep goes with --collect") != std::string::npos);
}

TEST_CASE("a scene is placed on the study of its own scene, else on the nearest bed size",
          "[study]") {
  const fs::path dir =
      fs::temp_directory_path() / ("dem_choose_study_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // a study.csv with its reference row (and a non-reference row before it)
  auto study = [&](const std::string& name, const std::string& scene, long particles) {
    const std::string p = (dir / (name + ".csv")).string();
    std::ofstream o(p);
    o << "point,scene,is_reference,particles\n"
      << "dt_0.3," << scene << ",0,1\n"
      << "reference_seed_1," << scene << ",1," << particles << "\n";
    return p;
  };
  const std::string small = study("small", "plate-drag-small", 8489);
  const std::string medium = study("medium", "plate-drag-medium", 89320);
  const std::string junk = (dir / "junk.csv").string();
  std::ofstream(junk) << "a,b\n1,2\n";
  const std::vector<std::string> all{junk, small, medium, (dir / "missing.csv").string()};

  // the same scene wins whatever the bed size
  auto same = dem::chooseAccuracyStudy("plate-drag-medium", 1000, all);
  REQUIRE(same.ok());
  CHECK(same->path == medium);
  CHECK(same->why.find("this scene") != std::string::npos);
  // another scene: the nearest bed by ratio (30,000 is 3.5x from 8,489 and 3.0x from 89,320)
  auto near = dem::chooseAccuracyStudy("my-blade", 30000, all);
  REQUIRE(near.ok());
  CHECK(near->path == medium);
  CHECK(near->why.find("89320 particles") != std::string::npos);
  auto nearSmall = dem::chooseAccuracyStudy("my-blade", 20000, all);
  REQUIRE(nearSmall.ok());
  CHECK(nearSmall->path == small);
  // no particle count: the first readable study, and the junk is skipped, not chosen
  auto first = dem::chooseAccuracyStudy("my-blade", 0, all);
  REQUIRE(first.ok());
  CHECK(first->path == small);
  // nothing readable: an error that names each file and why it was skipped
  auto none = dem::chooseAccuracyStudy("my-blade", 100, {junk, (dir / "missing.csv").string()});
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message.find("junk.csv (not a study.csv)") != std::string::npos);
  CHECK(none.error().message.find("missing.csv (not readable)") != std::string::npos);
  fs::remove_all(dir);
}
