// The plate drag's checks before its first step (engine/study/plate_drag_checks.hpp): the two
// scenes of issue 41 are refused at loading, naming file, line, key and value; the shipped
// scenes are not; the sample counts the checks work out are the ones a drag records.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "analysis/drag_series.hpp"
#include "dem/studies/plate_drag.hpp"
#include "study/plate_drag_checks.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = DEM_SOURCE_DIR;

// The scene of issue 41: 15,000 beads of 6 mm (a bed about 96 mm deep) in a 260 x 120 mm box,
// with the plate_drag lines given.
std::string issueScene(const std::string& name, const std::string& drag) {
  const fs::path dir = fs::path(DEM_BINARY_DIR) / "study_plate_drag_checks";
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << R"(name: issue-41
materials:
  - {name: glass, density: 2610}
  - {name: wall}
  - {name: plate}
interactions:
  - {pair: [glass, glass], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, plate], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls, tools]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [260, 120, 160]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 15000
    region: {lo_mm: [0, 0, 3], hi_mm: [260, 120, 400]}
    sizes: {fixed: {d_mm: 6}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.3
    relax_kinetic: 1.0e-8
    max_relax_time: 0.4
tools:
  - name: plate
    mesh: )" + kSrc + R"(/meshes/plate_small.stl
    scale: 0.001
    material: plate
    position_mm: [40, 60, 0]
time_step: {fraction_of_contact_time: 0.16}
output: {directory: out/issue-41, progress_interval: 0}
plate_drag:
  tool: plate
)" + drag;
  return path;
}

// the drag keys of issue 41's scene but for those the test gives
std::string dragKeys(const std::string& depth, const std::string& speedRamp,
                     const std::string& window, const std::string& rate) {
  return "  depth_mm: " + depth + "\n" + speedRamp + "  distance_mm: 150\n" +
         "  steady_window_mm: " + window + "\n  yield_distance_mm: 12\n  average_rate: " + rate +
         "\n  phi_f_ranges_mm: [[20, 60], [60, 100]]\n";
}

}  // namespace

TEST_CASE("a plate deeper than the bed is refused at loading, naming the key and the bed's "
          "height", "[study][plate_drag][checks]") {
  // issue 41: depth_mm 200 in a bed 96 mm deep dragged the plate through the floor
  const std::string path =
      issueScene("deep", dragKeys("200", "  speed: 0.1\n  ramp_time: 0.1\n", "[100, 150]", "200"));
  auto cfg = dem::loadPlateDragConfig(path);
  REQUIRE_FALSE(cfg.ok());
  const std::string& msg = cfg.error().message;
  INFO(msg);
  // the file, the line of the key, the key as written, its value, what would be valid
  CHECK(std::regex_search(msg, std::regex(path + ":[0-9]+: plate_drag\\.depth_mm: 200 mm: ")));
  CHECK(msg.find("expected a depth below") != std::string::npos);
  // a shallower plate in the same bed is accepted
  const std::string ok =
      issueScene("shallow", dragKeys("60", "  speed: 0.1\n  ramp_time: 0.1\n", "[100, 150]", "200"));
  auto good = dem::loadPlateDragConfig(ok);
  INFO((good.ok() ? std::string() : good.error().message));
  CHECK(good.ok());
}

TEST_CASE("a steady window that holds no averaged sample at the drag's speed is refused at "
          "loading, naming the travel per sample", "[study][plate_drag][checks]") {
  // issue 41: at 3 m/s one 5 ms average spans 15 mm, so [20, 30] mm held no sample
  const std::string path = issueScene(
      "fast", dragKeys("60", "  speed: 3.0\n  ramp_time: 0.005\n", "[20, 30]", "200"));
  auto cfg = dem::loadPlateDragConfig(path);
  REQUIRE_FALSE(cfg.ok());
  const std::string& msg = cfg.error().message;
  INFO(msg);
  CHECK(std::regex_search(msg, std::regex(path + ":[0-9]+: plate_drag\\.steady_window_mm: \\[20, 30\\] mm holds [01] averaged samples")));
  // V / rate = 15 mm, a little more for the whole steps a window takes
  CHECK(std::regex_search(msg, std::regex(", 15(\\.0[0-9])? mm of travel per sample")));
  CHECK(msg.find("expected at least 10") != std::string::npos);
  // the yield window [0, 12] mm holds too few as well, and says so on its own line
  CHECK(std::regex_search(msg, std::regex("\n" + path + ":[0-9]+: plate_drag\\.yield_distance_mm: 12 mm")));
}

