// The rule of issue 41 for what a drag reports: a measure that cannot be computed is null in
// summary.json with <key>_invalid_reason beside it, never 0 and never a number from an empty
// set. Each of summary.json's measures is forced into its empty or degenerate case here, and
// the audit at the end lists every key the summary has, so a key added later without a case
// fails it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "study/plate_drag_checks.hpp"
#include "study/plate_drag_phases.hpp"

namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// a drag over X = 0-20 mm with the steady window 10-20 mm and the yield distance 5 mm
dem::PlateDragSpec spec() {
  dem::PlateDragSpec d;
  d.depth = 0.01;
  d.steadyFrom = 0.010;
  d.steadyTo = 0.020;
  d.yieldDistance = 0.005;
  d.phiRanges = {{0.0, 0.004}, {0.004, 0.008}};
  return d;
}

std::vector<dem::DragSample> series(const std::vector<double>& X, const std::vector<double>& F) {
  std::vector<dem::DragSample> s;
  for (std::size_t k = 0; k < X.size(); ++k) s.push_back({double(k) * 0.01, X[k], F[k], 0, 0});
  return s;
}

// ten 2 mm bins over a 20 mm container, flat at 30 mm, with the particle volume
dem::SurfaceProfile flat() {
  dem::SurfaceProfile p;
  for (int i = 0; i < 10; ++i) {
    p.x.push_back(0.001 + 0.002 * i);
    p.h.push_back(0.03);
    p.hFull.push_back(0.03);
    p.volume.push_back(1e-6);
  }
  return p;
}

dem::SweptSection section() {
  dem::SweptSection s;
  s.x0 = 0.004;
  s.width = 0.005;
  s.containerWidth = 0.02;
  return s;
}

dem::PlateDragMeasures measure(const dem::PlateDragSpec& d, const std::vector<dem::DragSample>& s,
                               double phi0 = 0.6, dem::SurfaceProfile after = flat()) {
  return dem::measurePlateDrag(d, phi0, s, flat(), std::move(after), 0.002, section());
}

std::string reason(const dem::PlateDragMeasures& m, const std::string& key) {
  auto it = m.invalid.find(key);
  return it == m.invalid.end() ? std::string() : it->second;
}

}  // namespace

TEST_CASE("a drag series without samples has no force measure, each with its reason",
          "[study][plate_drag][invalid]") {
  const dem::PlateDragMeasures m = measure(spec(), {});
  for (const char* key : {"mean_drag_N", "sigma_drag_N", "sigma_over_mean", "fmax_N", "f10_N",
                          "fmax_over_f10"}) {
    INFO(key);
    CHECK_FALSE(reason(m, key).empty());
  }
  CHECK(std::isnan(m.drag.meanDrag));
  CHECK(std::isnan(m.drag.sigmaDrag));
  CHECK(std::isnan(m.drag.fmax));
  CHECK(std::isnan(m.drag.f10));
  CHECK(m.drag.steadySamples == 0);  // a count: 0 is its value
  CHECK(reason(m, "mean_drag_N").find("no averaged sample in the steady window [10 mm, 20 mm]") !=
        std::string::npos);
}

