// The accuracy study (study/accuracy_study.hpp): the study file, the scene of each point,
// running a point, and collecting the points into study.csv and study.json.
#include "study/accuracy_study.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "integrate/time_step.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "io/yaml_reader.hpp"
#include "run/scene_runner.hpp"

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

// The limits of the bed's lightest particles (contact time, stability limit).
TimeStepLimits limitsOf(const Model& m, const BedSizes& bed) {
  const ParticleState probe = lightestParticles(m, bed);
  if (probe.size() == 0) return {};
  return computeTimeStepLimits(m, m.materials, probe);
}

// The settings of a scene whose bed has these particles; k_n is the pair row of the material
// most of them have.
AccuracySettings settingsOf(const Model& m, const BedSizes& bed) {
  AccuracySettings s;
  const TimeStepLimits lim = limitsOf(m, bed);
  s.dtFraction = m.timeStep.dt > 0.0 && lim.valid ? m.timeStep.dt / lim.contactTime
                                                  : m.timeStep.fractionOfContactTime;
  const int mat = bed.material;
  s.kn = mat >= 0 && mat < int(m.materials.size()) ? m.materials.pair(mat, mat).kn : 0.0;
  s.skinFraction = m.neighbor.skin > 0.0 && bed.dMin > 0.0 ? m.neighbor.skin / bed.dMin
                                                           : m.neighbor.skinFraction;
  s.rolling = m.effects.rolling;
  s.rotation = m.effects.rotation;
  s.pairResults = m.precision.resolvedPairResults();
  return s;
}
// The reference settings of a study's scene (a falling bed: no file is read).
AccuracySettings settingsOf(const Model& m) { return settingsOf(m, fallingBedSizes(m)); }
TimeStepLimits limitsOf(const Model& m) { return limitsOf(m, fallingBedSizes(m)); }

// The base scene changed to the settings s (the reference is ref).
Status applySettings(Model& m, const AccuracySettings& s, const AccuracySettings& ref) {
  m.timeStep.dt = 0.0;
  m.timeStep.fractionOfContactTime = s.dtFraction;
  if (s.kn != ref.kn && ref.kn > 0.0) {  // every row scaled: k_t/k_n and the rows' ratios kept
    const double f = s.kn / ref.kn;
    const int n = int(m.materials.size());
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b) {
        PairParams p = m.materials.pair(a, b);
        if (!p.defined) continue;
        p.kn *= f;
        p.kt *= f;
        m.materials.setPair(a, b, p);
      }
  }
  if (s.sizeScale != 1.0) {  // same container and bed depth: count / scale^3
    SizeDistribution& z = m.bed.falling.sizes;
    z.dMin *= s.sizeScale;
    z.dMax *= s.sizeScale;
    for (double& d : z.tableD) d *= s.sizeScale;
    m.bed.falling.count = std::max<int64_t>(
        1, std::llround(double(m.bed.falling.count) / std::pow(s.sizeScale, 3)));
  }
  m.neighbor.skin = 0.0;
  m.neighbor.skinFraction = s.skinFraction;
  m.effects.rotation = s.rotation;
  m.effects.rolling = s.rolling && s.rotation;  // rolling needs rotation
  m.precision.pairResults = s.pairResults;
  return m.validate();
}

std::array<double, 2> lengthPair(const YamlValue& v, double divisor) {
  const std::vector<YamlValue> l = v.asList(2, "a list [from, to]");
  if (l.size() != 2) v.failExpected("a list [from, to] of two lengths");
  std::array<double, 2> out{l[0].asScaled(divisor, Range::nonNegative("m")),
                            l[1].asScaled(divisor, Range::nonNegative("m"))};
  if (!(out[1] > out[0])) v.fail("expected from < to");
  return out;
}

// drag: overrides of the scene's plate_drag: windows, the same for every point
void parseDragOverride(const YamlMap& d, PlateDragSpec& s) {
  d.allowKeys({"distance", "distance_mm", "steady_window", "steady_window_mm", "yield_distance",
               "yield_distance_mm", "phi_f_ranges", "phi_f_ranges_mm"});
  if (auto v = d.optLength("distance", Range::positive("m"))) s.distance = *v;
  double div = 1.0;
  if (auto w = d.findLength("steady_window", div)) {
    const auto win = lengthPair(*w, div);
    s.steadyFrom = win[0];
    s.steadyTo = win[1];
  }
  if (auto v = d.optLength("yield_distance", Range::positive("m"))) s.yieldDistance = *v;
  if (auto r = d.findLength("phi_f_ranges", div)) {
    s.phiRanges.clear();
    for (const YamlValue& e : r->asList(1, "a list of [from, to] x ranges"))
      s.phiRanges.push_back(lengthPair(e, div));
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

// the CSV of a study: header names and rows of text fields
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return int(i);
    return -1;
  }
};
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

double sampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return std::nan("");
  double m = 0.0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// The measures compared between points: summary.json key, and whether its deviation is
// reported relative (%) or absolute (phi_f is a fraction already).
struct Measure {
  const char* key;
  bool relative;
};
constexpr Measure kMeasures[] = {{"mean_drag_N", true},
                                 {"sigma_drag_N", true},
                                 {"fmax_over_f10", true},
                                 {"phi_f", false}};

// phi_f of a summary: the mean over its x ranges
double phiFMean(const std::string& summary, std::size_t ranges) {
  double s = 0.0;
  for (std::size_t k = 0; k < ranges; ++k) s += io::jsonNumber(summary, "phi_f_" + std::to_string(k));
  return ranges ? s / double(ranges) : std::nan("");
}

double measureOf(const std::string& summary, const Measure& m, std::size_t ranges) {
  if (std::string(m.key) == "phi_f") return phiFMean(summary, ranges);
  return io::jsonNumber(summary, m.key, std::nan(""));
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.8g", v);
  return b;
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
    if (auto d = root.find("drag")) parseDragOverride(d->asMap(), st.base.drag);
    if (!st.fields) st.base.drag.fields.reset();
    if (st.base.model->bed.source != BedSpec::Source::Falling)
      sceneKey.fail("the study needs a scene with a falling bed (bed seeds, size scaling)");
    st.reference = settingsOf(*st.base.model);
    const double stable = [&] {
      const TimeStepLimits lim = limitsOf(*st.base.model);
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

Result<PlateDragConfig> pointConfig(const AccuracyStudy& study, const AccuracyPoint& p) {
  PlateDragConfig c = study.base;
  auto m = std::make_shared<Model>(*study.base.model);
  m->bed.falling.seed = p.seed;
  if (Status s = applySettings(*m, p.s, settingsOf(*study.base.model)); !s) return s.error();
  m->output.progressInterval = study.base.model->output.progressInterval;
  c.model = m;
  c.sweep.clear();
  return c;
}

std::string pointDir(const AccuracyStudy& study, const AccuracyPoint& p) {
  return (fs::path(study.outDir) / p.name).string();
}

const AccuracyPoint& referencePoint(const AccuracyStudy& study) { return study.points.front(); }

double pointCost(const AccuracyStudy& study, const AccuracyPoint& p) {
  auto c = pointConfig(study, p);
  if (!c) return 0.0;
  auto e = estimateCost(*c->model);
  if (!e) return 0.0;
  const PlateDragSpec& d = c->drag;
  const double dragTime = d.relaxTime + d.rampTime +
                          std::max(0.0, d.distance - 0.5 * d.speed * d.rampTime) / d.speed;
  return double(e->particles) * (dragTime / e->dt + (p.reuseBed ? 0.0 : double(e->prepareStepsMax)));
}

Result<PlateDragResult> runAccuracyPoint(const AccuracyStudy& study, const AccuracyPoint& p,
                                         int threads, bool quiet) {
  auto cfg = pointConfig(study, p);
  if (!cfg) return cfg.error();
  const std::string dir = pointDir(study, p);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create the folder (" + ec.message() + ")"};
  PlateDragOptions opt;
  opt.outDir = dir;
  opt.threads = threads;
  opt.quiet = quiet;
  if (p.reuseBed) {
    opt.bedDir = (fs::path(pointDir(study, referencePoint(study))) / "bed").string();
    if (!fs::exists(fs::path(opt.bedDir) / "bed.json"))
      return Error{p.name + ": drags through the reference run's bed, which is not prepared yet (" +
                   opt.bedDir + "); run " + referencePoint(study).name + " first"};
  }
  const std::string pointJson = (fs::path(dir) / "point.json").string();
  if (!fs::exists(fs::path(dir) / "summary.json") || !fs::exists(pointJson)) {
    // the estimate, as dem_plate_drag prints it, before the point runs
    auto est = estimatePlateDrag(*cfg, threads);
    if (!est) return est.error();
    const double steps = double(est->dragSteps) + (p.reuseBed ? 0.0 : double(est->prepareSteps));
    const double projected = est->measuredParticleStepsPerSecond > 0.0
                                 ? double(est->particles) * steps / est->measuredParticleStepsPerSecond
                                 : 0.0;
    io::JsonWriter j;
    j.string("point", p.name);
    j.string("setting", p.setting);
    j.string("value", p.value);
    j.integer("seed", int64_t(p.seed));
    j.boolean("bed_reused", p.reuseBed);
    j.string("bed_folder", opt.bedDir);
    j.number("dt_fraction", p.s.dtFraction);
    j.number("kn_N_per_m", p.s.kn);
    j.number("size_scale", p.s.sizeScale);
    j.number("d50_m", cfg->model->bed.falling.sizes.median());
    j.number("skin_fraction", p.s.skinFraction);
    j.boolean("rolling", cfg->model->effects.rolling);
    j.boolean("rotation", cfg->model->effects.rotation);
    j.string("pair_results",
             pairResultPrecisionName(cfg->model->precision.resolvedPairResults()));
    j.integer("estimated_particles", est->particles);
    j.number("estimated_dt_s", est->dt);
    j.integer("estimated_prepare_steps", p.reuseBed ? 0 : est->prepareSteps);
    j.integer("estimated_drag_steps", est->dragSteps);
    j.number("estimated_memory_bytes", est->memoryBytes);
    j.number("calibration_particle_steps_per_s", est->measuredParticleStepsPerSecond);
    j.string("calibration_block", kCalibrationBlock);
    j.number("estimated_wall_s", projected);
    if (Status s = io::writeFileAtomic(pointJson, j.text()); !s) return s.error();
    if (!quiet)
      std::fprintf(stderr,
                   "dem: %s: %lld particles, projected %.3g s (a real drag can take up to "
                   "about 1.7 times this)\n",
                   p.name.c_str(), (long long)est->particles, projected);
  }
  return runPlateDrag(*cfg, opt);
}

namespace {

// A study.csv kept from an earlier collect (collectAccuracyStudy's keptCsv), read whole; each
// row remembers its line for the errors.
struct KeptTable {
  std::string path;
  Csv csv;
  std::vector<int> line;  // file line of each row
  const std::vector<std::string>* row(const std::string& point) const {
    const int c = csv.col("point");
    for (const auto& r : csv.rows)
      if (r[std::size_t(c)] == point) return &r;
    return nullptr;
  }
  int lineOf(const std::vector<std::string>* r) const {
    return line[std::size_t(r - csv.rows.data())];
  }
  const std::string& cell(const std::vector<std::string>& r, const std::string& name) const {
    return r[std::size_t(csv.col(name))];
  }
};

Result<KeptTable> readKeptTable(const std::string& path, const std::vector<std::string>& need) {
  KeptTable t;
  t.path = path;
  std::ifstream in(path);
  std::string text;
  if (!in) return Error{path + ": cannot read the kept study table"};
  if (!std::getline(in, text)) return Error{path + ": empty; expected the header of a study.csv"};
  t.csv.header = splitCsv(text);
  for (const std::string& n : need)
    if (t.csv.col(n) < 0)
      return Error{path + ":1: no column '" + n + "'; expected the header of a study.csv"};
  for (int ln = 2; std::getline(in, text); ++ln) {
    if (text.empty() || text == "\r") continue;
    std::vector<std::string> r = splitCsv(text);
    if (r.size() != t.csv.header.size())
      return Error{path + ":" + std::to_string(ln) + ": " + std::to_string(r.size()) +
                   " fields, where the header has " + std::to_string(t.csv.header.size())};
    if (t.row(r[std::size_t(t.csv.col("point"))]))
      return Error{path + ":" + std::to_string(ln) + ": point '" + r[std::size_t(t.csv.col("point"))] +
                   "' a second time"};
    t.csv.rows.push_back(std::move(r));
    t.line.push_back(ln);
  }
  return t;
}

}  // namespace

Result<AccuracySummary> collectAccuracyStudy(const AccuracyStudy& study, const std::string& keptCsv) {
  AccuracySummary out;
  const std::size_t ranges = study.base.drag.phiRanges.size();
  constexpr int nm = int(std::size(kMeasures));
  // the columns before the deviations: a kept row gives them as it was measured
  std::string leadHeader =
      "point,scene,setting,value,seed,is_reference,bed_reused,dt_fraction,dt_s,kn_N_per_m,"
      "size_scale,d50_m,skin_fraction,rolling,rotation,pair_results,particles,steps,wall_s,"
      "drag_wall_s,"
      "bed_wall_s,estimated_s,wall_over_estimate,particle_steps_per_s,particle_steps_per_cpu_s,"
      "threads,calibration_block,engine_version,bed_engine_version,peak_memory_bytes,"
      "estimated_memory_bytes,max_overlap_over_d,phi0,Z,mean_drag_N,sigma_drag_N,"
      "fmax_over_f10,phi_f";
  for (std::size_t k = 0; k < ranges; ++k) leadHeader += ",phi_f_" + std::to_string(k);
  const std::vector<std::string> lead = splitCsv(leadHeader);

  std::optional<KeptTable> kept;
  if (!keptCsv.empty()) {
    // pair_results came later: a kept table without it gives the column empty (not known)
    std::vector<std::string> need;
    for (const std::string& c : lead)
      if (c != "pair_results") need.push_back(c);
    auto t = readKeptTable(keptCsv, need);
    if (!t) return t.error();
    kept = std::move(*t);
  }
  struct Row {
    const AccuracyPoint* p;
    std::string summary, point;                     // from the point's folder, or
    const std::vector<std::string>* kept = nullptr;  // its kept row
  };
  auto keptNumber = [&](const Row& r, const std::string& name) {
    const std::string& c = kept->cell(*r.kept, name);
    return c.empty() ? std::nan("") : std::strtod(c.c_str(), nullptr);
  };
  // a measure as study.csv gives it (8 digits), for a point's own run as for a kept row: the
  // deviations and the spread are the same whether a point was run here or kept, and a kept
  // point equal to the reference to the printed digit deviates by exactly zero
  auto measure = [&](const Row& r, int k) {
    if (r.kept) return keptNumber(r, kMeasures[k].key);
    const std::string text = num(measureOf(r.summary, kMeasures[k], ranges));
    return text.empty() ? std::nan("") : std::strtod(text.c_str(), nullptr);
  };
  std::vector<Row> rows;
  for (const AccuracyPoint& p : study.points) {
    const fs::path dir = pointDir(study, p);
    auto s = io::readFile((dir / "summary.json").string());
    auto j = io::readFile((dir / "point.json").string());
    if (s && j && fs::exists(dir / "summary.json")) {
      rows.push_back({&p, *s, *j});
      continue;
    }
    const std::vector<std::string>* k = kept ? kept->row(p.name) : nullptr;
    if (!k) {
      out.missing.push_back(p.name);
      continue;
    }
    // the kept row must be this study's point, not another one under the same name
    const std::string where = kept->path + ":" + std::to_string(kept->lineOf(k));
    const std::string seed = std::to_string(p.seed);
    if (kept->cell(*k, "setting") != p.setting || kept->cell(*k, "value") != p.value ||
        kept->cell(*k, "seed") != seed)
      return Error{where + ": point '" + p.name + "' has setting " + kept->cell(*k, "setting") +
                   " = " + kept->cell(*k, "value") + ", seed " + kept->cell(*k, "seed") +
                   "; the study's has " + p.setting + " = " + p.value + ", seed " + seed};
    rows.push_back({&p, "", "", k});
  }
  // the reference run, and its bed: a kept row that dragged through the reference bed must
  // have dragged through this one
  const Row* ref = nullptr;
  for (const Row& r : rows)
    if (r.p == &referencePoint(study)) ref = &r;
  std::string refParticles, refPhi0;
  if (ref) {
    refParticles = ref->kept ? kept->cell(*ref->kept, "particles") : [&] {
      std::string v;
      return io::jsonValue(ref->summary, "particles", v) ? v : std::string();
    }();
    refPhi0 = ref->kept ? kept->cell(*ref->kept, "phi0") : num(io::jsonNumber(ref->summary, "phi0"));
  }
  for (std::size_t i = 0; i < rows.size();) {
    const Row& r = rows[i];
    if (!r.kept || !r.p->reuseBed || &r == ref) {
      ++i;
      continue;
    }
    const std::string particles = kept->cell(*r.kept, "particles"), phi0 = kept->cell(*r.kept, "phi0");
    if (ref && particles == refParticles && phi0 == refPhi0) {
      ++i;
      continue;
    }
    out.refusedKept.push_back(
        r.p->name + ": " +
        (ref ? "dragged through another reference bed (" + particles + " particles, phi_0 " + phi0 +
                   "; this reference's has " + refParticles + ", " + refPhi0 + ")"
             : std::string("drags through the reference bed, and there is no reference run")));
    out.missing.push_back(r.p->name);
    rows.erase(rows.begin() + std::ptrdiff_t(i));
    ref = nullptr;  // the vector moved: find it again
    for (const Row& q : rows)
      if (q.p == &referencePoint(study)) ref = &q;
  }
  out.finished = int(rows.size());
  for (const Row& r : rows) out.kept += r.kept ? 1 : 0;
  // the noise floor: the sample standard deviation of each measure over the repeats
  std::vector<double> noise[nm];
  for (const Row& r : rows) {
    if (r.p->setting != "reference") continue;
    for (int k = 0; k < nm; ++k) noise[k].push_back(measure(r, k));
  }
  out.noiseRepeats = int(noise[0].size());
  double spread[nm], refValue[nm];
  for (int k = 0; k < nm; ++k) {
    spread[k] = sampleStd(noise[k]);
    refValue[k] = ref ? measure(*ref, k) : std::nan("");
  }
  // study.csv
  std::ostringstream csv;
  csv << leadHeader;
  for (const Measure& m : kMeasures)
    csv << ",dev_" << m.key << ",rel_dev_" << m.key << ",z_" << m.key;
  csv << ",error,worst_measure,worst_z,source\n";
  for (const Row& r : rows) {
    if (r.kept) {
      for (std::size_t c = 0; c < lead.size(); ++c) {
        if (c) csv << ',';
        // the reference is this study's: a kept reference repeat may not be it any more
        if (lead[c] == "is_reference") csv << (r.p == &referencePoint(study) ? 1 : 0);
        else if (kept->csv.col(lead[c]) >= 0) csv << kept->cell(*r.kept, lead[c]);
      }
    } else {
      const std::string& s = r.summary;
      const std::string& j = r.point;
      auto js = [&](const std::string& text, const char* key) {
        std::string v;
        return io::jsonValue(text, key, v) ? v : std::string();
      };
      const double est = io::jsonNumber(j, "estimated_wall_s"), wall = io::jsonNumber(s, "wall_time_s");
      csv << r.p->name << ',' << study.base.model->name << ',' << r.p->setting << ',' << r.p->value
          << ',' << r.p->seed << ',' << (r.p == &referencePoint(study) ? 1 : 0) << ','
          << (r.p->reuseBed ? 1 : 0) << ',' << num(r.p->s.dtFraction) << ','
          << num(io::jsonNumber(s, "dt_s")) << ',' << num(r.p->s.kn) << ',' << num(r.p->s.sizeScale)
          << ',' << num(io::jsonNumber(j, "d50_m")) << ',' << num(r.p->s.skinFraction) << ','
          << (js(j, "rolling") == "true" ? 1 : 0) << ',' << (js(j, "rotation") == "true" ? 1 : 0)
          << ',' << js(j, "pair_results") << ',' << js(s, "particles") << ',' << js(s, "steps")
          << ',' << num(wall) << ','
          << num(io::jsonNumber(s, "drag_wall_time_s")) << ','
          << num(io::jsonNumber(s, "bed_wall_time_s")) << ',' << num(est) << ','
          << num(est > 0.0 ? wall / est : std::nan("")) << ','
          << num(io::jsonNumber(s, "particle_steps_per_s")) << ','
          << num(io::jsonNumber(s, "particle_steps_per_cpu_s", std::nan(""))) << ','
          << num(io::jsonNumber(s, "threads", std::nan(""))) << ','
          // points estimated before the block had a name were timed on the moving lattice
          << (js(j, "calibration_block").empty() ? std::string("moving_fcc") : js(j, "calibration_block"))
          // the builds that ran the point and prepared its bed ("" for points run before
          // builds were recorded)
          << ',' << js(s, "engine_version") << ',' << js(s, "bed_engine_version")
          << ',' << num(io::jsonNumber(s, "peak_memory_bytes")) << ','
          << num(io::jsonNumber(j, "estimated_memory_bytes")) << ','
          << num(io::jsonNumber(s, "max_overlap_over_d")) << ',' << num(io::jsonNumber(s, "phi0"))
          << ',' << num(io::jsonNumber(s, "Z"));
      for (int k = 0; k < nm; ++k) csv << ',' << num(measure(r, k));
      for (std::size_t k = 0; k < ranges; ++k)
        csv << ',' << num(io::jsonNumber(s, "phi_f_" + std::to_string(k), std::nan("")));
    }
    // deviations from the reference run, in the measure's unit, relative, and in noise spreads
    bool error = false;
    int worst = -1;
    double worstZ = -1.0;
    for (int k = 0; k < nm; ++k) {
      const double dev = measure(r, k) - refValue[k];
      const double rel = kMeasures[k].relative && refValue[k] != 0.0 ? dev / std::fabs(refValue[k]) : std::nan("");
      const double z = spread[k] > 0.0 ? std::fabs(dev) / spread[k] : std::nan("");
      csv << ',' << num(dev) << ',' << num(rel) << ',' << num(z);
      if (std::isfinite(z) && z > worstZ) {
        worstZ = z;
        worst = k;
      }
      error |= std::isfinite(z) && z > study.errorThreshold;
    }
    const bool noisePoint = r.p->setting == "reference";
    csv << ',' << (noisePoint ? std::string() : std::string(error ? "1" : "0")) << ','
        << (worst >= 0 ? kMeasures[worst].key : "") << ',' << num(worstZ >= 0 ? worstZ : std::nan(""))
        << ',' << (r.kept ? "kept" : "run") << '\n';
  }
  std::error_code ec;
  fs::create_directories(study.outDir, ec);
  if (Status s = io::writeFileAtomic((fs::path(study.outDir) / "study.csv").string(), csv.str()); !s)
    return s.error();
  // study.json: the reference, the noise floor, what is missing
  io::JsonWriter j;
  j.string("study_file", study.file);
  j.string("scene_file", study.scenePath);
  j.string("scene", study.base.model->name);
  j.string("reference_point", referencePoint(study).name);
  j.integer("noise_repeats", out.noiseRepeats);
  std::vector<double> seeds;
  for (uint64_t s : study.noiseSeeds) seeds.push_back(double(s));
  j.numbers("noise_seeds", seeds);
  j.number("error_threshold_spreads", study.errorThreshold);
  j.boolean("reuse_bed", study.reuseBed);
  j.number("reference_dt_fraction", study.reference.dtFraction);
  j.number("reference_kn_N_per_m", study.reference.kn);
  j.number("reference_d50_m", study.base.model->bed.falling.sizes.median());
  j.number("reference_skin_fraction", study.reference.skinFraction);
  j.boolean("reference_rolling", study.reference.rolling);
  j.boolean("reference_rotation", study.reference.rotation);
  j.string("reference_pair_results", pairResultPrecisionName(study.reference.pairResults));
  j.number("largest_stable_dt_fraction", [&] {
    const TimeStepLimits lim = limitsOf(*study.base.model);
    return lim.valid ? lim.stableLimit / lim.contactTime : std::nan("");
  }());
  j.number("drag_distance_m", study.base.drag.distance);
  j.numbers("steady_window_m", {study.base.drag.steadyFrom, study.base.drag.steadyTo});
  j.number("yield_distance_m", study.base.drag.yieldDistance);
  std::vector<double> rr;
  for (const auto& r : study.base.drag.phiRanges) rr.insert(rr.end(), {r[0], r[1]});
  j.numbers("phi_f_ranges_m", rr);
  for (int k = 0; k < nm; ++k) {
    j.number(("reference_" + std::string(kMeasures[k].key)).c_str(), refValue[k]);
    j.number(("noise_spread_" + std::string(kMeasures[k].key)).c_str(), spread[k]);
  }
  j.integer("points", int64_t(study.points.size()));
  j.integer("finished", out.finished);
  std::string missing;
  for (const std::string& m : out.missing) missing += (missing.empty() ? "" : " ") + m;
  j.string("missing", missing);
  j.string("kept_from", keptCsv);
  j.integer("kept", out.kept);
  std::string keptPoints, refused;
  for (const Row& r : rows)
    if (r.kept) keptPoints += (keptPoints.empty() ? "" : " ") + r.p->name;
  for (const std::string& m : out.refusedKept) refused += (refused.empty() ? "" : "; ") + m;
  j.string("kept_points", keptPoints);
  j.string("refused_kept", refused);
  if (Status s = io::writeFileAtomic((fs::path(study.outDir) / "study.json").string(), j.text()); !s)
    return s.error();
  return out;
}

Result<AccuracySummary> runAccuracyStudy(const AccuracyStudy& study, int threads, bool quiet) {
  for (const AccuracyPoint& p : study.points) {
    auto r = runAccuracyPoint(study, p, threads, quiet);
    if (!r) return r.error();
  }
  return collectAccuracyStudy(study);
}

// ---------------------------------------------------------------- placing a scene

Result<StudyChoice> chooseAccuracyStudy(const std::string& sceneName, int64_t particles,
                                        const std::vector<std::string>& studyCsvs) {
  struct Candidate {
    std::string path, scene;
    double particles;
  };
  std::vector<Candidate> readable;
  std::string skipped;
  for (const std::string& path : studyCsvs) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) {
      skipped += " " + path + " (not readable)";
      continue;
    }
    Csv csv;
    csv.header = splitCsv(line);
    const int isRef = csv.col("is_reference"), scene = csv.col("scene"),
              count = csv.col("particles");
    if (isRef < 0 || scene < 0 || count < 0) {
      skipped += " " + path + " (not a study.csv)";
      continue;
    }
    bool found = false;
    while (std::getline(in, line)) {
      const std::vector<std::string> r = splitCsv(line);
      const int need = std::max({isRef, scene, count});
      if (int(r.size()) > need && r[std::size_t(isRef)] == "1") {
        readable.push_back({path, r[std::size_t(scene)], std::strtod(r[std::size_t(count)].c_str(), nullptr)});
        found = true;
        break;
      }
    }
    if (!found) skipped += " " + path + " (no reference run)";
  }
  if (readable.empty())
    return Error{"no accuracy study to place the scene on" +
                 (skipped.empty() ? std::string(" (none given)") : ":" + skipped)};
  for (const Candidate& c : readable)
    if (c.scene == sceneName) return StudyChoice{c.path, "made on this scene (" + sceneName + ")"};
  const Candidate* best = &readable.front();
  if (particles > 0) {
    auto distance = [&](const Candidate& c) {
      return c.particles > 0 ? std::abs(std::log(c.particles / double(particles))) : 1e300;
    };
    for (const Candidate& c : readable)
      if (distance(c) < distance(*best)) best = &c;
  }
  char b[256];
  if (particles > 0)
    std::snprintf(b, sizeof b, "the nearest bed size: %.0f particles against this scene's %lld",
                  best->particles, (long long)particles);
  else
    std::snprintf(b, sizeof b, "the first study (this scene's particle count is not known)");
  return StudyChoice{best->path, std::string(b) + "; made on " + best->scene};
}