TEST_CASE("a drag faster than quasi-static is run with a warning, which can be made an error",
          "[study][plate_drag][checks]") {
  // 1 m/s at 60 mm: Froude 1.7; the windows hold enough samples at 2000 Hz
  const std::string path = issueScene(
      "quick", dragKeys("60", "  speed: 1.0\n  ramp_time: 0.01\n", "[60, 150]", "2000"));
  auto cfg = dem::loadPlateDragConfig(path);
  REQUIRE(cfg.ok());
  REQUIRE(cfg->warnings.size() == 1);
  CHECK(std::regex_search(cfg->warnings[0], std::regex(path + ":[0-9]+: plate_drag\\.speed: 1 m/s: Froude number")));
  const dem::PlateDragFindings f = dem::checkPlateDragConfig(*cfg);
  CHECK_FALSE(f.refuses(false));
  CHECK(f.refuses(true));
  // runPlateDrag refuses it with the flag before preparing anything
  dem::PlateDragOptions opt;
  opt.outDir = (fs::path(DEM_BINARY_DIR) / "study_plate_drag_checks" / "quick_out").string();
  fs::remove_all(opt.outDir);
  opt.quiet = true;
  opt.warningsAreErrors = true;
  auto r = dem::runPlateDrag(*cfg, opt);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("plate_drag.speed") != std::string::npos);
  CHECK_FALSE(fs::exists(fs::path(opt.outDir) / "bed"));
}

TEST_CASE("the drag path, the ranges and the bins are checked against the container",
          "[study][plate_drag][checks]") {
  auto base = dem::loadPlateDragConfig(kSrc + "/tests/study/tiny_scene.yaml");
  REQUIRE(base.ok());
  auto refusedFor = [&](dem::PlateDragSpec d) {
    dem::PlateDragConfig c = *base;
    c.drag = d;
    std::string errors;  // (the tiny scene's Froude warning aside)
    for (const std::string& e : dem::checkPlateDragConfig(c).errors) errors += e + "\n";
    return errors;
  };
  const dem::PlateDragSpec d = base->drag;
  // the tiny scene: a 50 mm container, the plate's front at 12.5 mm, 8 mm deep: a drag up to
  // 29.5 mm leaves a tip depth of clearance
  {
    dem::PlateDragSpec far = d;
    far.distance = 0.032;
    far.steadyTo = 0.032;
    const std::string m = refusedFor(far);
    INFO(m);
    CHECK(m.find("plate_drag.distance_mm: 32 mm: the plate's front ends at x = 44.5 mm") !=
          std::string::npos);
    CHECK(m.find("a distance up to 29.5 mm") != std::string::npos);
  }
  {
    dem::PlateDragSpec r = d;
    r.phiRanges = {{0.0, 0.005}, {0.010, 0.020}};  // beyond the 15 mm drag
    const std::string m = refusedFor(r);
    INFO(m);
    CHECK(m.find("plate_drag.phi_f_ranges_mm[1]: [10, 20] mm reaches beyond the swept region") !=
          std::string::npos);
  }
  {
    dem::PlateDragSpec r = d;
    r.phiRanges = {{0.0020, 0.0025}};  // between two 2 mm bins' centres (at 1.0 and 3.0 mm from the start)
    const std::string m = refusedFor(r);
    INFO(m);
    CHECK(m.find("plate_drag.phi_f_ranges_mm[0]: [2, 2.5] mm holds no profile bin") != std::string::npos);
  }
  {
    dem::PlateDragSpec r = d;  // a third range, past the two the file lists: named like them
    r.phiRanges.push_back({0.0020, 0.0025});
    const std::string m = refusedFor(r);
    INFO(m);
    CHECK(m.find("plate_drag.phi_f_ranges_mm[2]: [2, 2.5] mm holds no profile bin") != std::string::npos);
  }
  CHECK(refusedFor(d).empty());
}

