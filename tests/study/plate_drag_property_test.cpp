// A property of the plate drag (issue 41): any drag a scene may ask for, valid YAML but
// random in its depth, speed, ramp, windows, rate, ranges and bins, is either refused before
// it runs, with a message that names a plate_drag key, or finishes with every number in
// summary.json finite and physically possible, or null with its reason beside it. Random
// drags of a few millimetres through one tiny bed prepared once; seeded, so every run of the
// test draws the same drags.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "io/binary_io.hpp"
#include "study/plate_drag_checks.hpp"
#include "study/plate_drag_phases.hpp"

namespace fs = std::filesystem;

namespace {

// uniform in [0, 1) from the generator's bits, the same on every standard library
struct Draw {
  std::mt19937_64 rng;
  double u() { return double(rng() >> 11) * 0x1.0p-53; }
  double in(double a, double b) { return a + (b - a) * u(); }
  double logIn(double a, double b) { return std::exp(in(std::log(a), std::log(b))); }
};

// A random drag for the tiny scene (tests/study/tiny_scene.yaml: a bed about 12 mm deep in
// a 50 mm container, the plate's front at 12.5 mm), within what the YAML reader accepts: a
// window and ranges inside the distance, a yield distance no longer than it. At most 80 ms of
// drag, so that a few hundred fit in the suite.
dem::PlateDragSpec randomDrag(Draw& r, const dem::PlateDragSpec& base) {
  dem::PlateDragSpec d = base;
  d.depth = r.in(1e-3, 16e-3);
  d.speed = r.logIn(0.05, 1.5);
  d.rampTime = r.u() < 0.2 ? 0.0 : r.in(0.0, 0.02);
  d.relaxTime = 0.002;
  const double longest = d.speed * std::max(0.0, 0.08 - 0.5 * d.rampTime);
  d.distance = std::max(0.5e-3, std::min(r.in(2e-3, 14e-3), longest));
  d.averageRate = r.logIn(400.0, 10000.0);
  d.steadyFrom = r.in(0.0, 0.6) * d.distance;
  d.steadyTo = d.steadyFrom + r.in(0.3, 1.0) * (d.distance - d.steadyFrom);
  d.yieldDistance = r.in(0.2, 1.0) * d.distance;
  d.phiRanges.clear();
  const int ranges = 1 + int(r.u() * 3.0);
  for (int k = 0; k < ranges; ++k) {
    const double a = r.in(0.0, 0.6) * d.distance;
    d.phiRanges.push_back({a, a + r.in(0.3, 1.0) * (d.distance - a)});
  }
  d.profileBin = r.u() < 0.3 ? 0.0 : r.in(0.5e-3, 4e-3);
  d.checkpointInterval = 0.0;
  d.fields.reset();
  if (r.u() < 0.1) {  // now and then the field probe, over the steady window or its own
    dem::FieldSpec f;
    f.rate = 400.0;
    f.sectionEvery = 0;
    if (r.u() < 0.5) {
      f.windowFrom = r.in(0.0, 0.5) * d.distance;
      f.windowTo = f.windowFrom + r.in(0.1, 1.0) * (d.distance - f.windowFrom);
    }
    d.fields = f;
  }
  return d;
}

// summary.json's top-level "key": value pairs, as written (one per line)
std::map<std::string, std::string> summaryValues(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t q0 = line.find('"'), q1 = line.find("\": ", q0 + 1);
    if (q0 == std::string::npos || q1 == std::string::npos) continue;
    std::string v = line.substr(q1 + 3);
    if (!v.empty() && v.back() == ',') v.pop_back();
    out[line.substr(q0 + 1, q1 - q0 - 1)] = v;
  }
  return out;
}

bool isPacking(const std::string& key) {
  return key == "phi0" || key.rfind("phi_f_", 0) == 0 || key == "shear_band_phi_local";
}
bool isCount(const std::string& key) {
  for (const char* k : {"particles", "steps", "removed_for_insertion", "steady_samples",
                        "drag_steps_this_call", "drag_steps_begun_ahead", "threads", "layers"})
    if (key == k) return true;
  return false;
}

