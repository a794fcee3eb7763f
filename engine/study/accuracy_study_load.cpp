// Reading an accuracy study (dem/studies/accuracy_study.hpp): the study file, its reference and
// the points it sweeps, each point's scene checked before anything runs.
#include "dem/studies/accuracy_study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/binary_io.hpp"
#include "io/yaml_reader.hpp"
#include "study/accuracy_settings.hpp"
#include "study/plate_drag_checks.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

using io::Range;
using io::YamlMap;
using io::YamlValue;

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%g", v);
  std::string s = b;
  s.erase(std::remove(s.begin(), s.end(), '+'), s.end());
  return s;
}

// a stiffness as mantissa and exponent: 1e3, 2.5e4
std::string fmtSci(double v) {
  const int e = int(std::floor(std::log10(v)));
  return fmt(std::round(v / std::pow(10.0, e) * 1e4) / 1e4) + "e" + std::to_string(e);
}

// drag: overrides of the scene's plate_drag: windows, the same for every point
void parseDragOverride(const YamlMap& d, PlateDragSpec& s) {
  d.allowKeys({"distance", "distance_mm", "steady_window", "steady_window_mm", "yield_distance",
               "yield_distance_mm", "phi_f_ranges", "phi_f_ranges_mm"});
  if (auto v = d.optLength("distance", Range::positive("m"))) s.distance = *v;
  double div = 1.0;
  if (auto w = d.findLength("steady_window", div)) {
    const auto win = w->asLengthRange(div);
    s.steadyFrom = win[0];
    s.steadyTo = win[1];
  }
  if (auto v = d.optLength("yield_distance", Range::positive("m"))) s.yieldDistance = *v;
  if (auto r = d.findLength("phi_f_ranges", div)) {
    s.phiRanges.clear();
    for (const YamlValue& e : r->asList(1, "a list of [from, to] x ranges"))
      s.phiRanges.push_back(e.asLengthRange(div));
  }
  if (s.steadyTo > s.distance * (1 + 1e-12))
    d.fail("the steady window ends beyond the drag distance " + std::to_string(s.distance) + " m");
  if (s.yieldDistance > s.distance) d.fail("yield_distance: beyond the drag distance");
}

std::vector<double> positiveList(const YamlValue& v, const Range& r) {
  std::vector<double> out;
  for (const YamlValue& e : v.asList(1, "a list of values")) out.push_back(e.asDouble(r));
  return out;
}
}  // namespace