TEST_CASE("every shipped plate-drag scene passes the checks", "[study][plate_drag][checks]") {
  for (const char* name : {"plate_drag_small.yaml", "plate_drag_medium.yaml", "paper_full.yaml",
                           "liggghts_small.yaml", "liggghts_small_timing.yaml"}) {
    INFO(name);
    auto cfg = dem::loadPlateDragConfig(kSrc + "/configs/" + name);
    INFO((cfg.ok() ? std::string() : cfg.error().message));
    CHECK(cfg.ok());
    if (cfg.ok()) {
      INFO((cfg->warnings.empty() ? std::string() : cfg->warnings[0]));
      CHECK(cfg->warnings.empty());
    }
  }
  for (const char* name : {"tests/study/tiny_scene.yaml", "tests/cli/tiny_plate_drag.yaml"}) {
    INFO(name);
    auto cfg = dem::loadPlateDragConfig(kSrc + "/" + name);
    INFO((cfg.ok() ? std::string() : cfg.error().message));
    CHECK(cfg.ok());
  }
}

TEST_CASE("the samples the checks expect are the windows DragAverager makes",
          "[study][plate_drag][checks]") {
  // the paper's drag: 0.1 m/s after a 0.1 s ramp (5 mm), 360 mm at 200 Hz: 0.5 mm per sample
  dem::PlateDragSpec d;
  d.speed = 0.1;
  d.rampTime = 0.1;
  d.distance = 0.36;
  d.steadyFrom = 0.26;
  d.steadyTo = 0.36;
  d.yieldDistance = 0.01;
  d.averageRate = 200;
  const dem::ExpectedSamples e = dem::expectedSamples(d);
  CHECK(e.travelPerSample == Approx(5e-4).epsilon(1e-12));
  // 3.65 s of drag: 730 windows; after the ramp's 20 windows they are centred at 5.25 mm,
  // 5.75 mm, ...: 200 in [260, 360] mm but for the last, centred at 359.75 mm
  CHECK(e.total == 730);
  CHECK(e.steady == 200);
  CHECK(e.lastX == Approx(0.35975).epsilon(1e-9));
  // the ramp's 20 windows hold X < 5 mm, then 10 more up to 9.75 mm
  CHECK(e.yield == 30);
  // against the averager itself, stepped at a dt that does not divide the window: each
  // window is 295 steps, 5.015 ms
  const double dt = 1.7e-5;
  const dem::ExpectedSamples q = dem::expectedSamples(d, dt);
  dem::DragAverager avg(d.averageRate);
  for (double t = dt; t <= 3.65 + 1e-12; t += dt) {
    const double X = t < d.rampTime ? 0.5 * d.speed * t * t / d.rampTime
                                    : 0.5 * d.speed * d.rampTime + d.speed * (t - d.rampTime);
    avg.add(t, dt, X, 1.0, 0.0, 0.0);
  }
  const dem::DragSummary s = dem::summarizeDrag(avg.samples(), d.steadyFrom, d.steadyTo, d.yieldDistance);
  CHECK(std::abs(s.steadySamples - q.steady) <= 1);
  CHECK(std::abs(int(avg.samples().size()) - q.total) <= 1);
  CHECK(std::abs(int(avg.samples().size()) - e.total) == 3);  // 727 windows of 5.015 ms
}