TEST_CASE("each force measure is n/a in its own degenerate case and a number otherwise",
          "[study][plate_drag][invalid]") {
  const dem::PlateDragSpec d = spec();
  SECTION("a steady window past the samples: no <F_D>, sigma_F or ratio; F_max still measured") {
    const auto m = measure(d, series({0, .002, .004, .006, .008}, {.1, .3, .5, .4, .3}));
    CHECK(std::isnan(m.drag.meanDrag));
    CHECK(reason(m, "mean_drag_N").find("run from X = 0 mm to 8 mm") != std::string::npos);
    CHECK(m.drag.fmax == Approx(0.5));
    CHECK(m.invalid.count("fmax_N") == 0);
  }
  SECTION("one sample in the steady window: a mean, but no spread") {
    const auto m = measure(d, series({0, .004, .006, .015, .025}, {.1, .3, .4, .3, .3}));
    CHECK(m.drag.meanDrag == Approx(0.3));
    CHECK(std::isnan(m.drag.sigmaDrag));
    CHECK(std::isnan(m.drag.sigmaOverMean));
    CHECK(reason(m, "sigma_drag_N").find("no spread") != std::string::npos);
  }
  SECTION("a mean drag of exactly 0: no ratio to it") {
    const auto m = measure(d, series({0, .004, .006, .012, .014}, {.1, .3, .4, .25, -.25}));
    CHECK(m.drag.meanDrag == 0.0);
    CHECK(std::isfinite(m.drag.sigmaDrag));
    CHECK(std::isnan(m.drag.sigmaOverMean));
    CHECK(reason(m, "sigma_over_mean").find("<F_D> is 0") != std::string::npos);
  }
  SECTION("the first sample beyond the yield distance: no F_max, no F_D there") {
    const auto m = measure(d, series({.006, .012, .014}, {.4, .3, .3}));
    CHECK(std::isnan(m.drag.fmax));
    CHECK(std::isnan(m.drag.f10));
    CHECK(std::isnan(m.drag.fmaxOverF10));
    CHECK(reason(m, "fmax_N").find("no averaged sample at X <= the yield distance 5 mm") !=
          std::string::npos);
    CHECK(std::isfinite(m.drag.meanDrag));
  }
  SECTION("a series that ends short of the yield distance: no F_D at it") {
    const auto m = measure(d, series({0, .002, .004}, {.1, .3, .5}));
    CHECK(std::isnan(m.drag.f10));
    CHECK(reason(m, "f10_N").find("ends at X = 4 mm, short of the yield distance 5 mm") !=
          std::string::npos);
  }
  SECTION("F_D of 0 at the yield distance: no ratio to it") {
    const auto m = measure(d, series({0, .004, .006, .012, .014}, {.1, 0, 0, .3, .3}));
    CHECK(m.drag.f10 == 0.0);
    CHECK(std::isnan(m.drag.fmaxOverF10));
    CHECK(reason(m, "fmax_over_f10").find("F_D at the yield distance is 0") != std::string::npos);
  }
}

TEST_CASE("phi_f is n/a for a range without bins, without phi_0, or outside the packings a bed "
          "can have", "[study][plate_drag][invalid]") {
  const auto s = series({0, .004, .006, .012, .014}, {.1, .3, .4, .3, .3});
  dem::PlateDragSpec d = spec();
  SECTION("a range between two bins' centres") {
    d.phiRanges = {{0.0015, 0.0018}};  // x 5.5-5.8 mm: the centres are at 5 and 7 mm
    const auto m = measure(d, s);
    REQUIRE(m.phiF.size() == 1);
    CHECK(std::isnan(m.phiF[0]));
    CHECK(std::isnan(m.phiFCounted[0]));
    CHECK(reason(m, "phi_f_0").find("no profile bin") != std::string::npos);
    CHECK(reason(m, "phi_f_counted_0").find("no profile bin") != std::string::npos);
  }
  SECTION("phi_0 n/a") {
    const auto m = measure(d, s, kNaN);
    CHECK(std::isnan(m.phiF[0]));
    CHECK(reason(m, "phi_f_1") == "phi0 is n/a");
  }
  SECTION("a surface that fell by the whole section") {
    dem::SurfaceProfile after = flat();
    after.hFull[2] = after.hFull[3] = 0.03 - 0.0026;  // W dh = -5.2e-5 m^2, the section 5e-5
    const auto m = measure(d, s, 0.6, after);
    CHECK(std::isnan(m.phiF[0]));
    CHECK(reason(m, "phi_f_0").find("fell by more than the swept section") != std::string::npos);
    CHECK(m.phiF[1] == Approx(0.6));
  }
  SECTION("a balance outside the packings a bed can have") {
    dem::SurfaceProfile after = flat();
    after.hFull[2] = after.hFull[3] = 0.03 - 0.002;  // phi_f = 0.6 x 5 / 1 = 3
    const auto m = measure(d, s, 0.6, after);
    CHECK(std::isnan(m.phiF[0]));
    CHECK(reason(m, "phi_f_0").find("the surface balance gives 3 ") != std::string::npos);
    after.hFull[2] = after.hFull[3] = 0.03 + 0.01;  // phi_f = 0.6 x 5 / 25 = 0.12
    const auto loose = measure(d, s, 0.6, after);
    CHECK(std::isnan(loose.phiF[0]));
    CHECK(reason(loose, "phi_f_0").find("gives 0.12 ") != std::string::npos);
  }
}