Result<std::vector<AccuracyNote>> placeOnAccuracyStudy(const PlateDragConfig& scene,
                                                       const BedSizes& bed,
                                                       const std::string& studyCsv) {
  std::ifstream in(studyCsv);
  if (!in) return Error{studyCsv + ": no study results here"};
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) return Error{studyCsv + ": empty"};
  csv.header = splitCsv(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(splitCsv(line));
  for (const char* c : {"setting", "value", "is_reference", "dt_fraction", "kn_N_per_m", "d50_m",
                        "skin_fraction", "error", "worst_measure", "worst_z", "rel_dev_mean_drag_N",
                        "z_mean_drag_N", "scene"})
    if (csv.col(c) < 0) return Error{studyCsv + ": not a study.csv (no column '" + c + "')"};
  auto field = [&](const std::vector<std::string>& r, const char* c) {
    const int i = csv.col(c);
    return i >= 0 && i < int(r.size()) ? r[i] : std::string();
  };
  auto number = [&](const std::vector<std::string>& r, const char* c) {
    const std::string v = field(r, c);
    return v.empty() ? std::nan("") : std::strtod(v.c_str(), nullptr);
  };
  const std::vector<std::string>* ref = nullptr;
  int repeats = 0;
  for (const auto& r : csv.rows) {
    if (field(r, "is_reference") == "1") ref = &r;
    repeats += field(r, "setting") == "reference";
  }
  if (!ref) return Error{studyCsv + ": the reference run is not in the study's results"};
  std::vector<AccuracyNote> out;
  char b[512];
  std::snprintf(b, sizeof b, "study %s (scene %s, noise from %d packings)", studyCsv.c_str(),
                field(*ref, "scene").c_str(), repeats);
  out.push_back({b, false});

  // a point's verdict in words: <F_D> shift and the worst measure
  auto verdict = [&](const std::vector<std::string>& r) {
    std::snprintf(b, sizeof b, "<F_D> %+.1f%% (%.1f noise spreads)", 100.0 * number(r, "rel_dev_mean_drag_N"),
                  number(r, "z_mean_drag_N"));
    std::string s = b;
    if (field(r, "error") == "1") {
      std::snprintf(b, sizeof b, "; %s off by %.1f noise spreads: above the noise floor",
                    field(r, "worst_measure").c_str(), number(r, "worst_z"));
      s += b;
    } else {
      s += "; every measure within the noise";
    }
    return s;
  };
  const Model& m = *scene.model;
  const AccuracySettings here = settingsOf(m, bed);
  struct Numeric {
    const char* setting;
    const char* column;
    double value;
    const char* unit;
    double show;  // display factor (m to mm for D50)
  };
  const Numeric numeric[] = {
      {"dt_fraction", "dt_fraction", here.dtFraction, " t_c", 1.0},
      {"kn", "kn_N_per_m", here.kn, " N/m", 1.0},
      {"size (D50)", "d50_m", bed.dMedian, " mm", 1e3},
      {"skin_fraction", "skin_fraction", here.skinFraction, " d_min", 1.0}};
  for (const Numeric& n : numeric) {
    if (!(n.value > 0.0)) {
      std::snprintf(b, sizeof b, "%-14s not known for this scene", n.setting);
      out.push_back({b, false});
      continue;
    }
    // the studied values of this setting, the reference's included (within the noise)
    struct P {
      double v;
      const std::vector<std::string>* row;
    };
    std::vector<P> pts{{number(*ref, n.column), nullptr}};
    for (const auto& r : csv.rows)
      if (field(r, "setting") == (std::string(n.setting) == "size (D50)" ? "size_scale" : n.setting))
        pts.push_back({number(r, n.column), &r});
    std::sort(pts.begin(), pts.end(), [](const P& a, const P& c) { return a.v < c.v; });
    const double v = n.value;
    auto same = [](double a, double c) { return std::fabs(a - c) <= 0.01 * std::max(std::fabs(a), std::fabs(c)); };
    const double f = n.show;
    std::snprintf(b, sizeof b, "%-14s %.4g%s: ", n.setting, v * f, n.unit);
    std::string text = b;
    bool warn = false;
    const P* at = nullptr;
    for (const P& p : pts)
      if (same(p.v, v)) at = &p;
    if (at) {
      text += at->row ? "studied; " + verdict(*at->row) : "the study's reference";
      warn = at->row && field(*at->row, "error") == "1";
    } else if (pts.size() < 2 || v < pts.front().v || v > pts.back().v) {
      std::snprintf(b, sizeof b, "not studied (the study covers %.4g to %.4g%s)", pts.front().v * f,
                    pts.back().v * f, n.unit);
      text += b;
      warn = true;
    } else {
      std::size_t k = 1;
      while (k < pts.size() && pts[k].v < v) ++k;
      const P& lo = pts[k - 1];
      const P& hi = pts[k];
      const bool eLo = lo.row && field(*lo.row, "error") == "1";
      const bool eHi = hi.row && field(*hi.row, "error") == "1";
      std::snprintf(b, sizeof b, "between the studied %.4g and %.4g", lo.v * f, hi.v * f);
      text += b;
      if (eLo || eHi) {
        std::snprintf(b, sizeof b, "; the study measured a deviation above the noise floor at %.4g",
                      (eHi ? hi.v : lo.v) * f);
        text += b;
        warn = true;
      } else {
        text += ", both within the noise";
      }
    }
    out.push_back({text, warn});
  }
  // the optional effects: on (the reference) or off (a studied point)
  const bool rotOff = !here.rotation, rollOff = !here.rolling;
  const std::string off = rotOff ? "rotation" : rollOff ? "rolling" : "";
  if (off.empty()) {
    out.push_back({"effects        rotation and rolling on: the study's reference", false});
  } else {
    const std::vector<std::string>* row = nullptr;
    for (const auto& r : csv.rows)
      if (field(r, "setting") == "effects_off" && field(r, "value") == off) row = &r;
    if (row)
      out.push_back({"effects        " + off + " off: studied; " + verdict(*row), field(*row, "error") == "1"});
    else
      out.push_back({"effects        " + off + " off: not studied", true});
  }
  // the precision of the pair results: the study's reference's, or a studied point
  const std::string prec = pairResultPrecisionName(here.pairResults);
  const std::string refPrec = field(*ref, "pair_results");
  if (refPrec.empty()) {  // a study.csv from before the column: its precision is not known
    out.push_back({"pair_results   " + prec + ": the study does not record the precision it "
                   "ran in (docs/precision.md measures the two)", false});
  } else if (prec == refPrec) {
    out.push_back({"pair_results   " + prec + ": the study's reference", false});
  } else {
    const std::vector<std::string>* row = nullptr;
    for (const auto& r : csv.rows)  // the first: at the reference's step, where it ran there
      if (!row && field(r, "setting") == "pair_results" && field(r, "value") == prec) row = &r;
    if (row)
      out.push_back({"pair_results   " + prec + ": studied; " + verdict(*row),
                     field(*row, "error") == "1"});
    else
      out.push_back({"pair_results   " + prec + ": not studied", true});
  }
  return out;
}

}  // namespace dem