Result<AccuracyStudy> loadAccuracyStudy(const std::string& path) {
  AccuracyStudy st;
  st.file = path;
  auto text = io::readFile(path);
  if (!text) return text.error();
  try {
    const YamlMap root = io::parseYaml(*text, path).asMap();
    root.allowKeys({"scene", "output", "noise_seeds", "reuse_bed", "fields", "error_threshold",
                    "reference", "drag", "sweep"});
    const YamlValue sceneKey = root.require("scene", "the base scene's path");
    fs::path scene = sceneKey.asString();
    if (scene.is_relative()) scene = fs::path(path).parent_path() / scene;
    st.scenePath = scene.lexically_normal().string();
    auto base = loadPlateDragConfig(st.scenePath);
    if (!base) sceneKey.fail(base.error().message);
    st.base = *base;
    st.outDir = root.string("output");
    for (const YamlValue& e : root.require("noise_seeds", "a list of bed seeds").asList(1))
      st.noiseSeeds.push_back(uint64_t(e.asInt(Range::atLeast(0))));
    for (std::size_t i = 0; i < st.noiseSeeds.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (st.noiseSeeds[i] == st.noiseSeeds[j])
          root.require("noise_seeds", "").fail("seed " + std::to_string(st.noiseSeeds[i]) + " twice");
    if (auto v = root.find("reuse_bed")) st.reuseBed = v->asBool();
    if (auto v = root.find("fields")) st.fields = v->asBool();
    st.errorThreshold = root.number("error_threshold", 2.0, Range::positive("noise spreads"));
    if (auto d = root.find("drag")) {
      parseDragOverride(d->asMap(), st.base.drag);
      notePlateDragKeys(d->asMap(), st.base.keys);
    }
    if (!st.fields) st.base.drag.fields.reset();
    // the study's drag must give its measures as the scene's must (study/plate_drag_checks.hpp)
    if (const PlateDragFindings f = checkPlateDragConfig(st.base); !f.ok())
      throw ErrorException(f.message());
    if (st.base.scene.bed.source != BedSpec::Source::Falling)
      sceneKey.fail("the study needs a scene with a falling bed (bed seeds, size scaling)");
    st.reference = settingsOf(st.base.scene);
    const double stable = [&] {
      const TimeStepLimits lim = limitsOf(st.base.scene);
      return lim.valid ? lim.stableLimit / lim.contactTime : 0.0;
    }();
    if (auto r = root.find("reference")) {
      const YamlMap rm = r->asMap();
      rm.allowKeys({"dt_fraction", "kn", "skin_fraction"});
      st.reference.dtFraction = rm.number("dt_fraction", st.reference.dtFraction,
                                          Range::between(0.0, stable, true, false));
      st.reference.kn = rm.number("kn", st.reference.kn, Range::positive("N/m"));
      st.reference.skinFraction =
          rm.number("skin_fraction", st.reference.skinFraction, Range::positive());
    }
    // the noise repeats: the reference settings, other bed seeds
    for (uint64_t seed : st.noiseSeeds) {
      AccuracyPoint p;
      p.name = "reference_seed_" + std::to_string(seed);
      p.setting = "reference";
      p.value = std::to_string(seed);
      p.seed = seed;
      p.s = st.reference;
      st.points.push_back(p);
    }
    // the swept settings, one at a time
    const YamlMap sw = root.require("sweep", "the swept settings").asMap();
    sw.allowKeys({"dt_fraction", "kn", "size_scale", "skin_fraction", "effects_off",
                  "pair_results"});
    auto add = [&](const std::string& setting, const std::string& value, AccuracySettings s,
                   bool reuse) {
      AccuracyPoint p;
      p.name = setting + "_" + value;
      p.setting = setting;
      p.value = value;
      p.seed = st.noiseSeeds.front();
      p.s = s;
      p.reuseBed = reuse && st.reuseBed;
      st.points.push_back(p);
    };
    if (auto v = sw.find("dt_fraction")) {
      for (const YamlValue& e : v->asList(1, "a list of fractions or largest_stable")) {
        double f = 0.0;
        if (e.isScalar() && e.node().Scalar() == "largest_stable") {
          f = std::floor(stable * 100.0) / 100.0;  // the largest two-digit fraction accepted
        } else {
          f = e.asDouble(Range::between(0.0, stable, true, false));
        }
        AccuracySettings s = st.reference;
        s.dtFraction = f;
        add("dt_fraction", fmt(f), s, true);
      }
    }
    if (auto v = sw.find("kn"))
      for (double k : positiveList(*v, Range::positive("N/m"))) {
        AccuracySettings s = st.reference;
        s.kn = k;
        add("kn", fmtSci(k), s, true);
      }
    if (auto v = sw.find("size_scale"))
      for (double k : positiveList(*v, Range::between(0.2, 5.0))) {
        AccuracySettings s = st.reference;
        s.sizeScale = k;
        add("size_scale", fmt(k), s, false);
      }
    if (auto v = sw.find("skin_fraction"))
      for (double k : positiveList(*v, Range::positive())) {
        AccuracySettings s = st.reference;
        s.skinFraction = k;
        add("skin_fraction", fmt(k), s, false);
      }
    if (auto v = sw.find("effects_off"))
      for (const YamlValue& e : v->asList(1, "a list of rolling, rotation")) {
        const std::string name = e.asString();
        AccuracySettings s = st.reference;
        if (name == "rolling") s.rolling = false;
        else if (name == "rotation") s.rotation = s.rolling = false;
        else e.failExpected("rolling or rotation");
        if ((name == "rolling" && !st.reference.rolling) || (name == "rotation" && !st.reference.rotation))
          e.fail("the scene has no " + name + " to switch off");
        add("effects_off", name, s, false);
      }
    // the other precision of the pair results, through the reference bed: the same packing,
    // only the rounding of the contact results between the law and the sums changes. As a
    // map, {precisions: [...], dt_fractions: [...]}, each precision runs at each of those
    // steps: with fractions a few parts in a million apart, repeats of the drag through one
    // bed that differ by a perturbation too small to be physics, whose spread is the bed's
    // chaotic divergence (compare with dt_fraction points at the same fractions)
    if (auto v = sw.find("pair_results")) {
      std::vector<YamlValue> names;
      std::vector<double> fractions{st.reference.dtFraction};
      if (v->isMap()) {
        const YamlMap pm = v->asMap();
        pm.allowKeys({"precisions", "dt_fractions"});
        names = pm.require("precisions", "a list of single, double").asList(
            1, "a list of single, double");
        if (auto f = pm.find("dt_fractions")) {
          fractions.clear();
          for (const YamlValue& e : f->asList(1, "a list of fractions of the contact time"))
            fractions.push_back(e.asDouble(Range::between(0.0, stable, true, false)));
        }
      } else {
        names = v->asList(1, "a list of single, double, or a map {precisions, dt_fractions}");
      }
      for (const YamlValue& e : names) {
        const std::string name = e.asString();
        AccuracySettings s = st.reference;
        if (name == "single") s.pairResults = PairResultPrecision::Single;
        else if (name == "double") s.pairResults = PairResultPrecision::Double;
        else e.failExpected("single or double");
        if (s.pairResults == st.reference.pairResults)
          e.fail("'" + name + "' is the reference's precision (the scene's precision."
                 "pair_results, or the build's default); expected the other one");
        for (double f : fractions) {
          s.dtFraction = f;
          const bool atReference = f == st.reference.dtFraction;
          add("pair_results", name, s, true);
          if (!atReference) st.points.back().name += "_dt_fraction_" + fmt(f);
        }
      }
    }
    // every point's scene must be valid before anything runs, in a folder of its own
    std::vector<std::string> names;
    for (const AccuracyPoint& p : st.points) names.push_back(p.name);
    std::sort(names.begin(), names.end());
    if (auto d = std::adjacent_find(names.begin(), names.end()); d != names.end())
      root.require("sweep", "").fail("point '" + *d + "' is swept twice; expected each value "
                                     "once");
    for (const AccuracyPoint& p : st.points) {
      auto c = pointConfig(st, p);
      if (!c) root.require("sweep", "").fail(p.name + ": " + c.error().message);
    }
  } catch (const ErrorException& e) {
    return Error{e.what()};
  }
  return st;
}

}  // namespace dem