TEST_CASE("summary.json writes every n/a measure as null with its reason, and reads it back as "
          "NaN with the reason", "[study][plate_drag][invalid]") {
  auto cfg = dem::loadPlateDragConfig(std::string(DEM_SOURCE_DIR) + "/tests/cli/tiny_plate_drag.yaml");
  REQUIRE(cfg.ok());
  const fs::path dir = fs::path(DEM_BINARY_DIR) / "study_plate_drag_invalid";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // a scene whose bed is read from a file: no packing friction, layers or region
  dem::Scene fileBed = cfg->scene;
  fileBed.bed.source = dem::BedSpec::Source::File;
  dem::PlateDragRun run(cfg->file, fileBed, cfg->drag, {}, dir.string());
  // the probe, never run: no shear band
  auto probe = dem::makeFieldProbe(*cfg->drag.fields, (dir / "fields").string());
  REQUIRE(probe.ok());
  run.probe = probe->get();
  // the measures of an empty series, the bed's phi_0 n/a, no rate, no peak memory
  dem::PlateDragMeasures m = measure(cfg->drag, {}, kNaN);
  dem::PlateDragResult res;
  res.particles = 1000;
  res.dt = 1e-5;
  res.phi0 = kNaN;
  res.invalid["phi0"] = "the bed's packing measure gives 0";
  res.Z = 4.0;
  dem::takeMeasures(m, res);
  res.particleStepsPerSecond = res.particleStepsPerCpuSecond = kNaN;
  res.invalid["particle_steps_per_s"] = res.invalid["particle_steps_per_cpu_s"] = "no drag step ran in this call";
  res.peakMemoryBytes = kNaN;
  res.invalid["peak_memory_bytes"] = "VmHWM was not readable";
  const std::string text = dem::plateDragSummaryJson(run, res, m, "bed");

  // the audit: every key of summary.json, and whether this degenerate summary has it null
  const std::set<std::string> nulls = {
      "phi0", "mean_drag_N", "sigma_drag_N", "sigma_over_mean", "fmax_N", "f10_N",
      "fmax_over_f10", "phi_f_0", "phi_f_1", "phi_f_2", "phi_f_counted_0", "phi_f_counted_1",
      "phi_f_counted_2", "particle_steps_per_s", "particle_steps_per_cpu_s", "mu_s0", "mu_r0",
      "layers", "shear_band_position_m", "shear_band_fwhm_m", "shear_band_fwhm_d50",
      "shear_band_phi_local", "flow_region_extent_m", "peak_memory_bytes"};
  // never null: the settings, counts, times and names (a count of 0 or a time of 0 is a value)
  const std::set<std::string> values = {
      "engine_version", "bed_engine_version", "particles", "dt_s", "pair_results", "steps", "Z",
      "steady_window_m", "phi_f", "phi_f_counted", "wall_time_s", "threads",
      "drag_steps_this_call", "drag_steps_begun_ahead", "yield_distance_m", "tip_depth_m",
      "speed_m_per_s", "bed_region_m", "removed_for_insertion", "steady_samples",
      "shear_band_found", "phi_f_ranges_m", "max_overlap_over_d", "drag_wall_time_s",
      "bed_wall_time_s", "wall_time_covers_all_calls", "bed_folder"};
  std::istringstream in(text);
  std::string line;
  std::set<std::string> seen;
  while (std::getline(in, line)) {
    const std::size_t q0 = line.find('"'), q1 = line.find("\": ", q0 + 1);
    if (q0 == std::string::npos || q1 == std::string::npos) continue;
    const std::string key = line.substr(q0 + 1, q1 - q0 - 1);
    if (key.size() > 15 && key.compare(key.size() - 15, 15, "_invalid_reason") == 0) continue;
    seen.insert(key);
    INFO(key << " in\n" << text);
    const bool isNull = line.find("\": null") != std::string::npos;
    CHECK((nulls.count(key) + values.count(key)) == 1);  // every key is audited
    CHECK(isNull == (nulls.count(key) == 1));
    if (isNull) {
      std::string why;
      CHECK(dem::io::jsonValue(text, key + "_invalid_reason", why));
      CHECK(why.size() > 10);
    }
  }
  for (const auto& k : nulls) CHECK(seen.count(k) == 1);
  // the lists hold null where their elements are n/a
  std::string v;
  REQUIRE(dem::io::jsonValue(text, "bed_region_m", v));
  CHECK(v == "[null, null, null, null, null, null]");
  CHECK(dem::io::jsonValue(text, "bed_region_m_invalid_reason", v));

  // read back: NaN, never 0, with the reasons
  const std::string path = (dir / "summary.json").string();
  std::ofstream(path) << text;
  const dem::PlateDragResult back = dem::readFinishedPlateDrag(path, cfg->drag);
  CHECK(std::isnan(back.meanDrag));
  CHECK(std::isnan(back.phi0));
  CHECK(std::isnan(back.phiF[2]));
  CHECK(back.invalid.at("mean_drag_N") == m.invalid.at("mean_drag_N"));
  CHECK(back.invalid.at("phi0") == "the bed's packing measure gives 0");
  fs::remove_all(dir);
}