// Every number finite and possible, or null with its reason: the failures, one per line.
std::string auditSummary(const std::map<std::string, std::string>& s) {
  std::string bad;
  auto fail = [&](const std::string& key, const std::string& why) {
    bad += key + " = " + s.at(key) + ": " + why + "\n";
  };
  auto reasoned = [&](const std::string& key) {
    auto it = s.find(key + "_invalid_reason");
    return it != s.end() && it->second.size() > 2;  // a quoted, non-empty string
  };
  for (const auto& [key, v] : s) {
    if (v.empty() || v[0] == '"' || v == "true" || v == "false") continue;
    if (v == "null") {
      if (!reasoned(key)) fail(key, "null without a reason");
      continue;
    }
    if (v[0] == '[') {  // a list: each element a number, or null with the key's (or the
                        // element's: phi_f_K) reason
      std::istringstream items(v.substr(1, v.size() - 2));
      std::string item;
      for (int k = 0; std::getline(items, item, ','); ++k) {
        while (!item.empty() && item[0] == ' ') item.erase(0, 1);
        if (item == "null") {
          if (!reasoned(key) && !reasoned(key + "_" + std::to_string(k)))
            fail(key, "a null element without a reason");
        } else if (!std::isfinite(std::strtod(item.c_str(), nullptr))) {
          fail(key, "an element that is not a number");
        }
      }
      continue;
    }
    const double x = std::strtod(v.c_str(), nullptr);
    if (!std::isfinite(x)) fail(key, "not finite");
    else if (isPacking(key) && !(x > 0.3 && x < 0.75)) fail(key, "not a packing fraction in (0.3, 0.75)");
    else if (isCount(key) && !(x >= 0.0)) fail(key, "a negative count");
    else if (key == "sigma_drag_N" && !(x >= 0.0)) fail(key, "a negative spread");
    else if (key == "max_overlap_over_d" && !(x >= 0.0 && x < 1.0)) fail(key, "not an overlap below a diameter");
    else if (key == "dt_s" && !(x > 0.0)) fail(key, "not a time step");
  }
  for (const char* key : {"phi0", "Z", "mean_drag_N", "sigma_drag_N", "fmax_N", "f10_N", "steady_samples"})
    if (!s.count(key)) bad += std::string(key) + ": missing\n";
  return bad;
}

}  // namespace

TEST_CASE("random drags are refused before running naming a key, or finish with every summary "
          "number finite and possible or null with a reason", "[study][plate_drag][property]") {
  auto cfg = dem::loadPlateDragConfig(std::string(DEM_SOURCE_DIR) + "/tests/study/tiny_scene.yaml");
  REQUIRE(cfg.ok());
  const fs::path root = fs::path(DEM_BINARY_DIR) / "study_plate_drag_property";
  fs::remove_all(root);
  dem::PlateDragOptions opt;
  opt.quiet = true;
  opt.threads = 1;
  // one bed for every drag
  auto bed = dem::preparePlateDragBed(dem::plateDragScene(cfg->scene, nullptr), opt,
                                      (root / "prepared").string());
  REQUIRE(bed.ok());
  opt.bedDir = bed->outDir;
  opt.overwrite = true;

  Draw draw{std::mt19937_64(41)};
  const int kDrags = 240;
  int refused = 0, finished = 0;
  std::map<std::string, int> refusedFor;
  const dem::PlateDragSpec base = cfg->drag;
  for (int k = 0; k < kDrags; ++k) {
    dem::PlateDragConfig c = *cfg;
    c.drag = randomDrag(draw, base);
    opt.outDir = (root / "drag").string();
    fs::remove_all(opt.outDir);
    INFO("drag " << k << ": depth " << c.drag.depth << " speed " << c.drag.speed << " ramp "
                 << c.drag.rampTime << " distance " << c.drag.distance << " rate "
                 << c.drag.averageRate << " steady " << c.drag.steadyFrom << "-" << c.drag.steadyTo
                 << " yield " << c.drag.yieldDistance << " bin " << c.drag.profileBin);
    auto r = dem::runPlateDrag(c, opt);
    if (!r) {
      // refused: a key named, and nothing of the drag run (no series written)
      INFO(r.error().message);
      CHECK(r.error().message.find("plate_drag.") != std::string::npos);
      CHECK_FALSE(fs::exists(fs::path(opt.outDir) / "drag.csv"));
      ++refused;
      // the first key named, for the tally below
      const std::string& m = r.error().message;
      const std::size_t at = m.find("plate_drag.");
      if (at != std::string::npos) ++refusedFor[m.substr(at, m.find(':', at) - at)];
      continue;
    }
    ++finished;
    auto text = dem::io::readFile((fs::path(opt.outDir) / "summary.json").string());
    REQUIRE(text.ok());
    const auto s = summaryValues(*text);
    const std::string bad = auditSummary(s);
    INFO(*text);
    CHECK(bad.empty());
    // the sampling the checks worked out is what the drag recorded, to a window
    const double dt = std::strtod(s.at("dt_s").c_str(), nullptr);
    CHECK(std::abs(std::stoi(s.at("steady_samples")) - dem::expectedSamples(c.drag, dt).steady) <= 1);
  }
  fs::remove_all(root);
  // the draws exercise both outcomes
  std::ostringstream tally;
  for (const auto& [key, n] : refusedFor) tally << key << " " << n << "; ";
  INFO(refused << " refused, " << finished << " finished; first key of the refusals: " << tally.str());
  CHECK(refused >= kDrags / 5);
  CHECK(finished >= kDrags / 5);
}