TEST_CASE("a sweep fits only the packings measured, and says why phi_c is n/a without two",
          "[study][plate_drag][invalid]") {
  auto cfg = dem::loadPlateDragConfig(std::string(DEM_SOURCE_DIR) + "/tests/cli/tiny_plate_drag.yaml");
  REQUIRE(cfg.ok());
  REQUIRE(cfg->sweep.size() == 2);
  const fs::path dir = fs::path(DEM_BINARY_DIR) / "study_plate_drag_invalid_sweep";
  fs::remove_all(dir);
  // two finished packings, read back by --collect: the second's phi_f of the last range n/a
  const char* summaries[2] = {
      "{\n  \"phi0\": 0.62,\n  \"Z\": 4.1,\n  \"mean_drag_N\": 0.5,\n  \"phi_f_0\": 0.6,\n"
      "  \"phi_f_1\": 0.6,\n  \"phi_f_2\": 0.61\n}\n",
      "{\n  \"phi0\": 0.58,\n  \"Z\": 3.9,\n  \"mean_drag_N\": null,\n  \"mean_drag_N_invalid_reason\": "
      "\"no averaged sample, in short\",\n  \"phi_f_0\": 0.6,\n  \"phi_f_1\": 0.6,\n  \"phi_f_2\": null,\n"
      "  \"phi_f_2_invalid_reason\": \"no profile bin\"\n}\n"};
  for (int k = 0; k < 2; ++k) {
    fs::create_directories(dir / ("packing_" + std::to_string(k)));
    std::ofstream((dir / ("packing_" + std::to_string(k)) / "summary.json").string()) << summaries[k];
  }
  dem::PlateDragOptions opt;
  opt.outDir = dir.string();
  opt.quiet = true;
  opt.collectOnly = true;
  auto r = dem::runPlateDragSweep(*cfg, opt);
  REQUIRE(r.ok());
  CHECK(std::isnan(r->phiC));
  CHECK(r->phiCInvalid.find("fewer than two packings") != std::string::npos);
  auto fit = dem::io::readFile((dir / "sweep_fit.json").string());
  REQUIRE(fit.ok());
  CHECK(fit->find("\"phi_c\": null") != std::string::npos);
  CHECK(fit->find("\"phi_c_invalid_reason\": \"fewer than two packings") != std::string::npos);
  // sweep.csv: an empty cell where a measure is n/a, and the reasons in the row's last column
  auto csv = dem::io::readFile((dir / "sweep.csv").string());
  REQUIRE(csv.ok());
  INFO(*csv);
  CHECK(csv->find(",invalid\n") != std::string::npos);
  CHECK(csv->find("0.58,3.9,,") != std::string::npos);
  CHECK(csv->find("\"mean_drag_N: no averaged sample, in short; phi_f_2: no profile bin\"") !=
        std::string::npos);
  CHECK(csv->find("nan") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a null in a summary reads as NaN, and a string with commas whole",
          "[study][plate_drag][invalid]") {
  const std::string t = "{\n  \"a\": null,\n  \"b\": 2.5,\n  \"c\": \"x, y\",\n  \"d\": [1, null]\n}\n";
  CHECK(std::isnan(dem::io::jsonNumber(t, "a")));
  CHECK(dem::io::jsonNumber(t, "b") == 2.5);
  CHECK(dem::io::jsonNumber(t, "missing", 7.0) == 7.0);
  std::string v;
  REQUIRE(dem::io::jsonValue(t, "c", v));
  CHECK(v == "x, y");
  REQUIRE(dem::io::jsonValue(t, "d", v));
  CHECK(v == "[1, null]");
}

TEST_CASE("the drag's CSVs hold no made-up rows: an empty series is drag.csv's header alone, "
          "and a surface without particles stands at the floor", "[study][plate_drag][invalid]") {
  CHECK(dem::dragCsv({}) == "t_s,X_m,Fx_N,Fy_N,Fz_N\n");
  // a column without particles: the surface is the container's floor (nothing above it), a
  // height, not a missing value; and no particle volume
  dem::ParticleState none;
  dem::Aabb box{dem::Vec3(0, 0, 0.001), dem::Vec3(0.02, 0.01, 0.05)};
  dem::SurfaceProfile p = dem::surfaceProfile(none, box, 0.005, 0.005, 0.002);
  dem::countParticleVolume(none, box, p);
  REQUIRE(p.x.size() == 10);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    CHECK(p.h[i] == 0.001);
    CHECK(p.hFull[i] == 0.001);
    CHECK(p.volume[i] == 0.0);
  }
  CHECK(dem::profileCsv(p).find("nan") == std::string::npos);
}
